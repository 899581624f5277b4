#include "peridot/post/compare.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <numeric>
#include <set>
#include <utility>

#include "peridot/core/error.hpp"
#include "peridot/post/csv.hpp"
#include "peridot/post/frames.hpp"

namespace peridot::post {

namespace fs = std::filesystem;

namespace {

bool same(double a, double b, double tol) {
  if (std::isnan(a) && std::isnan(b)) return true;
  if (std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b)) return true;
  return tol > 0 && std::fabs(a - b) <= tol;
}

bool same(std::int64_t a, std::int64_t b, double tol) {
  return a == b || (tol > 0 && std::fabs(static_cast<double>(a) - static_cast<double>(b)) <= tol);
}

double gap(double a, double b) {
  if (std::isnan(a) != std::isnan(b)) return INFINITY;
  return std::fabs(a - b);
}

double gap(std::int64_t a, std::int64_t b) {
  return std::fabs(static_cast<double>(a) - static_cast<double>(b));
}

// The differences of one quantity (an array, the points, a history column): how many values
// differ, in how many frames, and the largest |a - b| and where.
struct Tally {
  std::string name;
  std::size_t values = 0;
  std::set<std::size_t> frames;
  double worst = -1;
  std::string where;
};

class Tallies {
 public:
  Tally& operator[](const std::string& name) {
    for (auto& t : list_)
      if (t.name == name) return t;
    list_.emplace_back().name = name;
    return list_.back();
  }
  template <class T>
  void add(const std::string& name, std::size_t frame, T a, T b, const std::string& where) {
    Tally& t = (*this)[name];
    ++t.values;
    t.frames.insert(frame);
    const double g = gap(a, b);
    if (g > t.worst) {
      t.worst = g;
      t.where = fmt::format("{} (A {}, B {})", where, a, b);
    }
  }
  // One line per quantity that differs; fields: also in how many frames.
  void report(std::vector<std::string>& out, bool fields) const {
    for (const auto& t : list_) {
      if (t.values == 0) continue;
      std::string line =
          fmt::format("{}: max |a-b| = {:.6g} at {}; {} value{} differ{}", t.name, t.worst, t.where,
                      t.values, t.values == 1 ? "" : "s", t.values == 1 ? "s" : "");
      if (fields)
        line += fmt::format(" in {} frame{}", t.frames.size(), t.frames.size() == 1 ? "" : "s");
      out.push_back(std::move(line));
    }
  }

