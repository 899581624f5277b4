// What the crack analysis reads (post/cracks.hpp): an output folder's frames and their selection,
// the model's spacing, horizon and pre-cracks from its run.json (post/run_record.hpp), and the
// seeds at the pre-cracks' tips.
#include <fmt/format.h>

#include <algorithm>
#include <fstream>
#include <numeric>
#include <sstream>

#include "peridot/core/error.hpp"
#include "peridot/post/cracks.hpp"
#include "peridot/post/cracks_grid.hpp"
#include "peridot/post/frames.hpp"
#include "peridot/post/run_record.hpp"

namespace peridot::post {

namespace fs = std::filesystem;

using crack::auto_normal;
using crack::estimate_spacing;
using crack::Grid;
using crack::make_grid;

std::vector<Vec3> precrack_tips(const std::vector<double>& positions,
                                const std::vector<std::array<Vec3, 3>>& precracks, int plane_normal,
                                double spacing) {
  const int w = plane_normal >= 0 ? plane_normal : auto_normal(positions);
  const Grid g = make_grid(positions, w, spacing);
  std::vector<Vec3> tips;
  for (const auto& [c, e1, e2] : precracks) {
    // The trace in the plane: the corners projected, the segment between the two extreme ones.
    std::array<Vec3, 4> q = {c, c + e1, c + e2, c + e1 + e2};
    for (auto& p : q) p[w] = g.wmid;
    std::size_t a = 0, b = 1;
    double best = -1;
    for (std::size_t i = 0; i < 4; ++i)
      for (std::size_t j = i + 1; j < 4; ++j)
        if (norm(q[i] - q[j]) > best) best = norm(q[i] - q[j]), a = i, b = j;
    if (best < spacing) continue;
    const Vec3 t = (1.0 / best) * (q[b] - q[a]);
    for (auto [end, dir] : {std::pair{q[a], -1.0 * t}, std::pair{q[b], t}}) {
      // Clip the end to the body (walk back along the trace), then ask for material beyond it.
      Vec3 p = end;
      double walked = 0;
      while (!g.in_body(p) && walked < best) p = p - 0.5 * spacing * dir, walked += 0.5 * spacing;
      if (walked >= best || walked > 0) continue;  // the trace leaves the body there: no tip
      if (g.in_body(p + 2 * spacing * dir)) tips.push_back(p);
    }
  }
  return tips;
}

std::vector<int> select_frames(const std::string& spec, int count) {
  std::vector<int> out;
  auto bad = [&](const std::string& why) {
    return InputError(
        fmt::format("--frames '{}': {} (expected 'all', 'last', or indices and "
                    "ranges a-b separated by commas, of {} frames)",
                    spec, why, count));
  };
  if (spec == "all" || spec.empty()) {
    out.resize(static_cast<std::size_t>(count));
    std::iota(out.begin(), out.end(), 0);
    return out;
  }
  auto index = [&](const std::string& s) {
    std::size_t used = 0;
    int k = 0;
    try {
      k = std::stoi(s, &used);
    } catch (const std::exception&) {
      throw bad(fmt::format("'{}' is not an index", s));
    }
    if (used != s.size()) throw bad(fmt::format("'{}' is not an index", s));
    if (k < 0) k += count;
    if (k < 0 || k >= count) throw bad(fmt::format("frame {} does not exist", s));
    return k;
  };
  std::stringstream ss(spec);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (item == "last") {
      if (count == 0) throw bad("there is no frame");
      out.push_back(count - 1);
      continue;
    }
    const auto dash = item.find('-', 1);
    if (dash == std::string::npos) {
      out.push_back(index(item));
    } else {
      const int a = index(item.substr(0, dash)), b = index(item.substr(dash + 1));
      if (b < a) throw bad(fmt::format("range '{}' runs backwards", item));
      for (int k = a; k <= b; ++k) out.push_back(k);
    }
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  if (out.empty()) throw bad("no frame selected");
  return out;
}

CrackHistory analyze_output(const fs::path& out_dir, CrackOptions opt, const std::string& frames) {
  const auto index = read_pvd(out_dir);
  if (index.empty())
    throw InputError(fmt::format("{}: fields.pvd lists no frame", out_dir.string()));
  const auto chosen = select_frames(frames, static_cast<int>(index.size()));
  std::vector<double> positions, times;
  std::vector<std::vector<double>> damage;
  for (int k : chosen) {
    const Frame f = read_frame(index[k].file, {"damage"});
    if (positions.empty())
      positions = f.points;
    else if (f.points.size() != positions.size())
      throw InputError(
          fmt::format("{}: {} points, the first frame read has {}: frames of different "
                      "models",
                      f.file.string(), f.num_points, positions.size() / 3));
    damage.push_back(f.doubles("damage"));
    times.push_back(index[k].time);
  }
  // The initial damage is the first frame's, whichever frames are analysed.
  std::vector<double> initial;
  if (opt.exclude_initial && chosen.front() != 0) {
    const Frame f = read_frame(index[0].file, {"damage"});
    if (f.points.size() != positions.size())
      throw InputError(fmt::format("{}: {} points, frame {} has {}: frames of different models",
                                   f.file.string(), f.num_points, chosen.front(),
                                   positions.size() / 3));
    initial = f.doubles("damage");
  }
  const RunRecord run = read_run_record(out_dir);
  if (!(opt.spacing > 0)) opt.spacing = run.min_spacing();
  if (!(opt.horizon > 0)) opt.horizon = run.max_horizon();
  std::vector<std::string> extra_origin;
  if (opt.seeds.empty() && !run.precracks.empty()) {
    const int w = opt.plane_normal >= 0 ? opt.plane_normal : auto_normal(positions);
    double h =
        opt.spacing > 0 ? opt.spacing : estimate_spacing(positions, w == 0 ? 1 : 0, w == 2 ? 1 : 2);
    opt.seeds = precrack_tips(positions, run.precracks, w, h);
    extra_origin.assign(opt.seeds.size(), "deck");
  }
  CrackHistory h =
      analyze_cracks(positions, damage, times, opt, initial.empty() ? nullptr : &initial);
  for (std::size_t s = 0; s < extra_origin.size() && s < h.seed_origin.size(); ++s)
    h.seed_origin[s] = extra_origin[s];
  for (auto& fr : h.frames) fr.frame = chosen[static_cast<std::size_t>(fr.frame)];
  for (auto& e : h.events) e.frame = chosen[static_cast<std::size_t>(e.frame)];
  return h;
}

}  // namespace peridot::post
