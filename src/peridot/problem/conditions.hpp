#pragma once
// The loads of a built Problem (build_problem, problem.cpp): the nodes a node set or block
// selects, initial conditions, boundary conditions (prescribed dofs, body forces, temperature
// changes, pressures on the lattice's exposed facets). Internal to problem/.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "peridot/config/config.hpp"
#include "peridot/geometry/shape.hpp"
#include "peridot/problem/problem.hpp"

namespace peridot {

// The index of the deck's block of that name.
std::size_t block_index(const config::Config& cfg, const std::string& name);

// Selects the nodes of the given blocks (all when empty) inside region (all when null).
std::vector<std::uint32_t> select_nodes(const Model& m, const std::vector<std::size_t>& blocks,
                                        const geometry::Shape* region, double tol);

// The local nodes of a condition's node set or block.
std::vector<std::uint32_t> target_nodes(const Problem& p, const config::Config& cfg,
                                        const config::Target& t);

// Initial velocities and displacements, in deck order (after the node sets).
void apply_initial_conditions(Problem& p, const config::Config& cfg);

// The boundary conditions into p.loads (the last condition on a dof wins), each checked at
// t = 0. total: the owned nodes; facets: each owned node's exposed facets (where the deck has a
// pressure).
void build_loads(Problem& p, const config::Config& cfg, std::size_t total,
                 const std::vector<std::uint8_t>& facets);

}  // namespace peridot
