#pragma once
// Reductions within one process: the terms of a sum formed in parallel over the threads. Adding
// them is left to the caller, in an order that does not depend on the number of threads
// (parallel/reduce.hpp adds them over every rank, reproducibly). Nothing here knows of ranks.
#include <cstddef>
#include <vector>

namespace peridot {

// term(i) for i in [0, n), formed in parallel (on one thread for small n) into a buffer that
// stays valid until the next call with the same F on the same thread. The buffer keeps its
// capacity between calls (solvers call this every iteration).
template <class F>
const double* parallel_terms(std::size_t n, F&& term) {
  thread_local std::vector<double> terms;
  terms.resize(n);
  double* t = terms.data();  // not `terms` inside the region: each thread has its own
#pragma omp parallel for schedule(static) if (n > 4096)
  for (std::size_t i = 0; i < n; ++i) t[i] = term(i);
  return t;
}

}  // namespace peridot
