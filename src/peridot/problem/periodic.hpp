#pragma once
// Setting up a periodic cell (neighbor/periodic.hpp) from the deck: the box and its checks,
// and the periodic copies of what is placed by position (pre-cracks).
#include <vector>

#include "peridot/config/config.hpp"
#include "peridot/core/vec3.hpp"
#include "peridot/model/model.hpp"
#include "peridot/neighbor/periodic.hpp"

namespace peridot {

// The box of discretization.periodic: the blocks' bounding box, a lattice block's being its
// shape's and a node-file block's its nodes' grown by half its spacing (m: every node, in the
// one-process order). Throws InputError when the box is not longer than two reaches along a
// periodic axis (a node would bond to two images of one node), or when a lattice block that
// spans the box along a periodic axis does not fit a whole number of spacings in it (its nodes
// would be closer or farther apart across the face than within the box).
neighbor::PeriodicBox periodic_box(const config::Config& cfg, const Model& m, double reach);

// The offsets of an object's periodic copies: zero first, then each combination of -1, 0 and
// +1 box lengths along the periodic axes (only zero when no axis is periodic).
std::vector<Vec3> periodic_copies(const neighbor::PeriodicBox& box);

}  // namespace peridot
