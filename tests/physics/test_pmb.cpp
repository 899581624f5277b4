// PMB verification: homogeneous deformation against lattice sums computed here independently,
// force balance, bond-failure symmetry, the stable time step.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "../support.hpp"
#include "peridot/solver/explicit.hpp"

using namespace peridot;

namespace {

constexpr double kK = 1.6e11, kRho = 8000, kDx = 1e-3, kFactor = 3.015;

std::string cube_deck(int n, const std::string& extra_material, const std::string& ic) {
  const double L = n * kDx;
  return "discretization: {spacing: 1.0e-3, horizon_factor: 3.015}\n"
         "blocks:\n  - {name: cube, material: m, shape: {box: {min: [0, 0, 0], max: [" +
         std::to_string(L) + ", " + std::to_string(L) + ", " + std::to_string(L) +
         "]}}}\n"
         "materials:\n  m: {model: pmb, density: 8000, bulk_modulus: 1.6e11" +
         extra_material +
         "}\n"
         "initial_conditions:\n" +
         ic + "solver: {final_time: 1.0e-6}\n";
}

}  // namespace

TEST(Pmb, IsotropicStretchEnergyMatchesLatticeSum) {
  const double s = 1e-4;
  auto prob = test::problem_from_yaml(
      cube_deck(15, "", "  - {block: cube, displacement: [\"1e-4*x\", \"1e-4*y\", \"1e-4*z\"]}\n"));
  prob->compute_forces(true, nullptr);
  const Model& m = prob->model;
  const std::size_t i = test::nearest_node(m, 7.5e-3, 7.5e-3, 7.5e-3);
  const double delta = kFactor * kDx;
  const double c = 18 * kK / (std::numbers::pi * std::pow(delta, 4));
  // W = 1/2 sum_j w V_j with w = c s^2 |xi| / 2.
  const double expect =
      test::lattice_sum3(kFactor,
                         [&](int, int, int, double r) { return 0.25 * c * s * s * r * kDx; }) *
      kDx * kDx * kDx;
  EXPECT_NEAR(m.strain_energy_density[i], expect, 1e-10 * expect);
  // The lattice sum differs from the continuum (9/2) K s^2 by the discretisation error only.
  EXPECT_NEAR(expect / (4.5 * kK * s * s), 1.0, 0.25);
  // Zero net force at a bulk node, and over the whole body (bond forces are pairwise equal).
  const double scale = c * s *
                       test::lattice_sum3(kFactor, [](int, int, int, double) { return 1.0; }) *
                       kDx * kDx * kDx * kDx;
  for (int d = 0; d < 3; ++d) EXPECT_LT(std::abs(m.f[3 * i + d]), 1e-9 * scale);
  for (int d = 0; d < 3; ++d) {
    double total = 0;
    for (std::size_t k = 0; k < m.num_nodes; ++k) total += m.f[3 * k + d] * m.volume[k];
    EXPECT_LT(std::abs(total), 1e-9 * scale * kDx * kDx * kDx * m.num_nodes);
  }
}

TEST(Pmb, UniaxialStrainEnergyMatchesLatticeSum) {
  const double e = 2e-4;
  auto prob = test::problem_from_yaml(
      cube_deck(15, "", "  - {block: cube, displacement: [\"2e-4*x\", \"0\", \"0\"]}\n"));
  prob->compute_forces(true, nullptr);
  const Model& m = prob->model;
  const std::size_t i = test::nearest_node(m, 7.5e-3, 7.5e-3, 7.5e-3);
  const double delta = kFactor * kDx;
  const double c = 18 * kK / (std::numbers::pi * std::pow(delta, 4));
  // Exact stretch of a bond under u = e x: s = sqrt((1+e)^2 a^2 + b^2 + c^2)/r - 1.
  const double expect =
      test::lattice_sum3(kFactor,
                         [&](int a, int b, int cc, double r) {
                           const double s =
                               std::sqrt((1 + e) * (1 + e) * a * a + b * b + cc * cc) / r - 1;
                           return 0.25 * c * s * s * r * kDx;
                         }) *
      kDx * kDx * kDx;
  EXPECT_NEAR(m.strain_energy_density[i], expect, 1e-9 * expect);
}

