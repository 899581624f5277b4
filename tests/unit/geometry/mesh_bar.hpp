#pragma once
// The bar of the mesh readers' tests (Mesh.HexMeshBarRunsAsTheLatticeBar,
// Exodus.HexMeshBarRunsAsTheLatticeBar): 30 x 6 x 4 mm of 1 mm hexes aligned with the lattice,
// one end a mesh set `end`. Given a block's `nodes:` entry that reads such a mesh, the block runs
// as the lattice bar does: the same nodes, volumes and node set (6 x 4 nodes), and after 100
// steps of a stretching and bending velocity field with the end held, the same displacements to
// 1e-9 of the largest.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "../../support.hpp"

namespace peridot::test {

// nodes: the block's nodes entry as YAML flow text ("{mesh: bar.msh, group: bar}"); label
// names the mesh in failure messages.
inline void expect_mesh_bar_runs_as_the_lattice_bar(const std::string& nodes,
                                                    const std::string& label) {
  const std::string rest =
      "materials: {m: {model: pmb, density: 8000, youngs_modulus: 200.0e9}}\n"
      "initial_conditions: [{block: b, velocity: [\"2*sin(pi*x/0.03)\", \"x/0.03\", 0]}]\n"
      "boundary_conditions: [{node_set: end, displacement: {x: 0, y: 0, z: 0}}]\n"
      "solver: {final_time: 1.0}\n";
  const std::string disc = "discretization: {spacing: 1.0e-3, horizon_factor: 3.015}\n";
  auto lattice = problem_from_yaml(
      disc +
      "blocks: [{name: b, material: m, shape: {box: {min: [0, 0, 0], max: [0.03, 0.006, "
      "0.004]}}}]\n"
      "node_sets: {end: {box: {min: [-1, -1, -1], max: [0.001, 1, 1]}}}\n" +
      rest);
  auto mesh = problem_from_yaml(
      disc + fmt::format("blocks: [{{name: b, material: m, nodes: {}}}]\n", nodes) +
      "node_sets: {end: {mesh_set: end}}\n" + rest);
  const Model &a = lattice->model, &b = mesh->model;
  ASSERT_EQ(a.num_nodes, b.num_nodes) << label;
  ASSERT_EQ(lattice->node_sets[0].nodes.size(), 6u * 4);
  ASSERT_EQ(mesh->node_sets[0].nodes.size(), 6u * 4) << label;
  // The mesh's node at each lattice node (the orders may differ: a Morton cell holds two nodes
  // where a centroid rounds below its lattice point's cell).
  auto cell = [](const Model& m, std::size_t i) {
    std::array<long, 3> c;
    for (int d = 0; d < 3; ++d) c[d] = std::lround(m.x[3 * i + d] / 1e-4);
    return c;
  };
  std::map<std::array<long, 3>, std::size_t> lattice_at;
  for (std::size_t i = 0; i < a.num_nodes; ++i) lattice_at[cell(a, i)] = i;
  std::vector<std::size_t> match(b.num_nodes);
  for (std::size_t j = 0; j < b.num_nodes; ++j) {
    const auto it = lattice_at.find(cell(b, j));
    ASSERT_NE(it, lattice_at.end()) << label << ": no lattice node at mesh node " << j;
    match[j] = it->second;
    for (int d = 0; d < 3; ++d) ASSERT_NEAR(a.x[3 * match[j] + d], b.x[3 * j + d], 1e-15) << label;
    ASSERT_NEAR(a.volume[match[j]], b.volume[j], 1e-13 * b.volume[j]) << label;
  }
  ExplicitSolver sa = explicit_solver(*lattice), sb = explicit_solver(*mesh);
  sa.initialize(false);
  sb.initialize(false);
  for (int s = 0; s < 100; ++s) {
    sa.step(false);
    sb.step(false);
  }
  double umax = 0, diff = 0;
  for (std::size_t j = 0; j < b.num_nodes; ++j)
    for (int d = 0; d < 3; ++d) {
      umax = std::max(umax, std::abs(a.u[3 * match[j] + d]));
      diff = std::max(diff, std::abs(a.u[3 * match[j] + d] - b.u[3 * j + d]));
    }
  std::printf("%s: largest displacement %.6g m, largest difference from the lattice %.3g m\n",
              label.c_str(), umax, diff);
  EXPECT_GT(umax, 1e-7) << label;
  EXPECT_LE(diff, 1e-9 * umax) << label;
}

}  // namespace peridot::test
