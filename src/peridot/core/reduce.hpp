#pragma once
// Deterministic parallel reductions: the sum is formed over fixed chunks of the index range
// (independent of the thread count), then the chunk sums are added in order. The result is
// bitwise identical for any number of threads.
#include <cstddef>
#include <vector>

namespace peridot {

inline constexpr std::size_t kReduceChunk = 4096;

template <class F>
double deterministic_sum(std::size_t n, F&& term) {
  const std::size_t chunks = (n + kReduceChunk - 1) / kReduceChunk;
  std::vector<double> partial(chunks, 0.0);
#pragma omp parallel for schedule(static) if (chunks > 1)
  for (std::size_t c = 0; c < chunks; ++c) {
    const std::size_t end = (c + 1) * kReduceChunk < n ? (c + 1) * kReduceChunk : n;
    double s = 0.0;
    for (std::size_t i = c * kReduceChunk; i < end; ++i) s += term(i);
    partial[c] = s;
  }
  double total = 0.0;
  for (double p : partial) total += p;
  return total;
}

}  // namespace peridot
