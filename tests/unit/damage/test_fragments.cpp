// Fragments (damage/fragments.hpp): the connected sets of intact bonds between nodes that are
// not dust, labelled by their smallest serial index, with their node counts, masses, centres,
// momenta, sizes and extents, checked on a plate that pre-cracks cut into three pieces of known
// size and on bonds broken by hand; fragments and dust hold the body's mass.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "../../support.hpp"
#include "peridot/damage/fragments.hpp"

namespace peridot {
namespace {

// A 20 x 10 x 3 mm plate (600 nodes at 1 mm), cut by pre-cracks between node planes: at
// x = 11 mm through the whole plate, and at y = 5 mm from there on. The pieces: x < 11 mm
// (11 x 10 x 3 = 330 nodes), and the two halves of the rest (9 x 5 x 3 = 135 each), moving
// apart at (-1, 0, 0), (1, -0.5, 0) and (1, 0.5, 0) m/s.
constexpr const char* kPlate = R"yaml(
discretization: {spacing: 1.0e-3, horizon_factor: 3.015}
blocks:
  - {name: plate, material: m, shape: {box: {min: [0, 0, 0], max: [0.02, 0.01, 0.003]}}}
materials:
  m: {model: pmb, density: 2000, youngs_modulus: 1.0e9}
precracks:
  - {rectangle: {corner: [0.011, -1, -1], edge1: [0, 3, 0], edge2: [0, 0, 3]}}
  - {rectangle: {corner: [0.011, 0.005, -1], edge1: [1, 0, 0], edge2: [0, 0, 3]}}
initial_conditions:
  - {block: plate, velocity: ["x < 0.011 ? -1 : 1", "x < 0.011 ? 0 : (y < 0.005 ? -0.5 : 0.5)", 0]
}
solver: {time_step: 1.0e-8, steps: 1}
)yaml";

// Labels with the given dust threshold.
std::vector<double> labels(const Model& m, double max_damage = 0.5) {
  std::vector<double> damage, label;
  compute_damage(m, damage);
  label_fragments(m, damage, max_damage, label);
  return label;
}

TEST(Fragments, PrecracksCutAPlateIntoThreeKnownPieces) {
  auto p = test::problem_from_yaml(kPlate);
  const Model& m = p->model;
  // Dust only at damage 1, which no node has here.
  const std::vector<double> label = labels(m, 1.0);
  ASSERT_EQ(label.size(), m.num_local());
  // Each node's label is the smallest index of the nodes of its piece.
  auto piece = [&](std::size_t i) {
    const double x = m.x[3 * i], y = m.x[3 * i + 1];
    return x < 0.011 ? 0 : (y < 0.005 ? 1 : 2);
  };
  double smallest[3] = {1e300, 1e300, 1e300};
  for (std::size_t i = 0; i < m.num_nodes; ++i)
    smallest[piece(i)] = std::min(smallest[piece(i)], static_cast<double>(i));
  for (std::size_t i = 0; i < m.num_nodes; ++i) ASSERT_EQ(label[i], smallest[piece(i)]) << i;

  const FragmentSummary sum = fragment_statistics(m, label);
  const std::vector<Fragment>& f = sum.fragments;
  ASSERT_EQ(f.size(), 3u);
  EXPECT_EQ(sum.dust_mass, 0.0);
  EXPECT_EQ(f[0].nodes, 330u);  // the heaviest first
  EXPECT_EQ(f[1].nodes, 135u);
  EXPECT_EQ(f[2].nodes, 135u);
  EXPECT_LT(f[1].label, f[2].label);  // equal masses: the smaller label first
  const double cell = 1e-9, rho = 2000;
  EXPECT_NEAR(f[0].volume, 330 * cell, 1e-20);
  EXPECT_NEAR(f[0].mass, 330 * cell * rho, 1e-15);
  // Centres of the pieces' lattice points, and their rigid velocities and kinetic energies.
  EXPECT_NEAR(f[0].centre.x, 0.0055, 1e-12);
  EXPECT_NEAR(f[0].centre.y, 0.005, 1e-12);
  EXPECT_NEAR(f[0].centre.z, 0.0015, 1e-12);
  EXPECT_NEAR(f[1].centre.x, 0.0155, 1e-12);
  EXPECT_NEAR(f[1].centre.y, 0.0025, 1e-12);
  EXPECT_NEAR(f[2].centre.y, 0.0075, 1e-12);
  EXPECT_NEAR(f[0].velocity.x, -1.0, 1e-12);
  EXPECT_NEAR(f[1].velocity.x, 1.0, 1e-12);
  EXPECT_NEAR(f[1].velocity.y, -0.5, 1e-12);
  EXPECT_NEAR(f[2].velocity.y, 0.5, 1e-12);
  // Rigid motions: no kinetic energy about their own centres.
  EXPECT_NEAR(f[1].kinetic_energy, 0.0, 1e-20);
  EXPECT_NEAR(f[0].diameter, std::cbrt(6 * 330 * cell / M_PI), 1e-15);
  EXPECT_NEAR(f[0].extent, 0.010, 1e-12);  // 11 columns at 1 mm: 10 mm between the outer ones
  EXPECT_NEAR(f[1].extent, 0.008, 1e-12);
  EXPECT_NEAR(sum.mean_mass(), 600 * cell * rho / 3, 1e-15);
}

TEST(Fragments, DustAndTheMassTheyHold) {
  auto p = test::problem_from_yaml(kPlate);
  Model& m = p->model;
  // Every bond of one node of the big piece broken (both directions): it is a fragment alone.
  const std::size_t lone = test::nearest_node(m, 0.0045, 0.0045, 0.0015);
  for (std::uint64_t k = m.families.offset[lone]; k < m.families.offset[lone + 1]; ++k) {
    m.intact[k] = kBondBroken;
    m.intact[test::reverse_bond(m, lone, m.families.neighbor[k])] = kBondBroken;
  }
  // With max_damage 1 the node (damage 1) is dust; counted as a fragment it would need more.
  std::vector<double> label = labels(m, 1.0);
  EXPECT_EQ(label[lone], -1);
  FragmentSummary sum = fragment_statistics(m, label);
  ASSERT_EQ(sum.fragments.size(), 3u);
  EXPECT_EQ(sum.fragments[0].nodes, 329u);
  EXPECT_DOUBLE_EQ(sum.dust_mass, m.density[lone] * m.volume[lone]);
  // Fragments and dust hold the body's mass, to the round-off of 600 additions in two orders.
  double held = sum.dust_mass;
  for (const Fragment& g : sum.fragments) held += g.mass;
  EXPECT_NEAR(held, sum.total_mass, 600 * 2.3e-16 * sum.total_mass);
  EXPECT_NEAR(sum.total_mass, 600 * 1e-9 * 2000, 1e-15);
  // A low threshold makes dust of the nodes beside the cuts, which lost bonds.
  label = labels(m, 0.05);
  sum = fragment_statistics(m, label);
  EXPECT_GT(sum.dust_mass, 100 * 1e-9 * 2000);
  held = sum.dust_mass;
  for (const Fragment& g : sum.fragments) held += g.mass;
  EXPECT_NEAR(held, sum.total_mass, 600 * 2.3e-16 * sum.total_mass);
  // No pre-cracks: one fragment of every node, labelled 0.
  std::fill(m.intact.begin(), m.intact.end(), kBondIntact);
  label = labels(m);
  sum = fragment_statistics(m, label);
  ASSERT_EQ(sum.fragments.size(), 1u);
  EXPECT_EQ(sum.fragments[0].nodes, m.num_nodes);
  EXPECT_EQ(sum.fragments[0].label, 0);
  const std::set<double> distinct(label.begin(), label.end());
  EXPECT_EQ(distinct.size(), 1u);
}

}  // namespace
}  // namespace peridot
