// Viscoelastic state-based solid (material/viscoelastic.hpp): the shear force after a step
// strain relaxes as mu [(1 - lambda) + lambda exp(-t/tau)] (3D and plane strain), the bulk
// response is elastic, lambda = 0 is LPS, and the energy balance closes with the dashpots'
// dissipation.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>

#include "../support.hpp"
#include "peridot/solver/explicit.hpp"

using namespace peridot;

namespace {

constexpr double kK = 1.6e11, kG = 7.9e10, kTau = 1.0e-6;

std::string material(double lambda) {
  return fmt::format(
      "{{model: viscoelastic, density: 8000, bulk_modulus: {}, shear_modulus: {}, "
      "relaxation_fraction: {}, relaxation_time: {}}}",
      kK, kG, lambda, kTau);
}

std::string cube_deck(int n, const std::string& mat) {
  const double L = n * 1e-3;
  return fmt::format(
      "discretization: {{spacing: 1.0e-3, horizon_factor: 3.015}}\n"
      "blocks: [{{name: cube, material: m, shape: {{box: {{min: [0, 0, 0], max: [{}, {}, "
      "{}]}}}}}}]\n"
      "materials: {{m: {}}}\n"
      "solver: {{final_time: 1.0e-6}}\n",
      L, L, L, mat);
}

std::string plate_deck(int n, const std::string& mat) {
  const double L = n * 1e-3;
  return fmt::format(
      "discretization: {{spacing: 1.0e-3, horizon_factor: 3.015, dimension: 2, thickness: "
      "1.0e-3, plane: strain}}\n"
      "blocks: [{{name: p, material: m, shape: {{rectangle: {{min: [0, 0], max: [{}, {}]}}}}}}]\n"
      "materials: {{m: {}}}\n"
      "solver: {{final_time: 1.0e-6}}\n",
      L, L, mat);
}

// The force the half y > c exerts... the sum of the force densities x volumes of the nodes with
// y > c: the force across the plane y = c (the bonds within the half cancel in pairs).
std::array<double, 3> half_force(const Model& m, double c) {
  std::array<double, 3> f = {0, 0, 0};
  for (std::size_t i = 0; i < m.num_nodes; ++i)
    if (m.x[3 * i + 1] > c)
      for (int d = 0; d < 3; ++d) f[d] += m.f[3 * i + d] * m.volume[i];
  return f;
}

// Holds the displacement u(x) on every node from t = 0 and records the force across y = c at
// each step of dt (history advanced and committed as the explicit solver does).
std::vector<std::array<double, 3>> held(Problem& prob, double c, double dt, int steps,
                                        const std::array<double, 9>& grad) {
  Model& m = prob.model;
  for (std::size_t i = 0; i < m.num_nodes; ++i)
    for (int a = 0; a < 3; ++a) {
      double u = 0;
      for (int b = 0; b < 3; ++b)
        u += grad[3 * a + b] * (m.x[3 * i + b] - (b < m.dimension ? c : 0.0));
      m.u[3 * i + a] = u;
    }
  std::vector<std::array<double, 3>> out;
  for (int s = 0; s <= steps; ++s) {
    m.history_dt = s == 0 ? 0.0 : dt;
    prob.compute_forces(false, nullptr);
    m.state.commit();
    out.push_back(half_force(m, c));
  }
  return out;
}

}  // namespace

TEST(Viscoelastic, ShearForceRelaxesAsTheStandardLinearSolid) {
  // Simple shear u_x = g (y - c) held from t = 0. The bonds that cross y = c join nodes whose
  // families are symmetric under y -> -y about them, so their dilatation is 0 and their force is
  // deviatoric: the force across the plane is F(0) [(1 - lambda) + lambda exp(-t/tau)].
  const double lambda = 0.6, dt = kTau / 20;
  for (int dim : {3, 2}) {
    auto prob = test::problem_from_yaml(dim == 3 ? cube_deck(11, material(lambda))
                                                 : plate_deck(21, material(lambda)));
    const double c = dim == 3 ? 5.5e-3 : 10.5e-3;
    const auto f = held(*prob, c, dt, 100, {0, 1e-4, 0, 0, 0, 0, 0, 0, 0});
    double worst = 0;
    for (int s : {10, 20, 40, 60, 100}) {
      const double t = s * dt, want = (1 - lambda) + lambda * std::exp(-t / kTau);
      const double got = f[s][0] / f[0][0];
      worst = std::max(worst, std::abs(got / want - 1));
      std::printf("%dD shear step: t/tau = %.1f  F/F0 = %.6f  SLS %.6f\n", dim, t / kTau, got,
                  want);
    }
    EXPECT_LT(worst, 0.02) << dim << "D";
    EXPECT_GT(std::abs(f[0][0]), 0.0);
  }
}

