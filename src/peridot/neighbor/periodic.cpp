#include "peridot/neighbor/periodic.hpp"

#include <stdexcept>

namespace peridot::neighbor {

Images periodic_images(std::span<const double> x, const PeriodicBox& box, double reach) {
  const std::size_t n = x.size() / 3;
  Images out;
  if (!box.any()) return out;
  std::array<int, 3> lo{0, 0, 0}, hi{0, 0, 0};
  for (int d = 0; d < 3; ++d)
    if (box.axis[static_cast<std::size_t>(d)]) {
      if (!(box.length[static_cast<std::size_t>(d)] > 2 * reach))
        throw std::invalid_argument("periodic_images: the box is not longer than two reaches");
      lo[static_cast<std::size_t>(d)] = -1;
      hi[static_cast<std::size_t>(d)] = 1;
    }
  for (int sx = lo[0]; sx <= hi[0]; ++sx)
    for (int sy = lo[1]; sy <= hi[1]; ++sy)
      for (int sz = lo[2]; sz <= hi[2]; ++sz) {
        if (sx == 0 && sy == 0 && sz == 0) continue;
        const int s[3] = {sx, sy, sz};
        double shift[3];
        for (std::size_t d = 0; d < 3; ++d) shift[d] = s[d] * box.length[d];
        for (std::size_t i = 0; i < n; ++i) {
          bool near = true;
          for (std::size_t d = 0; d < 3 && near; ++d) {
            if (s[d] == 0) continue;
            const double p = x[3 * i + d] + shift[d];
            near = p >= box.lo[d] - reach && p <= box.lo[d] + box.length[d] + reach;
          }
          if (!near) continue;
          out.source.push_back(static_cast<std::uint32_t>(i));
          out.shift.insert(out.shift.end(), shift, shift + 3);
        }
      }
  return out;
}

void CellMotion::move_images(double* u, double* v, std::size_t first_ghost, double time) const {
  if (strain_rate == 0) return;
  const std::size_t n = ghost_shift.size() / 3;
  const double e = strain_rate * time;
#pragma omp parallel for schedule(static)
  for (std::size_t g = 0; g < n; ++g)
    for (std::size_t c = 0; c < 3; ++c) {
      const double s = ghost_shift[3 * g + c];
      if (s == 0) continue;
      u[3 * (first_ghost + g) + c] += e * s;
      v[3 * (first_ghost + g) + c] += strain_rate * s;
    }
}

}  // namespace peridot::neighbor
