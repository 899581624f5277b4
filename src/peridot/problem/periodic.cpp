#include "peridot/problem/periodic.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "peridot/core/error.hpp"

namespace peridot {

neighbor::PeriodicBox periodic_box(const config::Config& cfg, const Model& m, double reach) {
  const auto& disc = cfg.discretization;
  constexpr double inf = std::numeric_limits<double>::infinity();
  std::vector<geometry::Aabb> bounds;
  Vec3 lo{inf, inf, inf}, hi{-inf, -inf, -inf};
  for (std::size_t b = 0; b < cfg.blocks.size(); ++b) {
    geometry::Aabb bb{{inf, inf, inf}, {-inf, -inf, -inf}};
    if (cfg.blocks[b].shape) {
      bb = cfg.blocks[b].shape->bounds();
    } else {
      const BlockInfo& blk = m.blocks[b];
      const double half = 0.5 * blk.spacing;
      for (std::size_t i = blk.begin; i < blk.end; ++i)
        for (int d = 0; d < 3; ++d) {
          bb.lo[d] = std::min(bb.lo[d], m.x[3 * i + static_cast<std::size_t>(d)] - half);
          bb.hi[d] = std::max(bb.hi[d], m.x[3 * i + static_cast<std::size_t>(d)] + half);
        }
    }
    for (int d = 0; d < 3; ++d) {
      lo[d] = std::min(lo[d], bb.lo[d]);
      hi[d] = std::max(hi[d], bb.hi[d]);
    }
    bounds.push_back(bb);
  }
  neighbor::PeriodicBox box;
  box.axis = disc.periodic;
  static constexpr char kAxis[3] = {'x', 'y', 'z'};
  for (int d = 0; d < 3; ++d) {
    const auto ud = static_cast<std::size_t>(d);
    box.lo[ud] = lo[d];
    box.length[ud] = hi[d] - lo[d];
    if (!disc.periodic[ud]) continue;
    const double length = box.length[ud];
    if (!(length > 2 * reach))
      throw InputError(disc.periodic_loc,
                       fmt::format("the blocks' bounding box is {:.6g} m long along {}, not longer "
                                   "than two horizons (2 x {:.6g} m): a node would bond to two "
                                   "images of one node; make the box longer or the horizon shorter",
                                   length, kAxis[d], reach));
    for (std::size_t b = 0; b < cfg.blocks.size(); ++b) {
      const auto& blk = cfg.blocks[b];
      const double extent = bounds[b].hi[d] - bounds[b].lo[d];
      const double tol = 1e-9 * length;
      if (!blk.shape || bounds[b].lo[d] > lo[d] + tol || bounds[b].hi[d] < hi[d] - tol) continue;
      const double cells = std::max(1.0, std::round(extent / blk.spacing));
      if (std::abs(cells * blk.spacing - extent) > 1e-6 * blk.spacing)
        throw InputError(blk.loc,
                         fmt::format("the block spans the periodic box along {} ({:.6g} m), which "
                                     "is not a whole number of its spacings ({:.6g} m): its "
                                     "lattice of {} cells is {:.6g} m long, so nodes across the "
                                     "periodic face would be {:.6g} m apart instead of {:.6g} m; "
                                     "make the box a multiple of the spacing",
                                     kAxis[d], extent, blk.spacing, cells, cells * blk.spacing,
                                     blk.spacing + extent - cells * blk.spacing, blk.spacing));
    }
  }
  return box;
}

std::vector<Vec3> periodic_copies(const neighbor::PeriodicBox& box) {
  std::vector<Vec3> out{{0, 0, 0}};
  int reach[3];
  for (std::size_t d = 0; d < 3; ++d) reach[d] = box.axis[d] ? 1 : 0;
  for (int sx = -reach[0]; sx <= reach[0]; ++sx)
    for (int sy = -reach[1]; sy <= reach[1]; ++sy)
      for (int sz = -reach[2]; sz <= reach[2]; ++sz)
        if (sx != 0 || sy != 0 || sz != 0)
          out.push_back({sx * box.length[0], sy * box.length[1], sz * box.length[2]});
  return out;
}

}  // namespace peridot
