#include "peridot/post/impact.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>
#include <vector>

#include "peridot/core/error.hpp"
#include "peridot/output/file.hpp"
#include "peridot/post/frames.hpp"
#include "peridot/post/run_record.hpp"

namespace peridot::post {

namespace {

namespace fs = std::filesystem;

// First and last rows of history.csv, by column name.
struct HistoryEnds {
  std::map<std::string, double> first, last;
};
HistoryEnds history_ends(const fs::path& file) {
  std::ifstream in(file);
  if (!in)
    throw InputError(fmt::format("'{}' does not exist: expected history.csv", file.string()));
  auto split = [](const std::string& s) {
    std::vector<std::string> v;
    std::stringstream ss(s);
    std::string x;
    while (std::getline(ss, x, ',')) v.push_back(x);
    return v;
  };
  std::string header, line, first, last;
  std::getline(in, header);
  while (std::getline(in, line))
    if (!line.empty()) {
      if (first.empty()) first = line;
      last = line;
    }
  if (first.empty()) throw InputError(fmt::format("'{}' has no rows", file.string()));
  const auto names = split(header);
  HistoryEnds h;
  for (auto [row, out] : {std::pair{&first, &h.first}, std::pair{&last, &h.last}}) {
    const auto values = split(*row);
    for (std::size_t k = 0; k < names.size() && k < values.size(); ++k)
      (*out)[names[k]] = std::stod(values[k]);
  }
  return h;
}

double column(const std::map<std::string, double>& row, const std::string& name,
              const fs::path& file) {
  const auto it = row.find(name);
  if (it == row.end())
    throw InputError(fmt::format("'{}' has no column '{}' (is the projectile block named so?)",
                                 file.string(), name));
  return it->second;
}

struct FaceNode {
  double rho, phi, damage, x, y;
};

FaceMeasure measure_face(const std::vector<FaceNode>& nodes, double level, double dx,
                         const ImpactOptions& opt) {
  FaceMeasure f;
  f.level = level;
  f.nodes = nodes.size();
  const double two_pi = 2 * std::numbers::pi;
  // Hole: per sector, rings of one spacing walked outward while half their nodes are damaged.
  const int S = std::max(8, opt.sectors);
  double rmax = 0;
  for (const auto& n : nodes) rmax = std::max(rmax, n.rho);
  const int rings = static_cast<int>(rmax / dx) + 1;
  std::vector<int> total(static_cast<std::size_t>(S) * rings, 0), hit(total.size(), 0);
  for (const auto& n : nodes) {
    const int s = std::min(S - 1, static_cast<int>(n.phi / two_pi * S));
    const int r = std::min(rings - 1, static_cast<int>(n.rho / dx));
    ++total[static_cast<std::size_t>(s) * rings + r];
    if (n.damage >= opt.threshold) ++hit[static_cast<std::size_t>(s) * rings + r];
  }
  // Per sector: the damaged fraction of each ring summed outward up to and including the first
  // ring less than half damaged (a sharp edge at R gives R).
  std::vector<double> radius(static_cast<std::size_t>(S), 0.0);
  for (int s = 0; s < S; ++s) {
    double sum = 0;
    int pending = 0;  // empty rings (too thin for this sector near the axis) take the next's
    for (int r = 0; r < rings; ++r) {
      const std::size_t k = static_cast<std::size_t>(s) * rings + r;
      if (total[k] == 0) {
        ++pending;
        continue;
      }
      const double frac = static_cast<double>(hit[k]) / total[k];
      sum += frac * (pending + 1);
      pending = 0;
      if (frac < 0.5) break;
    }
    radius[static_cast<std::size_t>(s)] = sum * dx;
  }
  // A radial crack fills a sector's rings: the median of 5 neighbouring sectors removes it.
  double area = 0;
  for (int s = 0; s < S; ++s) {
    double w[5];
    for (int k = -2; k <= 2; ++k) w[k + 2] = radius[static_cast<std::size_t>((s + k + S) % S)];
    std::nth_element(w, w + 2, w + 5);
    area += 0.5 * w[2] * w[2] * two_pi / S;
  }
  f.hole_radius = std::sqrt(area / std::numbers::pi);
  // Radial cracks on a circle.
  f.circle = opt.circle > 0 ? opt.circle : 1.5 * f.hole_radius + 4 * dx;
  const int bins = std::max(8, static_cast<int>(two_pi * f.circle / dx));
  std::vector<double> peak(static_cast<std::size_t>(bins), -1.0);
  for (const auto& n : nodes)
    if (std::abs(n.rho - f.circle) <= 0.5 * dx) {
      const int b = std::min(bins - 1, static_cast<int>(n.phi / two_pi * bins));
      peak[static_cast<std::size_t>(b)] = std::max(peak[static_cast<std::size_t>(b)], n.damage);
    }
  std::vector<std::uint8_t> on(static_cast<std::size_t>(bins));
  for (int b = 0; b < bins; ++b) on[static_cast<std::size_t>(b)] = peak[b] >= opt.threshold;
  // Bridge single-bin gaps (and empty bins between damaged ones).
  std::vector<std::uint8_t> bridged = on;
  for (int b = 0; b < bins; ++b) {
    const auto at = [&](int k) { return on[static_cast<std::size_t>((k + bins) % bins)]; };
    if (!at(b) && at(b - 1) && at(b + 1)) bridged[static_cast<std::size_t>(b)] = 1;
  }
  int runs = 0, count_on = 0;
  for (int b = 0; b < bins; ++b) {
    count_on += bridged[static_cast<std::size_t>(b)];
    if (bridged[static_cast<std::size_t>(b)] &&
        !bridged[static_cast<std::size_t>((b + bins - 1) % bins)])
      ++runs;
  }
  f.radial_cracks = count_on == bins ? 0 : runs;
  return f;
}

}  // namespace

ImpactMeasure measure_impact(const fs::path& out_dir, const ImpactOptions& opt) {
  if (!fs::is_directory(out_dir))
    throw InputError(
        fmt::format("'{}' does not exist: expected the output folder of a run", out_dir.string()));
  const double an = norm(opt.axis);
  if (an == 0) throw InputError("--axis: the zero vector has no direction");
  const Vec3 a = (1.0 / an) * opt.axis;
  ImpactMeasure m;
  // History: the projectile's start and exit velocity.
  const fs::path hist = out_dir / "history.csv";
  const HistoryEnds h = history_ends(hist);
  Vec3 v0, v1;
  const char* xyz[] = {"x", "y", "z"};
  for (int c = 0; c < 3; ++c) {
    m.center[c] = column(h.first, fmt::format("{}_com_position_{}", opt.projectile, xyz[c]), hist);
    v0[c] = column(h.first, fmt::format("{}_com_velocity_{}", opt.projectile, xyz[c]), hist);
    v1[c] = column(h.last, fmt::format("{}_com_velocity_{}", opt.projectile, xyz[c]), hist);
  }
  m.initial_velocity = std::abs(dot(v0, a));
  m.exit_velocity = std::abs(dot(v1, a));
  // The frame.
  const int target_block = read_run_record(out_dir).block_index(opt.target);
  const auto frames = read_pvd(out_dir);
  if (frames.empty()) throw InputError("fields.pvd lists no frame");
  const int fi = opt.frame < 0 ? static_cast<int>(frames.size()) - 1 : opt.frame;
  if (fi >= static_cast<int>(frames.size()))
    throw InputError(fmt::format("--frame {}: the run has {} frames", fi, frames.size()));
  m.time = frames[static_cast<std::size_t>(fi)].time;
  const Frame fr =
      read_frame(frames[static_cast<std::size_t>(fi)].file, {"block", "damage", "volume"});
  const auto block = fr.integers("block");
  const auto damage = fr.doubles("damage");
  const auto volume = fr.doubles("volume");
  std::vector<std::size_t> target;
  double smin = INFINITY, smax = -INFINITY;
  std::vector<double> vols;
  for (std::size_t i = 0; i < fr.num_points; ++i)
    if (block[i] == target_block) {
      target.push_back(i);
      const double s = dot({fr.points[3 * i], fr.points[3 * i + 1], fr.points[3 * i + 2]}, a);
      smin = std::min(smin, s);
      smax = std::max(smax, s);
      vols.push_back(volume[i]);
    }
  if (target.empty()) throw InputError(fmt::format("block '{}' has no node", opt.target));
  std::nth_element(vols.begin(), vols.begin() + static_cast<std::ptrdiff_t>(vols.size() / 2),
                   vols.end());
  m.spacing = std::cbrt(vols[vols.size() / 2]);
  // Polar coordinates about the axis through the projectile's start.
  Vec3 e1 = std::abs(a.x) < 0.9 ? cross(a, Vec3{1, 0, 0}) : cross(a, Vec3{0, 1, 0});
  e1 = (1.0 / norm(e1)) * e1;
  const Vec3 e2 = cross(a, e1);
  std::vector<FaceNode> top, bottom;
  for (std::size_t i : target) {
    const Vec3 p{fr.points[3 * i], fr.points[3 * i + 1], fr.points[3 * i + 2]};
    const Vec3 d = p - m.center;
    const double s = dot(p, a), x = dot(d, e1), y = dot(d, e2);
    double phi = std::atan2(y, x);
    if (phi < 0) phi += 2 * std::numbers::pi;
    const FaceNode n{std::hypot(x, y), phi, damage[i], x, y};
    if (s >= smax - 0.6 * m.spacing) top.push_back(n);
    if (s <= smin + 0.6 * m.spacing) bottom.push_back(n);
  }
  const bool top_is_front = std::abs(dot(m.center, a) - smax) <= std::abs(dot(m.center, a) - smin);
  m.front = measure_face(top_is_front ? top : bottom, top_is_front ? smax : smin, m.spacing, opt);
  m.back = measure_face(top_is_front ? bottom : top, top_is_front ? smin : smax, m.spacing, opt);
  if (opt.write_faces)
    for (auto [name, face] : {std::pair{"front", top_is_front ? &top : &bottom},
                              std::pair{"back", top_is_front ? &bottom : &top}}) {
      std::string text = "x,y,damage\n";
      for (const auto& n : *face) text += fmt::format("{},{},{}\n", n.x, n.y, n.damage);
      output::write_atomically(out_dir / fmt::format("impact_{}.csv", name), text);
    }
  return m;
}

}  // namespace peridot::post
