#pragma once
// Helpers shared by the tests: build a problem from deck text, find a node, the reverse bond.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>

#include "peridot/config/config.hpp"
#include "peridot/problem/problem.hpp"

namespace peridot::test {

inline std::unique_ptr<Problem> problem_from_yaml(const std::string& yaml) {
  const config::Config cfg = config::parse_deck(yaml, "test.yaml", ".");
  return build_problem(cfg);
}

// Index of the node nearest to p.
inline std::size_t nearest_node(const Model& m, double x, double y, double z) {
  std::size_t best = 0;
  double bd = INFINITY;
  for (std::size_t i = 0; i < m.num_nodes; ++i) {
    const double d = std::hypot(m.x[3 * i] - x, m.x[3 * i + 1] - y, m.x[3 * i + 2] - z);
    if (d < bd) {
      bd = d;
      best = i;
    }
  }
  return best;
}

// Position in the bond arrays of bond j -> i (families are sorted), or npos.
inline std::size_t reverse_bond(const Model& m, std::size_t i, std::size_t j) {
  const auto* b = m.families.neighbor.data() + m.families.offset[j];
  const auto* e = m.families.neighbor.data() + m.families.offset[j + 1];
  const auto* it = std::lower_bound(b, e, static_cast<std::uint32_t>(i));
  if (it == e || *it != i) return std::string::npos;
  return static_cast<std::size_t>(it - m.families.neighbor.data());
}

}  // namespace peridot::test
