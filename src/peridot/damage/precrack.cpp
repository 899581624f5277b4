#include "peridot/damage/precrack.hpp"

#include <algorithm>
#include <cmath>
#include <tuple>

namespace peridot {

bool segment_crosses(const CrackPlane& c, Vec3 p, Vec3 q) {
  // Evaluate in a canonical order so that (p, q) and (q, p) give bitwise the same answer.
  const bool swap = std::tie(q.x, q.y, q.z) < std::tie(p.x, p.y, p.z);
  if (swap) std::swap(p, q);
  const Vec3 n = cross(c.edge1, c.edge2);
  const double dp = dot(p - c.corner, n), dq = dot(q - c.corner, n);
  if ((dp > 0 && dq > 0) || (dp < 0 && dq < 0) || dp == dq) return false;
  const double t = dp / (dp - dq);
  const Vec3 hit = p + t * (q - p) - c.corner;
  // Coordinates of hit in the (edge1, edge2) basis of the plane.
  const double e11 = dot(c.edge1, c.edge1), e12 = dot(c.edge1, c.edge2),
               e22 = dot(c.edge2, c.edge2);
  const double h1 = dot(hit, c.edge1), h2 = dot(hit, c.edge2);
  const double det = e11 * e22 - e12 * e12;
  const double a = (h1 * e22 - h2 * e12) / det, b = (h2 * e11 - h1 * e12) / det;
  return a >= 0 && a <= 1 && b >= 0 && b <= 1;
}

std::size_t cut_bonds(Model& m, const std::vector<CrackPlane>& cracks,
                      std::vector<std::size_t>* crossing) {
  if (crossing) crossing->assign(cracks.size(), 0);
  if (cracks.empty()) return 0;
  const auto& off = m.families.offset;
  const auto& nb = m.families.neighbor;
  const std::size_t nc = cracks.size();
  std::vector<std::size_t> counts(nc, 0);
  std::size_t* count = counts.data();
  std::size_t cut = 0;
#pragma omp parallel for reduction(+ : cut, count[:nc]) schedule(dynamic, 1024)
  for (std::size_t i = 0; i < m.num_nodes; ++i) {
    const Vec3 p{m.x[3 * i], m.x[3 * i + 1], m.x[3 * i + 2]};
    for (std::uint64_t k = off[i]; k < off[i + 1]; ++k) {
      const std::size_t j = nb[k];
      const Vec3 q{m.x[3 * j], m.x[3 * j + 1], m.x[3 * j + 2]};
      for (std::size_t c = 0; c < nc; ++c) {
        if (!crossing && !m.intact[k]) break;  // cut already; nothing to count
        if (!segment_crosses(cracks[c], p, q)) continue;
        ++count[c];
        if (m.intact[k]) {
          m.intact[k] = 0;
          ++cut;
        }
      }
    }
  }
  if (crossing) *crossing = std::move(counts);
  return cut;
}

}  // namespace peridot
