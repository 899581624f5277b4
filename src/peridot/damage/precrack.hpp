#pragma once
// Pre-cracks: every bond whose reference segment crosses a listed parallelogram is cut at t = 0.
#include <cstddef>
#include <vector>

#include "peridot/core/vec3.hpp"
#include "peridot/model/model.hpp"

namespace peridot {

struct CrackPlane {
  Vec3 corner, edge1, edge2;  // points corner + a edge1 + b edge2, 0 <= a, b <= 1
};

// True when the segment p-q crosses the parallelogram (touching counts as crossing, a segment
// lying in its plane does not). Symmetric in p and q.
bool segment_crosses(const CrackPlane& c, Vec3 p, Vec3 q);

// Marks the crossing bonds broken (both directions); returns the number of directed bonds cut.
// crossing: when given, the number of directed bonds each crack crosses (a bond crossing two
// cracks counts in both).
std::size_t cut_bonds(Model& m, const std::vector<CrackPlane>& cracks,
                      std::vector<std::size_t>* crossing = nullptr);

}  // namespace peridot
