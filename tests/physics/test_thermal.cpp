// Thermal strain (Zhou, Gu & Wang 2015: s - alpha dT in place of s), PMB and LPS: free thermal
// expansion is stress free, a clamped block carries exactly the force of the opposite mechanical
// strain, and a free heated block oscillates about the thermal strain.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "../support.hpp"
#include "peridot/solver/explicit.hpp"

using namespace peridot;

namespace {

constexpr double kAlpha = 1e-5, kDT = 100, kStrain = kAlpha * kDT, kK = 1.6e11;

const char* kModels[] = {"pmb", "lps"};

std::string material(const std::string& model) {
  return model == "pmb" ? "model: pmb, density: 8000, bulk_modulus: 1.6e11, thermal_expansion: 1e-5"
                        : "model: lps, density: 8000, bulk_modulus: 1.6e11, shear_modulus: 7.9e10, "
                          "thermal_expansion: 1e-5";
}

// A cube of n^3 spacings; heated: temperature change 100 K on every node.
std::string cube_deck(int n, const std::string& model, bool heated, double strain) {
  const double L = n * 1e-3;
  return fmt::format(
      "discretization: {{spacing: 1.0e-3, horizon_factor: 3.015}}\n"
      "blocks: [{{name: c, material: m, shape: {{box: {{min: [0, 0, 0], max: [{}, {}, {}]}}}}}}]\n"
      "materials: {{m: {{{}}}}}\n"
      "initial_conditions: [{{block: c, displacement: [\"{}*x\", \"{}*y\", \"{}*z\"]}}]\n"
      "{}"
      "solver: {{final_time: 1.0e-5}}\n",
      L, L, L, material(model), strain, strain, strain,
      heated ? "boundary_conditions: [{block: c, temperature_change: \"100\"}]\n" : "");
}

double max_force(const Model& m) {
  double f = 0;
  for (std::size_t k = 0; k < 3 * m.num_nodes; ++k) f = std::max(f, std::abs(m.f[k]));
  return f;
}

// Sets u = strain * x on every node.
void set_uniform_strain(Model& m, double strain) {
  for (std::size_t k = 0; k < 3 * m.num_nodes; ++k) m.u[k] = strain * m.x[k];
}

// Mean strain of the block: least-squares slope of u_d against x_d over all nodes, averaged
// over the three directions.
double mean_strain(const Model& m) {
  double slope = 0;
  for (int d = 0; d < 3; ++d) {
    double sx = 0, su = 0, sxx = 0, sxu = 0;
    const double n = static_cast<double>(m.num_nodes);
    for (std::size_t i = 0; i < m.num_nodes; ++i) {
      const double x = m.x[3 * i + d], u = m.u[3 * i + d];
      sx += x;
      su += u;
      sxx += x * x;
      sxu += x * u;
    }
    slope += (n * sxu - sx * su) / (n * sxx - sx * sx);
  }
  return slope / 3;
}

}  // namespace

