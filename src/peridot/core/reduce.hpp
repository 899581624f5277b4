#pragma once
// Deterministic reductions over the owned nodes of every rank: the terms are formed in parallel,
// then added by par::reproducible_sum, whose result does not depend on the number of threads or
// ranks, or on the order of the nodes. A collective: every rank calls it.
#include <cstddef>
#include <vector>

#include "peridot/parallel/comm.hpp"

namespace peridot {

template <class F>
double deterministic_sum(std::size_t n, F&& term) {
  // The terms' buffer keeps its capacity between calls (solvers call this every iteration).
  thread_local std::vector<double> terms;
  terms.resize(n);
  double* t = terms.data();  // not `terms` inside the region: each thread has its own
#pragma omp parallel for schedule(static) if (n > 4096)
  for (std::size_t i = 0; i < n; ++i) t[i] = term(i);
  return par::reproducible_sum(t, n);
}

}  // namespace peridot