 private:
  std::vector<Tally> list_;
};

// Positions of the frame's nodes sorted by id; repeated ids are an input error.
std::vector<std::size_t> by_id(const Frame& f, const std::vector<std::int64_t>& id) {
  std::vector<std::size_t> order(id.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(),
            [&](std::size_t i, std::size_t j) { return id[i] < id[j]; });
  for (std::size_t k = 1; k < order.size(); ++k)
    if (id[order[k]] == id[order[k - 1]])
      throw InputError(fmt::format(
          "{}: node id {} appears more than once: expected each node once (the `id` array)",
          f.file.string(), id[order[k]]));
  return order;
}

NumericCsv read_history(const fs::path& dir) {
  return read_numeric_csv(dir / "history.csv", "the history.csv that `peridot run` writes");
}

void compare_fields(const fs::path& a, const fs::path& b, double tol, Comparison& out) {
  const auto ia = read_pvd(a), ib = read_pvd(b);
  auto& diff = out.differences;
  if (ia.size() != ib.size())
    diff.push_back(fmt::format("frames: {} in A, {} in B (the first {} are compared)", ia.size(),
                               ib.size(), std::min(ia.size(), ib.size())));
  out.frames = std::min(ia.size(), ib.size());

  Tallies tallies;
  tallies["frame times"];
  tallies["points"];
  std::vector<std::string> only_a, only_b, compared, structural;
  auto note = [&](std::vector<std::string>& list, const std::string& s) {
    if (std::find(list.begin(), list.end(), s) == list.end()) list.push_back(s);
  };
  for (std::size_t k = 0; k < out.frames; ++k) {
    if (!same(ia[k].time, ib[k].time, tol))
      tallies.add("frame times", k, ia[k].time, ib[k].time, fmt::format("frame {}", k));
    const Frame fa = read_frame(ia[k].file), fb = read_frame(ib[k].file);
    const auto ida = fa.integers("id"), idb = fb.integers("id");
    const auto oa = by_id(fa, ida), ob = by_id(fb, idb);
    if (k == 0) out.nodes = fa.num_points;

    // Nodes of both, matched by id.
    std::vector<std::pair<std::size_t, std::size_t>> pairs;
    std::size_t na = 0, nb = 0;
    std::int64_t first_a = 0, first_b = 0;
    for (std::size_t p = 0, q = 0; p < oa.size() || q < ob.size();) {
      if (q == ob.size() || (p < oa.size() && ida[oa[p]] < idb[ob[q]])) {
        if (na++ == 0) first_a = ida[oa[p]];
        ++p;
      } else if (p == oa.size() || idb[ob[q]] < ida[oa[p]]) {
        if (nb++ == 0) first_b = idb[ob[q]];
        ++q;
      } else {
        pairs.emplace_back(oa[p++], ob[q++]);
      }
    }
    if (na || nb)
      diff.push_back(fmt::format(
          "frame {}: node ids differ: {} only in A{}, {} only in B{} ({} in both are compared)", k,
          na, na ? fmt::format(" (the first id {})", first_a) : "", nb,
          nb ? fmt::format(" (the first id {})", first_b) : "", pairs.size()));

    const std::string at = fmt::format("frame {} (t = {:.6g})", k, ia[k].time);
    for (const auto& [p, q] : pairs)
      for (int c = 0; c < 3; ++c)
        if (!same(fa.points[3 * p + c], fb.points[3 * q + c], tol))
          tallies.add("points", k, fa.points[3 * p + c], fb.points[3 * q + c],
                      fmt::format("{}, id {}, component {}", at, ida[p], c));

    for (const PointData& x : fa.arrays) {
      if (!fb.has(x.name)) {
        note(only_a, x.name);
        continue;
      }
      const PointData& y = fb.array(x.name);
      note(compared, x.name);
      if (x.components != y.components) {
        note(structural,
             fmt::format("{}: {} components in A, {} in B", x.name, x.components, y.components));
        continue;
      }
      if (x.type != y.type)
        note(structural, fmt::format("{}: the types differ (A {}, B {})", x.name,
                                     scalar_type_name(x.type), scalar_type_name(y.type)));
      const auto nc = static_cast<std::size_t>(x.components);
      auto where = [&](std::size_t p, std::size_t c) {
        return nc == 1 ? fmt::format("{}, id {}", at, ida[p])
                       : fmt::format("{}, id {}, component {}", at, ida[p], c);
      };
      tallies[x.name];
      if (x.type != ScalarType::Float64 && y.type != ScalarType::Float64) {
        const auto va = fa.integers(x.name), vb = fb.integers(x.name);
        for (const auto& [p, q] : pairs)
          for (std::size_t c = 0; c < nc; ++c)
            if (!same(va[nc * p + c], vb[nc * q + c], tol))
              tallies.add(x.name, k, va[nc * p + c], vb[nc * q + c], where(p, c));
      } else {
        const auto va = fa.doubles(x.name), vb = fb.doubles(x.name);
        for (const auto& [p, q] : pairs)
          for (std::size_t c = 0; c < nc; ++c)
            if (!same(va[nc * p + c], vb[nc * q + c], tol))
              tallies.add(x.name, k, va[nc * p + c], vb[nc * q + c], where(p, c));
      }
    }
    for (const PointData& y : fb.arrays)
      if (!fa.has(y.name)) note(only_b, y.name);
  }
  tallies.report(diff, true);
  for (const auto& s : structural) diff.push_back(s);
  for (const auto& s : only_a) diff.push_back(fmt::format("{}: only in A", s));
  for (const auto& s : only_b) diff.push_back(fmt::format("{}: only in B", s));
  out.arrays = compared.size();
}

void compare_history(const fs::path& a, const fs::path& b, double tol, Comparison& out) {
  const NumericCsv ha = read_history(a), hb = read_history(b);
  auto& diff = out.differences;
  if (ha.header != hb.header) {
    std::vector<std::string> in_a, in_b;
    for (const auto& c : ha.header)
      if (std::find(hb.header.begin(), hb.header.end(), c) == hb.header.end()) in_a.push_back(c);
    for (const auto& c : hb.header)
      if (std::find(ha.header.begin(), ha.header.end(), c) == ha.header.end()) in_b.push_back(c);
    if (in_a.empty() && in_b.empty())
      diff.push_back("history.csv: the same columns in a different order");
    else
      diff.push_back(fmt::format("history.csv: columns only in A: ({}), only in B: ({})",
                                 fmt::join(in_a, ", "), fmt::join(in_b, ", ")));
  }
  if (ha.rows.size() != hb.rows.size())
    diff.push_back(fmt::format("history.csv: {} rows in A, {} in B (the first {} are compared)",
                               ha.rows.size(), hb.rows.size(),
                               std::min(ha.rows.size(), hb.rows.size())));
  const std::size_t rows = std::min(ha.rows.size(), hb.rows.size());
  out.history_rows = rows;
  const auto step = std::find(ha.header.begin(), ha.header.end(), "step");
  Tallies tallies;
  for (std::size_t ca = 0; ca < ha.header.size(); ++ca) {
    const auto it = std::find(hb.header.begin(), hb.header.end(), ha.header[ca]);
    if (it == hb.header.end()) continue;
    const auto cb = static_cast<std::size_t>(it - hb.header.begin());
    const std::string name = "history " + ha.header[ca];
    tallies[name];
    ++out.history_columns;
    for (std::size_t r = 0; r < rows; ++r)
      if (!same(ha.rows[r][ca], hb.rows[r][cb], tol))
        tallies.add(
            name, 0, ha.rows[r][ca], hb.rows[r][cb],
            step == ha.header.end()
                ? fmt::format("row {}", r)
                : fmt::format("row {} (step {})", r,
                              ha.rows[r][static_cast<std::size_t>(step - ha.header.begin())]));
  }
  tallies.report(diff, false);
}

}  // namespace

Comparison compare_runs(const fs::path& a, const fs::path& b, const CompareOptions& opt) {
  for (const auto& [label, dir] : {std::pair{"A", &a}, std::pair{"B", &b}})
    if (!fs::is_directory(*dir))
      throw InputError(
          fmt::format("run {} '{}' is not a folder: expected the output folder of "
                      "`peridot run` (fields.pvd, fields/, history.csv)",
                      label, dir->string()));
  if (!(opt.tolerance >= 0))
    throw InputError(fmt::format("tolerance {}: expected a number >= 0", opt.tolerance));
  Comparison out;
  compare_fields(a, b, opt.tolerance, out);
  compare_history(a, b, opt.tolerance, out);
  return out;
}

}  // namespace peridot::post