TEST(Thermal, FreeExpansionIsStressFree) {
  for (const std::string model : kModels) {
    // Reference scale: the same strain applied mechanically (no temperature change) loads the
    // surface nodes.
    auto mech = test::problem_from_yaml(cube_deck(8, model, false, kStrain));
    mech->compute_forces(true, nullptr);
    const double f_ref = max_force(mech->model);
    ASSERT_GT(f_ref, 0);

    auto prob = test::problem_from_yaml(cube_deck(8, model, true, kStrain));
    Model& m = prob->model;
    ASSERT_EQ(m.temperature_change.size(), m.num_nodes);
    prob->compute_forces(true, nullptr);
    const double f_free = max_force(m);
    double w_max = 0;
    for (std::size_t i = 0; i < m.num_nodes; ++i)
      w_max = std::max(w_max, std::abs(m.strain_energy_density[i]));
    const double w_ref = 4.5 * kK * kStrain * kStrain;

    // The strain at which the force on the most loaded node vanishes: forces are exactly linear
    // in a uniform dilation (the bond directions do not change), so two evaluations give it.
    set_uniform_strain(m, 0);
    prob->compute_forces(false, nullptr);
    std::size_t k = 0;
    for (std::size_t q = 0; q < 3 * m.num_nodes; ++q)
      if (std::abs(m.f[q]) > std::abs(m.f[k])) k = q;
    const double f0 = m.f[k];
    set_uniform_strain(m, 2 * kStrain);
    prob->compute_forces(false, nullptr);
    const double f2 = m.f[k];
    const double zero = 2 * kStrain * f0 / (f0 - f2);
    std::printf(
        "%s free thermal expansion: max |f| = %.3e (mechanical %.3e, ratio %.1e), max W = %.1e "
        "(%.1e of 4.5 K (alpha dT)^2); zero-force strain / (alpha dT) - 1 = %.2e\n",
        model.c_str(), f_free, f_ref, f_free / f_ref, w_max, w_max / w_ref, zero / kStrain - 1);
    // Stress free: every node's force below 1e-9 of the mechanical one (round-off of the stretch
    // at 1e-3 is 1e-13 relative), the energy below 1e-12 of the mechanical one.
    EXPECT_LT(f_free, 1e-9 * f_ref) << model;
    EXPECT_LT(w_max, 1e-12 * w_ref) << model;
    // The free block's equilibrium strain is the thermal strain: within 1e-6 of alpha dT.
    EXPECT_NEAR(zero, kStrain, 1e-6 * kStrain) << model;
  }
}

TEST(Thermal, ClampedBlockCarriesThermalForce) {
  for (const std::string model : kModels) {
    auto clamped = test::problem_from_yaml(cube_deck(8, model, true, 0.0));
    auto squeezed = test::problem_from_yaml(cube_deck(8, model, false, -kStrain));
    clamped->compute_forces(false, nullptr);
    squeezed->compute_forces(false, nullptr);
    const Model& a = clamped->model;
    const Model& b = squeezed->model;
    ASSERT_EQ(a.num_nodes, b.num_nodes);
    const double scale = max_force(b);
    double worst = 0;
    for (std::size_t k = 0; k < 3 * a.num_nodes; ++k)
      worst = std::max(worst, std::abs(a.f[k] - b.f[k]));
    std::printf("%s clamped heated block: max |f - f(u = -alpha dT x)| = %.2e of %.3e (%.1e)\n",
                model.c_str(), worst, scale, worst / scale);
    // Same stretch -alpha dT in every bond and the same bond directions: 1e-9 relative.
    EXPECT_GT(scale, 0) << model;
    EXPECT_LT(worst, 1e-9 * scale) << model;
  }
}

TEST(Thermal, FreeHeatedBlockOscillatesAboutThermalStrain) {
  // A free PMB cube of 8^3 spacings heated by 100 K at rest with u = 0: it expands and rings
  // about the thermal strain alpha dT (the stress-free state, Thermal.FreeExpansionIsStressFree);
  // the time average of the mean strain over many periods is alpha dT.
  auto prob = test::problem_from_yaml(cube_deck(8, "pmb", true, 0.0));
  Model& m = prob->model;
  ExplicitSolver solver = test::explicit_solver(*prob);
  solver.initialize(false);
  const int steps = 400;
  double sum = 0, lo = 1, hi = -1;
  int crossings = 0;
  double prev = mean_strain(m) - kStrain;
  for (int s = 1; s <= steps; ++s) {
    solver.step(false);
    const double strain = mean_strain(m);
    sum += strain;
    lo = std::min(lo, strain);
    hi = std::max(hi, strain);
    if ((strain - kStrain) * prev < 0) ++crossings;
    prev = strain - kStrain;
  }
  const double average = sum / steps;
  std::printf(
      "PMB heated free cube: %d steps of %.3e s, mean strain in [%.3e, %.3e], %d crossings of "
      "alpha dT, time average / (alpha dT) = %.4f\n",
      steps, prob->time_step, lo, hi, crossings, average / kStrain);
  // It does oscillate (several periods, amplitude of order alpha dT) ...
  EXPECT_GE(crossings, 6);
  EXPECT_GT(hi - lo, 0.5 * kStrain);
  // ... about alpha dT: time average within 5%.
  EXPECT_NEAR(average, kStrain, 0.05 * kStrain);
}
