// The crack analysis's pipeline (post/cracks.hpp): the options completed from the model, the
// grid, each frame's paths (post/cracks_paths.hpp), then across the frames the tips' tracks and
// speeds (post/cracks_tips.hpp) and the branching events (post/cracks_events.hpp). Reading an
// output folder is post/cracks_input.cpp; the CSV files, post/cracks_csv.cpp.
#include "peridot/post/cracks.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "peridot/core/error.hpp"
#include "peridot/post/cracks_events.hpp"
#include "peridot/post/cracks_grid.hpp"
#include "peridot/post/cracks_paths.hpp"
#include "peridot/post/cracks_tips.hpp"

namespace peridot::post {

using crack::auto_normal;
using crack::cell_mean;
using crack::distance_to_background;
using crack::estimate_spacing;
using crack::Extractor;
using crack::fill_holes;
using crack::Grid;
using crack::kPi;
using crack::make_grid;
using crack::thin;

namespace {

void check_options(const CrackOptions& o) {
  if (!(o.threshold > 0 && o.threshold <= 1))
    throw InputError(fmt::format("--threshold: expected a damage in (0, 1], got {}", o.threshold));
  if (!(norm(o.direction) > 0)) throw InputError("--direction: the direction is zero");
  if (o.fit_frames < 2)
    throw InputError(fmt::format("--fit-frames: expected at least 2, got {}", o.fit_frames));
}

}  // namespace

CrackHistory analyze_cracks(const std::vector<double>& positions,
                            const std::vector<std::vector<double>>& damage,
                            const std::vector<double>& times, const CrackOptions& options,
                            const std::vector<double>* initial) {
  check_options(options);
  CrackOptions opt = options;
  CrackHistory hist;
  const std::size_t n = positions.size() / 3;
  for (std::size_t k = 0; k < damage.size(); ++k)
    if (damage[k].size() != n)
      throw InputError(
          fmt::format("frame {}: {} damage values for {} nodes", k, damage[k].size(), n));
  const int w = opt.plane_normal >= 0 ? opt.plane_normal : auto_normal(positions);
  const int u = w == 0 ? 1 : 0, v = w == 2 ? 1 : 2;
  if (!(opt.spacing > 0)) opt.spacing = estimate_spacing(positions, u, v);
  if (!(opt.horizon > 0)) opt.horizon = 3 * opt.spacing;
  const Grid g = make_grid(positions, w, opt.spacing);
  // The direction in the plane.
  opt.direction[w] = 0;
  if (!(norm(opt.direction) > 0))
    throw InputError("--direction: the direction is normal to the analysis plane");
  opt.direction = (1.0 / norm(opt.direction)) * opt.direction;
  if (!(opt.attach > 0)) opt.attach = 2 * opt.horizon + 2 * opt.spacing;
  if (!(opt.simplify > 0)) opt.simplify = 2 * opt.spacing;
  if (opt.zone == 0) opt.zone = 2 * opt.horizon;
  if (!(opt.initial_length > 0)) opt.initial_length = 5 * opt.horizon;

  Extractor ex{g, opt, std::vector<std::uint8_t>(g.count.size(), 0), &hist.seeds, &hist.seed_origin,
               0};
  if (initial && initial->size() != n)
    throw InputError(fmt::format("initial damage: {} values for {} nodes", initial->size(), n));
  if (opt.exclude_initial && (initial || !damage.empty())) {
    const auto m0 = cell_mean(g, initial ? *initial : damage[0]);
    for (std::size_t c = 0; c < m0.size(); ++c) ex.excluded[c] = g.body[c] && m0[c] > 0;
  }
  // Holes: up to a disc of the horizon's radius.
  ex.r_hole_cells = kPi * (opt.horizon / opt.spacing) * (opt.horizon / opt.spacing);
  // Prune length: twice the band's typical half-width plus two cells, from the last frame's band
  // (the widest), unless given.
  if (!(opt.prune > 0)) {
    double r = opt.horizon;
    if (!damage.empty()) {
      const auto m = cell_mean(g, damage.back());
      std::vector<std::uint8_t> d(m.size());
      for (std::size_t c = 0; c < m.size(); ++c)
        d[c] = g.body[c] && !ex.excluded[c] && m[c] >= opt.threshold;
      fill_holes(g, d, static_cast<std::size_t>(ex.r_hole_cells));
      ex.opt = opt;
      ex.remove_zones(d);
      const auto dist = distance_to_background(g, d);
      thin(g, d);
      std::vector<double> half;
      for (std::size_t c = 0; c < d.size(); ++c)
        if (d[c]) half.push_back(dist[c] * opt.spacing);
      if (!half.empty()) {
        std::nth_element(half.begin(), half.begin() + static_cast<long>(half.size() / 2),
                         half.end());
        r = half[half.size() / 2];
      }
    }
    opt.prune = 2 * r + 2 * opt.spacing;
  }
  ex.opt = opt;
  for (const Vec3& s : opt.seeds) {
    Vec3 p = s;
    p[w] = g.wmid;
    hist.seeds.push_back(p);
    hist.seed_origin.push_back("option");
  }
  hist.spacing = opt.spacing;
  hist.horizon = opt.horizon;
  hist.prune = opt.prune;
  hist.attach = opt.attach;
  hist.simplify = opt.simplify;
  hist.zone = opt.zone;
  hist.plane_normal = w;

  for (std::size_t k = 0; k < damage.size(); ++k)
    hist.frames.push_back(
        ex.run(damage[k], k < times.size() ? times[k] : 0.0, static_cast<int>(k)));

  crack::track_tips(hist, opt.attach);
  crack::fit_tip_speeds(hist, opt.fit_frames);
  crack::find_branching_events(hist, opt.prune);
  return hist;
}

}  // namespace peridot::post