TEST(Viscoelastic, BulkResponseIsElastic) {
  // Isotropic expansion held: e^d = 0 in every bond (theta = 3 s exactly), nothing relaxes.
  auto prob = test::problem_from_yaml(cube_deck(9, material(0.9)));
  const double s = 1e-4;
  const auto f = held(*prob, 4.5e-3, kTau / 10, 50, {s, 0, 0, 0, s, 0, 0, 0, s});
  EXPECT_GT(std::abs(f[0][1]), 0.0);
  EXPECT_NEAR(f[50][1] / f[0][1], 1.0, 1e-12);
}

TEST(Viscoelastic, ZeroRelaxationFractionIsLps) {
  // lambda = 0 against LPS on a random state, over several steps: the same forces to round-off.
  const std::string lps =
      fmt::format("{{model: lps, density: 8000, bulk_modulus: {}, shear_modulus: {}}}", kK, kG);
  auto a = test::problem_from_yaml(cube_deck(8, material(0.0)));
  auto b = test::problem_from_yaml(cube_deck(8, lps));
  test::randomize_state(a->model);
  test::randomize_state(b->model);
  double worst = 0, scale = 0;
  for (int s = 0; s < 5; ++s) {
    for (auto* p : {a.get(), b.get()}) {
      for (std::size_t k = 0; k < p->model.u.size(); ++k) p->model.u[k] *= 1.1;
      p->model.history_dt = 1e-8;
      p->compute_forces(true, nullptr);
      p->model.state.commit();
    }
    for (std::size_t k = 0; k < a->model.f.size(); ++k) {
      worst = std::max(worst, std::abs(a->model.f[k] - b->model.f[k]));
      scale = std::max(scale, std::abs(b->model.f[k]));
    }
  }
  double wdiff = 0, wscale = 0;
  for (std::size_t i = 0; i < a->model.num_nodes; ++i) {
    wdiff = std::max(
        wdiff, std::abs(a->model.strain_energy_density[i] - b->model.strain_energy_density[i]));
    wscale = std::max(wscale, std::abs(b->model.strain_energy_density[i]));
  }
  std::printf(
      "viscoelastic lambda = 0 vs LPS: max |df| = %.2e of max |f|, max |dW| = %.2e of "
      "max W\n",
      worst / scale, wdiff / wscale);
  EXPECT_LT(worst, 1e-14 * scale);
  EXPECT_LT(wdiff, 1e-14 * wscale);
}

TEST(Viscoelastic, ExplicitEnergyBalanceClosesWithViscousDissipation) {
  // The free plate of Lps.EnergyConservation, lambda = 0.5 and tau of a few periods of its
  // vibration: kinetic + strain + dissipated stays the initial kinetic energy.
  const auto b = test::explicit_energy_balance(
      test::free_plate_deck("{model: viscoelastic, density: 8000, bulk_modulus: 1.6e11, "
                            "shear_modulus: 7.9e10, relaxation_fraction: 0.5, relaxation_time: "
                            "2.0e-6}",
                            1),
      400, 10);
  std::printf(
      "explicit viscoelastic plate: dissipated %.3g of the initial kinetic energy, "
      "largest imbalance %.2e of it\n",
      b.dissipated / b.initial, b.worst / b.initial);
  EXPECT_GT(b.dissipated, 0.1 * b.initial);
  EXPECT_LT(b.worst, 1e-2 * b.initial);
}
