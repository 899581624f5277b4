// EMU's bond laws on PMB (material/pmb_inelastic.cpp): micro-plastic bonds (a bar in tension
// plateaus at sigma_Y, the work to break bonds across a plane is G0) and visco-micro-elastic bonds
// (a free vibration decays at the rate tau predicts, the energy balance closes with the viscous
// dissipation).
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "../support.hpp"
#include "peridot/config/config.hpp"
#include "peridot/material/pmb.hpp"
#include "peridot/run/quasi_static_run.hpp"
#include "peridot/solver/explicit.hpp"

using namespace peridot;

namespace {

constexpr double kE = 70e9, kSy = 100e6, kDx = 1e-3;

// A plane-stress bar 40 x 10 mm (thickness 1 mm), held over x < 3 mm, pulled over x > 37 mm to
// 6 times the yield strain sigma_Y / E over 8 load steps; surface correction.
std::string bar_deck() {
  return fmt::format(
      "discretization: {{spacing: 1.0e-3, horizon_factor: 3.015, dimension: 2, thickness: "
      "1.0e-3, surface_correction: true}}\n"
      "blocks: [{{name: bar, material: m, shape: {{rectangle: {{min: [0, 0], max: [0.04, "
      "0.01]}}}}}}]\n"
      "materials: {{m: {{model: pmb, density: 2700, youngs_modulus: {}, yield_stress: {}}}}}\n"
      "node_sets:\n"
      "  left: {{block: bar, rectangle: {{min: [0, 0], max: [0.003, 0.01]}}}}\n"
      "  right: {{block: bar, rectangle: {{min: [0.037, 0], max: [0.04, 0.01]}}}}\n"
      "boundary_conditions:\n"
      "  - {{node_set: left, displacement: {{x: 0}}}}\n"
      "  - {{node_set: right, displacement: {{x: \"{} * t\"}}}}\n"
      "solver: {{type: quasi_static, final_time: 1, steps: 8, tolerance: 1.0e-5}}\n",
      kE, kSy, 6 * kSy / kE * 0.034);
}

}  // namespace

TEST(PmbInelastic, MicroPlasticBarPlateausAtTheYieldStress) {
  const config::Config cfg = config::parse_deck(bar_deck(), "test.yaml", ".");
  auto prob = build_problem(cfg);
  QuasiStaticSolver qs = quasi_static_solver(*prob, quasi_static_options(cfg.solver, prob->steps));
  ASSERT_TRUE(qs.initialize(false).converged);
  std::vector<double> stress;
  const double area = 0.01 * 1e-3;
  for (long s = 0; s < prob->steps; ++s) {
    const LoadStepReport rep = qs.step(true);
    ASSERT_TRUE(rep.converged) << rep.message;
    double rx = 0;  // the force the held end takes
    for (std::size_t k = 0; k < prob->loads.dofs.size(); ++k)
      if (prob->loads.dofs[k].component == 0 && prob->model.x[3 * prob->loads.dofs[k].node] < 0.02)
        rx += qs.reaction()[k];
    stress.push_back(-rx / area);
  }
  std::printf("micro-plastic plane-stress bar: sigma / sigma_Y at 1/8 .. 8/8 of the pull:");
  for (double s : stress) std::printf(" %.3f", s / kSy);
  std::printf("\n");
  // Elastic at first (the first step: 3/4 of the yield strain over the free length), flat at the
  // end: the last three steps within 5% of sigma_Y and within 2% of each other.
  EXPECT_LT(stress[0], 0.9 * kSy);
  for (int s = 5; s < 8; ++s) EXPECT_NEAR(stress[s] / kSy, 1.0, 0.05) << s;
  EXPECT_NEAR(stress[7] / stress[5], 1.0, 0.02);
  EXPECT_GT(dissipated_energy(prob->model), 0.5 * qs.external_work());
  EXPECT_NEAR(qs.external_work(), strain_energy(prob->model) + dissipated_energy(prob->model),
              1e-2 * qs.external_work());
}