TEST(Pmb, CriticalStretchFromFractureEnergy) {
  const double G0 = 100.0;
  auto prob = test::problem_from_yaml(cube_deck(6, ", failure: {fracture_energy: 100}",
                                                "  - {block: cube, velocity: [0, 0, 0]}\n"));
  const double delta = kFactor * kDx;
  EXPECT_NEAR(prob->materials[0]->critical_stretch(), std::sqrt(5 * G0 / (9 * kK * delta)), 1e-15);
  // And the energy to break every bond across a plane, per unit area, is G0 in the continuum:
  // G0 = pi c s0^2 delta^5 / 10.
  const double c = prob->materials[0]->micromodulus();
  const double s0 = prob->materials[0]->critical_stretch();
  EXPECT_NEAR(std::numbers::pi * c * s0 * s0 * std::pow(delta, 5) / 10, G0, 1e-9 * G0);
}

TEST(Pmb, YoungsModulusImpliesBulkModulusAtQuarterPoisson) {
  auto prob = test::problem_from_yaml(
      "discretization: {spacing: 1.0}\nblocks: [{name: b, material: m, shape: {box: {min: [0,0,0], "
      "max: [4,4,4]}}}]\nmaterials: {m: {model: pmb, density: 1, youngs_modulus: 3.0}}\n"
      "solver: {final_time: 1}\n");
  EXPECT_DOUBLE_EQ(prob->materials[0]->bulk_modulus(), 2.0);  // K = E / (3 (1 - 2/4))
}

TEST(Pmb, StableTimeStepMatchesSillingAskariBound) {
  auto prob =
      test::problem_from_yaml(cube_deck(12, "", "  - {block: cube, velocity: [0, 0, 0]}\n"));
  const double delta = kFactor * kDx;
  const double c = 18 * kK / (std::numbers::pi * std::pow(delta, 4));
  // A bulk node has the full family: the bound is set there.
  const double sum =
      test::lattice_sum3(kFactor, [&](int, int, int, double r) { return c / (r * kDx); }) * kDx *
      kDx * kDx;
  EXPECT_NEAR(prob->stable_time_step, std::sqrt(2 * kRho / sum), 1e-12 * prob->stable_time_step);
  EXPECT_NEAR(prob->time_step, 0.8 * prob->stable_time_step, 1e-20);
}

// Viscous bonds lower the stable time step of their block (PmbMaterial::stable_time_step): the
// run's is the model's bound from the elastic one, (sqrt(1 + z^2) - z) dt_e with z = tau / dt_e.
TEST(Pmb, ViscousBondsLowerTheStableTimeStep) {
  auto prob = test::problem_from_yaml(
      cube_deck(8, ", damping_time: 3.0e-7", "  - {block: cube, velocity: [0, 0, 0]}\n"));
  const double elastic = stable_time_step(prob->model, prob->pairs);
  const double z = 3.0e-7 / elastic;
  EXPECT_DOUBLE_EQ(prob->stable_time_step, elastic * (std::sqrt(1 + z * z) - z));
  EXPECT_LT(prob->stable_time_step, 0.5 * elastic);
  EXPECT_EQ(prob->time_step, 0.8 * prob->stable_time_step);
}

TEST(Pmb, BondFailureIsSymmetric) {
  // Radial expansion at a high rate: bonds break throughout; check both ends agree.
  auto prob = test::problem_from_yaml(
      cube_deck(12, ", failure: {critical_stretch: 2.0e-3}",
                "  - {block: cube, velocity: [\"8e3*(x-0.006)\", \"6e3*(y-0.006)\", "
                "\"4e3*(z-0.006)\"]}\n"));
  Model& m = prob->model;
  ExplicitSolver solver = test::explicit_solver(*prob);
  solver.initialize(false);
  for (int s = 0; s < 150; ++s) solver.step(false);
  const std::size_t broken = count_broken(m);
  EXPECT_GT(broken, m.num_bonds() / 10);
  EXPECT_LT(broken, m.num_bonds());
  for (std::size_t i = 0; i < m.num_nodes; ++i)
    for (auto k = m.families.offset[i]; k < m.families.offset[i + 1]; ++k) {
      const std::size_t back = test::reverse_bond(m, i, m.families.neighbor[k]);
      ASSERT_NE(back, std::string::npos);
      ASSERT_EQ(m.intact[k], m.intact[back]) << "bond " << i << " -> " << m.families.neighbor[k];
    }
}
