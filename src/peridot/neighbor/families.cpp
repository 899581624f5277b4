#include "peridot/neighbor/families.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace peridot::neighbor {

namespace {

struct Grid {
  double lo[3];
  double inv_cell;
  long n[3];
  long cell_of(double x, int d) const {
    const long c = static_cast<long>(std::floor((x - lo[d]) * inv_cell));
    return std::clamp(c, 0L, n[d] - 1);
  }
  std::size_t index(long i, long j, long k) const {
    return static_cast<std::size_t>((k * n[1] + j) * n[0] + i);
  }
};

}  // namespace

namespace {

// Cell lists over the points searched (cell size their max(horizon)) and a visitor of one
// node's neighbours among them. points: indices into x, ascending; null for every point.
class Search {
 public:
  Search(std::span<const double> x, std::span<const double> horizon,
         const std::vector<std::uint32_t>* points = nullptr)
      : x_(x), h_(horizon) {
    const std::size_t total = horizon.size();
    if (x.size() != 3 * total) throw std::invalid_argument("find_families: size mismatch");
    if (total > std::numeric_limits<std::uint32_t>::max())
      throw std::length_error("find_families: more than 2^32 nodes");
    const std::size_t n = points ? points->size() : total;
    auto point = [&](std::size_t k) { return points ? std::size_t{(*points)[k]} : k; };
    if (n == 0) return;
    double hmax = 0, lo[3], hi[3];
    for (int d = 0; d < 3; ++d) lo[d] = hi[d] = x[3 * point(0) + d];
    for (std::size_t k = 0; k < n; ++k) {
      const std::size_t i = point(k);
      hmax = std::max(hmax, horizon[i]);
      for (int d = 0; d < 3; ++d) {
        lo[d] = std::min(lo[d], x[3 * i + d]);
        hi[d] = std::max(hi[d], x[3 * i + d]);
      }
    }
    g_.inv_cell = 1.0 / hmax;
    for (int d = 0; d < 3; ++d) {
      g_.lo[d] = lo[d];
      g_.n[d] = std::max(1L, static_cast<long>(std::floor((hi[d] - lo[d]) * g_.inv_cell)) + 1);
    }
    const std::size_t ncells = static_cast<std::size_t>(g_.n[0] * g_.n[1] * g_.n[2]);
    // Counting sort of nodes into cells: cell_start[c] .. cell_start[c+1] in cell_nodes.
    std::vector<std::size_t> cell_of(n);
    cell_start_.assign(ncells + 1, 0);
    for (std::size_t k = 0; k < n; ++k) {
      const std::size_t i = point(k);
      cell_of[k] = g_.index(g_.cell_of(x[3 * i], 0), g_.cell_of(x[3 * i + 1], 1),
                            g_.cell_of(x[3 * i + 2], 2));
      ++cell_start_[cell_of[k] + 1];
    }
    std::partial_sum(cell_start_.begin(), cell_start_.end(), cell_start_.begin());
    cell_nodes_.resize(n);
    std::vector<std::size_t> fill(cell_start_.begin(), cell_start_.end() - 1);
    for (std::size_t k = 0; k < n; ++k)
      cell_nodes_[fill[cell_of[k]]++] = static_cast<std::uint32_t>(point(k));
  }

  template <class Emit>
  void visit(std::size_t i, Emit&& emit) const {
    const double xi = x_[3 * i], yi = x_[3 * i + 1], zi = x_[3 * i + 2];
    const long ci = g_.cell_of(xi, 0), cj = g_.cell_of(yi, 1), ck = g_.cell_of(zi, 2);
    for (long k = std::max(0L, ck - 1); k <= std::min(g_.n[2] - 1, ck + 1); ++k)
      for (long j = std::max(0L, cj - 1); j <= std::min(g_.n[1] - 1, cj + 1); ++j)
        for (long c = std::max(0L, ci - 1); c <= std::min(g_.n[0] - 1, ci + 1); ++c) {
          const std::size_t cell = g_.index(c, j, k);
          for (std::size_t s = cell_start_[cell]; s < cell_start_[cell + 1]; ++s) {
            const std::uint32_t m = cell_nodes_[s];
            if (m == i) continue;
            const double dx = x_[3 * m] - xi, dy = x_[3 * m + 1] - yi, dz = x_[3 * m + 2] - zi;
            const double h = std::max(h_[i], h_[m]);
            if (dx * dx + dy * dy + dz * dz <= h * h) emit(m);
          }
        }
  }