namespace {

// The work per unit area to break every bond across the plane z = 0 (y = 0 in 2D) of a slab, each
// bond elastic to s_Y and then flowing at c s_Y to s0: c w |xi| s_Y (s0 - s_Y/2) V_i V_j (the
// lattice sum of tests/physics/test_fracture.cpp, Fracture.WorkToBreakAcrossAPlaneMatchesG0).
double plastic_plane_work(int dimension, const std::string& partial, double G0) {
  const double factor = 3.015;
  const int half = 7;
  const double L = half * kDx, H = 5 * kDx;
  const std::string mat = fmt::format(
      "{{model: pmb, density: 1000, youngs_modulus: 1.0e9, yield_stress: 2.0e6, failure: "
      "{{fracture_energy: {}}}}}",
      G0);
  const std::string deck =
      dimension == 3 ? fmt::format(
                           "discretization: {{spacing: {}, horizon_factor: {}, partial_volume: "
                           "{}}}\nblocks: [{{name: s, material: m, shape: {{box: {{min: [{}, {}, "
                           "{}], max: [{}, {}, {}]}}}}}}]\nmaterials: {{m: {}}}\nsolver: "
                           "{{final_time: 1.0e-6}}\n",
                           kDx, factor, partial, -L, -L, -H, L, L, H, mat)
                     : fmt::format(
                           "discretization: {{spacing: {}, horizon_factor: {}, partial_volume: {}, "
                           "dimension: 2, thickness: {}}}\nblocks: [{{name: s, material: m, shape: "
                           "{{rectangle: {{min: [{}, {}], max: [{}, {}]}}}}}}]\nmaterials: {{m: "
                           "{}}}\nsolver: {{final_time: 1.0e-6}}\n",
                           kDx, factor, partial, kDx, -L, -H, L, H, mat);
  auto prob = test::problem_from_yaml(deck);
  const Model& m = prob->model;
  const auto& pmb = dynamic_cast<const PmbMaterial&>(*prob->materials[0]);
  const double c = pmb.micromodulus(), s0 = pmb.critical_stretch(), sy = pmb.yield_stretch();
  EXPECT_LT(sy, s0);  // the bonds flow before they break
  const int normal = dimension == 3 ? 2 : 1;
  const double patch = 3 * kDx;
  double work = 0;
  std::size_t columns = 0;
  for (std::size_t i = 0; i < m.num_nodes; ++i) {
    const double* xi = &m.x[3 * i];
    if (xi[normal] > 0 || std::abs(xi[0]) > patch) continue;
    if (dimension == 3 && std::abs(xi[1]) > patch) continue;
    if (xi[normal] > -kDx) ++columns;
    for (std::uint64_t k = m.families.offset[i]; k < m.families.offset[i + 1]; ++k) {
      const std::size_t j = m.families.neighbor[k];
      if (m.x[3 * j + normal] < 0) continue;
      double r2 = 0;
      for (int d = 0; d < 3; ++d) r2 += (m.x[3 * j + d] - xi[d]) * (m.x[3 * j + d] - xi[d]);
      const double w = m.bond_scale.empty() ? 1.0 : m.bond_scale[k];
      work += c * w * std::sqrt(r2) * sy * (s0 - 0.5 * sy) * m.volume[i] * m.volume[j];
    }
  }
  return work / (static_cast<double>(columns) * kDx * kDx);
}

}  // namespace

TEST(PmbInelastic, WorkToBreakMicroPlasticBondsAcrossAPlaneIsG0) {
  // The tolerances of the elastic stretch criterion (Fracture.WorkToBreakAcrossAPlaneMatchesG0):
  // 15% on the plain lattice at delta = 3 dx, 1% with overlap partial volumes.
  const double G0 = 100.0;
  for (int dim : {3, 2})
    for (const char* partial : {"none", "overlap"}) {
      const double ratio = plastic_plane_work(dim, partial, G0) / G0;
      std::printf("micro-plastic %dD, partial volume %s: work across a plane / G0 = %.4f\n", dim,
                  partial, ratio);
      EXPECT_NEAR(ratio, 1.0, std::string(partial) == "none" ? 0.15 : 0.01) << dim << partial;
    }
}

