#pragma once
// Deterministic reductions over the owned nodes of every rank: the terms are formed in parallel
// (core/reduce.hpp), then added by par::reproducible_sum, whose result does not depend on the
// number of threads or ranks, or on the order of the nodes. A collective: every rank calls it.
#include <cstddef>
#include <utility>

#include "peridot/core/reduce.hpp"
#include "peridot/parallel/comm.hpp"

namespace peridot {

template <class F>
double deterministic_sum(std::size_t n, F&& term) {
  return par::reproducible_sum(parallel_terms(n, std::forward<F>(term)), n);
}

}  // namespace peridot
