#pragma once
// The node-set columns of a run's history, shared by the explicit and the quasi-static runs.
#include <cstdint>
#include <vector>

#include "peridot/loading/loads.hpp"
#include "peridot/model/model.hpp"
#include "peridot/parallel/comm.hpp"

namespace peridot {

// Appends to row, over the set's nodes on every rank (reproducible sums, a collective): the
// force on them (x, y, z), their mean displacement, and with dof_of and reaction (the index of
// each prescribed dof, -1 elsewhere, and the reactions by that index) the sum of their
// reactions.
inline void append_node_set_values(std::vector<double>& row, const Model& m, const NodeSetData& ns,
                                   const std::vector<std::int64_t>* dof_of = nullptr,
                                   const std::vector<double>* reaction = nullptr) {
  const std::size_t k = dof_of ? 9 : 6, n = ns.nodes.size();
  std::vector<double> terms(k * n, 0.0);
  for (std::size_t q = 0; q < n; ++q)
    for (int c = 0; c < 3; ++c) {
      const std::size_t i = ns.nodes[q];
      terms[k * q + c] = m.f[3 * i + c] * m.volume[i];
      terms[k * q + 3 + c] = m.u[3 * i + c];
      if (dof_of && (*dof_of)[3 * i + c] >= 0)
        terms[k * q + 6 + c] = (*reaction)[static_cast<std::size_t>((*dof_of)[3 * i + c])];
    }
  const auto sums = par::reproducible_sums(terms.data(), n, k);
  for (int c = 0; c < 3; ++c) row.push_back(sums[c]);
  for (int c = 0; c < 3; ++c) row.push_back(sums[3 + c] / static_cast<double>(ns.global_size));
  if (dof_of)
    for (int c = 0; c < 3; ++c) row.push_back(sums[6 + c]);
}

}  // namespace peridot
