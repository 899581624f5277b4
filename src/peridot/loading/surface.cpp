#include "peridot/loading/surface.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace peridot {

namespace {
using Key = std::array<std::int64_t, 3>;
}  // namespace

std::vector<std::uint8_t> exposed_facets(std::span<const Vec3> position,
                                         std::span<const double> spacing, int dimension,
                                         std::size_t query, double bucket) {
  const std::size_t n = position.size();
  std::vector<std::uint8_t> out(std::min(n, query), 0);
  if (n == 0) return out;
  // Buckets of side h (the finest spacing), sorted by key: a node's neighbouring cell spans a
  // few buckets, each found by binary search.
  const double h = bucket > 0 ? bucket : *std::min_element(spacing.begin(), spacing.end());
  auto key_of = [&](const Vec3& q) {
    Key k{};
    for (int d = 0; d < 3; ++d) k[d] = static_cast<std::int64_t>(std::floor(q[d] / h));
    return k;
  };
  std::vector<std::pair<Key, std::uint32_t>> buckets(n);
  for (std::size_t i = 0; i < n; ++i) buckets[i] = {key_of(position[i]), std::uint32_t(i)};
  std::sort(buckets.begin(), buckets.end());
  // Whether any node lies in the open cube of half-width r about c.
  auto occupied = [&](const Vec3& c, double r) {
    const Key lo = key_of(c - Vec3{r, r, r}), hi = key_of(c + Vec3{r, r, r});
    for (std::int64_t a = lo[0]; a <= hi[0]; ++a)
      for (std::int64_t b = lo[1]; b <= hi[1]; ++b)
        for (std::int64_t e = lo[2]; e <= hi[2]; ++e) {
          const Key k{a, b, e};
          auto it = std::lower_bound(
              buckets.begin(), buckets.end(), k,
              [](const std::pair<Key, std::uint32_t>& x, const Key& y) { return x.first < y; });
          for (; it != buckets.end() && it->first == k; ++it) {
            const Vec3& q = position[it->second];
            if (std::abs(q.x - c.x) < r && std::abs(q.y - c.y) < r && std::abs(q.z - c.z) < r)
              return true;
          }
        }
    return false;
  };
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < out.size(); ++i) {
    const double dx = spacing[i];
    std::uint8_t bits = 0;
    for (int k = 0; k < dimension; ++k)
      for (int s : {1, -1}) {
        Vec3 c = position[i];
        c[k] += s * dx;
        if (!occupied(c, 0.5 * dx)) bits |= facet_bit(k, s);
      }
    out[i] = bits;
  }
  return out;
}

}  // namespace peridot