namespace {

// A free 2D plate 40 x 6 mm ringing in its first stretching mode, initial velocity
// v_x = 2 m/s cos(pi x / L), for `steps` steps: per step its strain energy, its mechanical energy
// (kinetic + strain) and the largest error of its energy balance (kinetic + strain + dissipated
// less the initial kinetic energy).
struct Ringing {
  std::vector<double> strain, mechanical;
  double dt = 0, worst_balance = 0, dissipated = 0, initial = 0;
};
Ringing ringing(const std::string& damping, int steps) {
  const std::string deck = fmt::format(
      "discretization: {{spacing: 1.0e-3, horizon_factor: 3.015, dimension: 2, thickness: "
      "1.0e-3}}\n"
      "blocks: [{{name: p, material: m, shape: {{rectangle: {{min: [0, 0], max: [0.04, "
      "0.006]}}}}}}]\n"
      "materials: {{m: {{model: pmb, density: 2700, youngs_modulus: {}{}}}}}\n"
      "initial_conditions: [{{block: p, velocity: [\"2 * cos(pi * x / 0.04)\", 0]}}]\n"
      "solver: {{final_time: 1.0e-3}}\n",
      kE, damping);
  auto prob = test::problem_from_yaml(deck);
  Model& m = prob->model;
  ExplicitSolver solver = test::explicit_solver(*prob);
  solver.initialize(true);
  Ringing r;
  r.dt = prob->time_step;
  r.initial = kinetic_energy(m);
  for (int s = 1; s <= steps; ++s) {
    solver.step(true);
    const double ke = kinetic_energy(m), se = strain_energy(m), d = dissipated_energy(m);
    r.strain.push_back(se);
    r.mechanical.push_back(ke + se);
    r.worst_balance = std::max(r.worst_balance, std::abs(ke + se + d - r.initial));
    r.dissipated = d;
  }
  return r;
}

}  // namespace

TEST(PmbInelastic, ViscousBondsDampAFreeVibrationAtTheRateTauPredicts) {
  // Kelvin-Voigt bonds make the internal force K u + tau K du/dt: every mode of frequency w
  // loses its energy as exp(-tau w^2 t) on average. The first mode's w from the undamped run (its
  // strain energy peaks twice per period); the damped run's energy, once the higher modes have
  // died, decays at tau w^2 within 3%, and the dashpots' dissipation closes the energy balance.
  const int steps = 4000;
  const Ringing free = ringing("", steps);
  const std::vector<double>& se = free.strain;
  const double top = *std::max_element(se.begin(), se.end());
  std::vector<int> peaks;
  for (int s = 1; s + 1 < static_cast<int>(se.size()); ++s)
    if (se[s] > se[s - 1] && se[s] >= se[s + 1] && se[s] > 0.5 * top) peaks.push_back(s);
  ASSERT_GE(peaks.size(), 3u);
  const double half_period =
      (peaks.back() - peaks.front()) * free.dt / static_cast<double>(peaks.size() - 1);
  const double w = std::numbers::pi / half_period;
  const double tau = 3.0 / (w * w * (steps * free.dt));  // the energy falls by e^-3 in the run
  const Ringing damped = ringing(fmt::format(", damping_time: {}", tau), steps);
  // Least-squares slope of log E over the second half of the run.
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int n = 0;
  for (int k = steps / 2; k < steps; ++k) {
    const double t = (k + 1) * damped.dt, y = std::log(damped.mechanical[k]);
    sx += t;
    sy += y;
    sxx += t * t;
    sxy += t * y;
    ++n;
  }
  const double rate = -(n * sxy - sx * sy) / (n * sxx - sx * sx);
  std::printf(
      "viscous PMB plate: first mode w = %.4g rad/s, tau = %.3g s; energy decay rate "
      "%.4g 1/s against tau w^2 = %.4g 1/s (ratio %.4f); dissipated %.3f of the initial "
      "energy, balance within %.2e of it (undamped %.2e)\n",
      w, tau, rate, tau * w * w, rate / (tau * w * w), damped.dissipated / damped.initial,
      damped.worst_balance / damped.initial, free.worst_balance / free.initial);
  EXPECT_NEAR(rate / (tau * w * w), 1.0, 0.03);
  EXPECT_GT(damped.dissipated, 0.9 * damped.initial);
  EXPECT_LT(damped.worst_balance, 1e-2 * damped.initial);
}