 private:
  std::span<const double> x_, h_;
  Grid g_{};
  std::vector<std::size_t> cell_start_;
  std::vector<std::uint32_t> cell_nodes_;
};

// Rows of the nodes query(r), r < rows (two passes: count, then fill; each row ascending).
template <class Query>
Families families_of(const Search& search, std::size_t rows, Query&& query) {
  Families fam;
  fam.offset.assign(rows + 1, 0);
  std::vector<std::uint64_t> count(rows);
#pragma omp parallel for schedule(dynamic, 1024)
  for (std::size_t r = 0; r < rows; ++r) {
    std::uint64_t c = 0;
    search.visit(query(r), [&](std::uint32_t) { ++c; });
    count[r] = c;
  }
  for (std::size_t r = 0; r < rows; ++r) fam.offset[r + 1] = fam.offset[r] + count[r];
  fam.neighbor.resize(fam.offset[rows]);
#pragma omp parallel for schedule(dynamic, 1024)
  for (std::size_t r = 0; r < rows; ++r) {
    std::uint64_t at = fam.offset[r];
    search.visit(query(r), [&](std::uint32_t m) { fam.neighbor[at++] = m; });
    std::sort(fam.neighbor.begin() + static_cast<std::ptrdiff_t>(fam.offset[r]),
              fam.neighbor.begin() + static_cast<std::ptrdiff_t>(fam.offset[r + 1]));
  }
  return fam;
}

}  // namespace

Families find_families(std::span<const double> x, std::span<const double> horizon) {
  const Search search(x, horizon);
  return families_of(search, horizon.size(), [](std::size_t r) { return r; });
}

Families find_families(std::span<const double> x, std::span<const double> horizon,
                       std::span<const std::uint32_t> query,
                       const std::vector<std::uint32_t>* points) {
  const Search search(x, horizon, points);
  return families_of(search, query.size(), [&](std::size_t r) { return query[r]; });
}

std::vector<std::uint32_t> count_neighbors(std::span<const double> x,
                                           std::span<const double> horizon, std::size_t begin,
                                           std::size_t end,
                                           const std::vector<std::uint32_t>* points) {
  const Search search(x, horizon, points);
  std::vector<std::uint32_t> count(end - begin);
#pragma omp parallel for schedule(dynamic, 1024)
  for (std::size_t i = begin; i < end; ++i) {
    std::uint32_t c = 0;
    search.visit(i, [&](std::uint32_t) { ++c; });
    count[i - begin] = c;
  }
  return count;
}

namespace {
std::uint64_t spread3(std::uint64_t v) {  // 21 bits -> every third bit of 63
  v &= 0x1fffff;
  v = (v | v << 32) & 0x1f00000000ffffULL;
  v = (v | v << 16) & 0x1f0000ff0000ffULL;
  v = (v | v << 8) & 0x100f00f00f00f00fULL;
  v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
  v = (v | v << 2) & 0x1249249249249249ULL;
  return v;
}
}  // namespace

std::uint64_t morton_key(const double* p, const double* lo, double cell) {
  std::uint64_t k = 0;
  for (int d = 0; d < 3; ++d) {
    const double q = std::floor((p[d] - lo[d]) / cell);
    const auto c = static_cast<std::uint64_t>(std::clamp(q, 0.0, 2097151.0));
    k |= spread3(c) << d;
  }
  return k;
}

std::vector<std::uint32_t> morton_order(std::span<const double> x, double cell) {
  const std::size_t n = x.size() / 3;
  std::vector<std::uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  if (n == 0) return order;
  double lo[3] = {x[0], x[1], x[2]};
  for (std::size_t i = 0; i < n; ++i)
    for (int d = 0; d < 3; ++d) lo[d] = std::min(lo[d], x[3 * i + d]);
  std::vector<std::uint64_t> key(n);
  for (std::size_t i = 0; i < n; ++i) key[i] = morton_key(&x[3 * i], lo, cell);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::uint32_t a, std::uint32_t b) { return key[a] < key[b]; });
  return order;
}

}  // namespace peridot::neighbor
