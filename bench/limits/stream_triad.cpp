// STREAM-style triad a[i] = b[i] + s c[i] over arrays far larger than the caches, at the thread
// counts given (default 1 and 2). Each thread first-touches its own part of the arrays (static
// schedule, the same as the timed loop). Reports the best and the median of the repetitions in
// GB/s, counting 24 bytes per element (STREAM's convention: read b and c, write a; the
// write-allocate read of a is not counted, so the true traffic is up to 32 bytes/element).
// Usage: stream_triad [MiB per array = 512] [repetitions = 20] [threads...]
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <vector>

int main(int argc, char** argv) {
  const std::size_t mib = argc > 1 ? std::strtoul(argv[1], nullptr, 10) : 512;
  const int reps = argc > 2 ? std::atoi(argv[2]) : 20;
  std::vector<int> threads;
  for (int k = 3; k < argc; ++k) threads.push_back(std::atoi(argv[k]));
  if (threads.empty()) threads = {1, 2};
  const std::size_t n = mib * 1024 * 1024 / sizeof(double);
  std::unique_ptr<double[]> a(new double[n]), b(new double[n]), c(new double[n]);
  std::printf("triad: 3 arrays of %zu MiB (%zu doubles), %d repetitions, 24 bytes/element\n", mib,
              n, reps);
  for (int t : threads) {
    omp_set_num_threads(t);
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      a[i] = 0.0;
      b[i] = 1.0 + static_cast<double>(i % 7);
      c[i] = 2.0;
    }
    std::vector<double> gbs;
    const double s = 3.0;
    for (int r = 0; r < reps; ++r) {
      const auto t0 = std::chrono::steady_clock::now();
      double* A = a.get();
      const double* B = b.get();
      const double* C = c.get();
#pragma omp parallel for schedule(static)
      for (std::size_t i = 0; i < n; ++i) A[i] = B[i] + s * C[i];
      const double sec =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      gbs.push_back(24.0 * static_cast<double>(n) / sec / 1e9);
    }
    double check = 0;
    for (std::size_t i = 0; i < n; i += 4096) check += a[i] - (b[i] + s * c[i]);
    std::sort(gbs.begin(), gbs.end());
    std::printf("threads %d: best %.2f GB/s, median %.2f GB/s, worst %.2f GB/s (check %g)\n", t,
                gbs.back(), gbs[gbs.size() / 2], gbs.front(), check);
  }
  return 0;
}
