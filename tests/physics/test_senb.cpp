// Reduced SEN(B): examples/pmma-senb/senb-2d.yaml (PMMA, LPS in 2D plane strain, W = 8 mm,
// B = 4 mm, S = 32 mm, a/W = 0.3, s_c = 1.3e-2) coarsened to dx = 0.5 mm (delta = 3.015 dx =
// 1.51 mm; the example has 0.25 mm), loaded quasi-statically by Newton in 40 steps to 0.4 mm of
// load-pin travel: the load rises linearly, peaks and drops as the crack runs; K_IC from the
// peak load by ASTM E399 / ISO 13586 is compared with sqrt(E' G0), G0 the fracture energy that
// the critical stretch implies for this model at this horizon.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "peridot/config/config.hpp"
#include "peridot/post/jintegral.hpp"
#include "peridot/run/quasi_static_run.hpp"

namespace peridot {
namespace {

// f(a/W) of SEN(B) with S/W = 4: K = P / (B sqrt(W)) f(a/W).
double f_senb(double a) {
  return 6 * std::sqrt(a) * (1.99 - a * (1 - a) * (2.15 - 3.93 * a + 2.7 * a * a)) /
         ((1 + 2 * a) * std::pow(1 - a, 1.5));
}

// The example's 2D deck coarsened to dx = 0.5 mm (delta = 3.015 dx), 40 load steps to 0.4 mm
// (10 um each: past the peak and well into the drop).
constexpr long kSteps = 40;
config::Config coarse_senb() {
  config::Config cfg =
      config::load_deck(std::string(PERIDOT_SOURCE_DIR) + "/examples/pmma-senb/senb-2d.yaml");
  const double dx = 5.0e-4;
  cfg.discretization.spacing = dx;
  cfg.blocks.at(0).spacing = dx;
  cfg.blocks.at(0).horizon = 3.015 * dx;
  cfg.solver.steps = kSteps;
  return cfg;
}

TEST(SenB, LoadPeaksAndKicMatchesFractureEnergy) {
  config::Config cfg = coarse_senb();
  const double dx = 5.0e-4;
  const long steps = kSteps;
  auto prob = build_problem(cfg);
  QuasiStaticSolver qs = quasi_static_solver(*prob, quasi_static_options(cfg.solver, steps));
  const NodeSetData* pin = nullptr;
  for (const auto& ns : prob->node_sets)
    if (ns.name == "load_pin") pin = &ns;
  ASSERT_NE(pin, nullptr);
  std::vector<double> load, disp;
  qs.initialize(false);
  for (long s = 0; s < steps; ++s) {
    const LoadStepReport rep = qs.step(false);
    ASSERT_TRUE(rep.converged) << "load step " << s + 1 << ": " << rep.message;
    double P = 0;
    for (std::size_t k = 0; k < prob->loads.dofs.size(); ++k) {
      const auto& dof = prob->loads.dofs[k];
      if (dof.component == 1 && std::binary_search(pin->nodes.begin(), pin->nodes.end(), dof.node))
        P -= qs.reaction()[k];  // the pin pushes down (-y) on the beam
    }
    load.push_back(P);
    disp.push_back(4.0e-4 * qs.time());
  }
  // Linear rise: the stiffness P/d is the same (2%) over the first 15 steps.
  const double k0 = load[2] / disp[2];
  for (int s = 3; s < 15; ++s) EXPECT_NEAR(load[s] / disp[s], k0, 0.02 * k0) << "step " << s + 1;
  // A peak, then a drop as the crack runs.
  std::size_t peak = 0;
  for (std::size_t s = 0; s < load.size(); ++s)
    if (load[s] > load[peak]) peak = s;
  EXPECT_GT(peak, 15u);
  EXPECT_LT(peak, load.size() - 10);
  EXPECT_LT(load.back(), 0.6 * load[peak]);
  EXPECT_GT(count_broken(prob->model) - prob->model.precracked_bonds, 150u);

  // K_IC from the peak against sqrt(E' G0). The model: 2D plane-strain LPS with K, G; its
  // in-plane moduli are those of the isotropic solid in plane strain, E' = E / (1 - nu^2) =
  // 4G (3K + G) / (3K + 4G). The critical stretch fixes G0 through the bond-based calibration
  // of the plane bulk modulus kappa2 = K + G/3 (constant influence): G0 = 3 kappa2 s0^2 delta/pi.
  const double K = 3.9e9, G = 0.93e9, s0 = 1.3e-2, delta = 3.015 * dx;
  const double E_prime = 4 * G * (3 * K + G) / (3 * K + 4 * G);
  const double G0 = 3 * (K + G / 3) * s0 * s0 * delta / std::numbers::pi;
  const double W = 0.008, B = 0.004;
  const double K_ic = load[peak] / (B * std::sqrt(W)) * f_senb(0.3);
  const double K_g = std::sqrt(E_prime * G0);
  EXPECT_NEAR(K_ic, K_g, 0.15 * K_g) << "peak load " << load[peak] << " N";
  std::printf(
      "SEN(B): peak %.4g N at %.4g mm, K_IC %.4g MPa m^0.5, sqrt(E'G0) %.4g (G0 %.4g J/m^2)\n",
      load[peak], disp[peak] * 1e3, K_ic / 1e6, K_g / 1e6, G0);
}

// The same reduced SEN(B) by relaxation, with bonds breaking only at equilibrium (one re-solve
// per row of bonds the crack crosses) and with break_during_relaxation: the peak and the
// crack agree, and the running crack costs fewer iterations.
struct SenbRun {
  std::vector<double> load;
  long iterations = 0;
  std::size_t broken = 0;
};

SenbRun relax_senb(double break_during_relaxation) {
  config::Config cfg = coarse_senb();
  const long steps = kSteps;
  cfg.solver.method = "relaxation";
  cfg.solver.tolerance = 1e-5;
  cfg.solver.break_during_relaxation = break_during_relaxation;
  auto prob = build_problem(cfg);
  QuasiStaticSolver qs = quasi_static_solver(*prob, quasi_static_options(cfg.solver, steps));
  const NodeSetData* pin = nullptr;
  for (const auto& ns : prob->node_sets)
    if (ns.name == "load_pin") pin = &ns;
  SenbRun out;
  qs.initialize(false);
  for (long s = 0; s < steps; ++s) {
    const LoadStepReport rep = qs.step(false);
    EXPECT_TRUE(rep.converged) << "load step " << s + 1 << ": " << rep.message;
    out.iterations += rep.iterations;
    double P = 0;
    for (std::size_t k = 0; k < prob->loads.dofs.size(); ++k) {
      const auto& dof = prob->loads.dofs[k];
      if (dof.component == 1 && std::binary_search(pin->nodes.begin(), pin->nodes.end(), dof.node))
        P -= qs.reaction()[k];
    }
    out.load.push_back(P);
  }
  out.broken = count_broken(prob->model) - prob->model.precracked_bonds;
  return out;
}

TEST(SenB, BreakingDuringRelaxationKeepsThePeakWithFewerIterations) {
  // At 1e-4 the crack is the same as with breaking at equilibrium only (measured: 284 broken
  // bonds both, 32.6k against 41.0k iterations); at 1e-3 the relaxation's overshoot breaks 10%
  // more bonds.
  const SenbRun at_rest = relax_senb(0), during = relax_senb(1e-4);
  const double p0 = *std::max_element(at_rest.load.begin(), at_rest.load.end());
  const double p1 = *std::max_element(during.load.begin(), during.load.end());
  EXPECT_NEAR(p1, p0, 0.02 * p0);
  EXPECT_NEAR(static_cast<double>(during.broken), static_cast<double>(at_rest.broken),
              0.05 * static_cast<double>(at_rest.broken));
  EXPECT_LT(during.load.back(), 0.6 * p1);  // the crack ran in both
  EXPECT_LT(during.iterations, at_rest.iterations);
  std::printf(
      "SEN(B) by relaxation: peak %.4g N / %.4g N, broken %zu / %zu, iterations %ld / %ld "
      "(breaking at equilibrium only / during relaxation)\n",
      p0, p1, at_rest.broken, during.broken, at_rest.iterations, during.iterations);
}

// The example's 2D deck at its own lattice (dx = 0.25 mm), linear: bonds that never break, one
// load step of 10 um (J's ratio to ISO's drifts by 2% per 0.1 mm of load-pin travel, measured: the
// geometric nonlinearity of the PD fields under the small-strain Hooke's law of `post
// jintegral`), the pre-crack ending at y = a, and the deck's text edited (each `from` must occur).
struct LinearSenb {
  double load = 0;  // N, the whole specimen
  double j = 0;     // J/m^2 on the annulus 2 delta < r < 2.3 mm about the tip
};

LinearSenb linear_senb(double a, const std::vector<std::pair<std::string, std::string>>& more) {
  const std::string file = std::string(PERIDOT_SOURCE_DIR) + "/examples/pmma-senb/senb-2d.yaml";
  std::ifstream in(file);
  std::stringstream ss;
  ss << in.rdbuf();
  std::string text = ss.str();
  char end[64];
  std::snprintf(end, sizeof end, "end: [0, %.9g]", a);
  std::vector<std::pair<std::string, std::string>> edits = {
      {"end: [0, 0.0024]", end},
      {"critical_stretch: 1.3e-2", "critical_stretch: 1.0"},
      {"steps: 80", "steps: 1"},
      {"-4.0e-4 * t", "-1.0e-5 * t"},
      {"tolerance: 1.0e-6", "tolerance: 1.0e-10"}};
  edits.insert(edits.end(), more.begin(), more.end());
  for (const auto& [from, to] : edits) {
    const auto at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) text.replace(at, from.size(), to);
  }
  const config::Config cfg =
      config::parse_deck(text, file, std::string(PERIDOT_SOURCE_DIR) + "/examples/pmma-senb");
  auto prob = build_problem(cfg);
  QuasiStaticSolver qs = quasi_static_solver(*prob, quasi_static_options(cfg.solver, 1));
  qs.initialize(false);
  const LoadStepReport rep = qs.step(false);
  EXPECT_TRUE(rep.converged) << rep.message;
  const NodeSetData* pin = nullptr;
  for (const auto& ns : prob->node_sets)
    if (ns.name == "load_pin") pin = &ns;
  EXPECT_NE(pin, nullptr);
  LinearSenb out;
  for (std::size_t k = 0; pin && k < prob->loads.dofs.size(); ++k) {
    const auto& dof = prob->loads.dofs[k];
    if (dof.component == 1 && std::binary_search(pin->nodes.begin(), pin->nodes.end(), dof.node))
      out.load -= qs.reaction()[k];
  }
  const Model& m = prob->model;
  post::JFields f;
  f.positions.assign(m.x.begin(), m.x.begin() + 3 * m.num_nodes);
  f.displacement.assign(m.u.begin(), m.u.begin() + 3 * m.num_nodes);
  f.volume.assign(m.volume.begin(), m.volume.begin() + m.num_nodes);
  f.cracks.push_back(post::JFields::segment(Vec3{0, -0.001, 0}, Vec3{0, a, 0}));
  const double K = 3.9e9, G = 0.93e9;
  const post::JMaterial mat{9 * K * G / (3 * K + G), (3 * K - 2 * G) / (2 * (3 * K + G)), true,
                            0.004};
  post::JOptions o;
  o.tip = {0, a, 0};
  o.direction = {0, 1, 0};
  o.inner = 1.51e-3;  // 2 delta
  o.radius = 2.3e-3;  // inside the beam: the bottom face is a = 2.4 mm below the tip
  o.gradient_radius = 3.015 * 2.5e-4;
  o.open_stretch = 1.0;
  out.j = post::jintegral(f, mat, o).j;
  return out;
}

TEST(SenB, RollerSupportsGiveTheIsoEnergyReleaseRate) {
  // The example's beam below its peak: its energy release rate G = P^2/(2B) dC/da (C = d/P, the
  // compliance, by central differences over a = 2.4 +- 0.25 mm: one row of nodes each way) and
  // the J-integral of `post jintegral` at a = 2.4 mm against ISO 13586's K^2/E' for the same
  // load. With the deck's roller supports (the bottom row's 2 nodes nearest x = +-16 mm) the
  // beam gives G 4% under ISO's and J 5% under (measured: 0.960 and 0.948). Supports held over a
  // patch of 4 x 2 nodes (0.75 x 0.5 mm, the deck's before 2026-12-18) restrain the beam's ends
  // and take 9% more off J (measured: G 0.871 of ISO's, J 0.860).
  const double W = 0.008, B = 0.004, d = 1.0e-5, h = 2.5e-4, a = 0.0024;
  const double K = 3.9e9, G = 0.93e9;
  const double E_prime = 4 * G * (3 * K + G) / (3 * K + 4 * G);
  const auto iso = [&](double P) {
    return std::pow(P / (B * std::sqrt(W)) * f_senb(a / W), 2) / E_prime;
  };
  const LinearSenb lo = linear_senb(a - h, {}), mid = linear_senb(a, {}),
                   hi = linear_senb(a + h, {});
  const double dC_da = (d / hi.load - d / lo.load) / (2 * h);
  const double g = mid.load * mid.load / (2 * B) * dC_da;
  const double j_iso = iso(mid.load);
  EXPECT_NEAR(g / j_iso, 1, 0.06);
  EXPECT_NEAR(mid.j / j_iso, 1, 0.08);
  EXPECT_NEAR(mid.j / g, 1, 0.05);
  const LinearSenb held =
      linear_senb(a, {{"rectangle: {min: [-0.0163, 0], max: [-0.0157, 0.0003]}",
                       "rectangle: {min: [-0.016375, 0], max: [-0.015625, 0.0005]}"},
                      {"rectangle: {min: [0.0157, 0], max: [0.0163, 0.0003]}",
                       "rectangle: {min: [0.015625, 0], max: [0.016375, 0.0005]}"}});
  EXPECT_LT(held.j / iso(held.load), mid.j / j_iso - 0.05);
  std::printf(
      "SEN(B), linear, a = 2.4 mm: P %.4g N; G (compliance) / ISO %.4f, J / ISO %.4f; "
      "supports held over 4 x 2 nodes: J / ISO %.4f\n",
      mid.load, g / j_iso, mid.j / j_iso, held.j / iso(held.load));
}

}  // namespace
}  // namespace peridot
