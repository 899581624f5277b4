// Reduced mixed-mode PMMA specimens, beside the SEN(B) of test_senb.cpp: the A4PB decks of
// examples/pmma-a4pb (c = 6 and 3 mm) and the CENS deck of examples/pmma-cens, coarsened and
// loaded quasi-statically by Newton in-process. The checks are the physics the examples show:
// the A4PB crack leaves the notch at its peak load, turned towards the inner load pin, more so
// for the smaller offset (more mode II); the CENS notch tip is loaded in mode II alone, and its
// crack grows at about 45 degrees to the notch, on the side the shear's tension is.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "../support.hpp"
#include "peridot/config/config.hpp"
#include "peridot/post/cracks.hpp"
#include "peridot/run/quasi_static_run.hpp"

namespace peridot {
namespace {

using test::edit;
using test::example_deck;

// PMMA LPS (K = 3.9 GPa, G = 0.93 GPa) in plane strain: E' = 4G(3K + G)/(3K + 4G).
constexpr double kEPrime = 4 * 0.93e9 * (3 * 3.9e9 + 0.93e9) / (3 * 3.9e9 + 4 * 0.93e9);

struct SpecimenRun {
  std::vector<double> load;   // sign x the sum of the load sets' y reactions, per load step
  std::vector<double> shear;  // CENS: (K_I, K_II) from the crack-face jumps, per load step
  std::vector<double> opening;
  std::size_t broken = 0;
  std::vector<std::vector<double>> damage;  // the first and the last frame
  std::vector<double> x;
};

// The face jumps behind a tip at `tip` of a crack along +y (the faces x < tip and x > tip):
// (K_I, K_II) = (E'/8) sqrt(2 pi / r) (du_n, du_t), averaged over r in [delta, 4 delta], with
// e1 = +y, e2 = -x (the + face is x < tip).
std::pair<double, double> face_k(const Model& m, double tipx, double tipy, double dx,
                                 double delta) {
  double k1 = 0, k2 = 0;
  int n = 0;
  for (std::size_t i = 0; i < m.num_nodes; ++i) {
    const double xi = m.x[3 * i] - tipx, yi = m.x[3 * i + 1] - tipy;
    if (!(xi < 0 && xi > -dx && yi < -delta + 0.5 * dx && yi > -4 * delta - 0.5 * dx)) continue;
    for (std::size_t j = 0; j < m.num_nodes; ++j) {
      const double xj = m.x[3 * j] - tipx, yj = m.x[3 * j + 1] - tipy;
      if (!(xj > 0 && xj < dx && std::abs(yj - yi) < 0.25 * dx)) continue;
      const double f = kEPrime / 8 * std::sqrt(2 * std::numbers::pi / -yi);
      k1 += f * -(m.u[3 * i] - m.u[3 * j]);         // du . e2, e2 = -x
      k2 += f * (m.u[3 * i + 1] - m.u[3 * j + 1]);  // du . e1, e1 = +y
      ++n;
    }
  }
  EXPECT_GT(n, 0) << "no node pairs across the crack behind the tip";
  return {k1 / std::max(n, 1), k2 / std::max(n, 1)};
}

SpecimenRun run_specimen(const std::string& deck, const std::vector<std::string>& sets, double sign,
                         const double* tip = nullptr, double dx = 0, double delta = 0) {
  const config::Config cfg = config::parse_deck(deck, "test.yaml", ".");
  auto prob = build_problem(cfg);
  const long steps = *cfg.solver.steps;
  QuasiStaticSolver qs = quasi_static_solver(*prob, quasi_static_options(cfg.solver, steps));
  std::vector<const NodeSetData*> loaded;
  for (const auto& name : sets)
    for (const auto& ns : prob->node_sets)
      if (ns.name == name) loaded.push_back(&ns);
  EXPECT_EQ(loaded.size(), sets.size());
  SpecimenRun out;
  std::vector<double> d;
  qs.initialize(false);
  compute_damage(prob->model, d);
  out.damage.push_back(d);
  for (long s = 0; s < steps; ++s) {
    const LoadStepReport rep = qs.step(false);
    EXPECT_TRUE(rep.converged) << "load step " << s + 1 << ": " << rep.message;
    double P = 0;
    for (std::size_t k = 0; k < prob->loads.dofs.size(); ++k) {
      const auto& dof = prob->loads.dofs[k];
      if (dof.component != 1) continue;
      for (const NodeSetData* ns : loaded)
        if (std::binary_search(ns->nodes.begin(), ns->nodes.end(), dof.node))
          P += sign * qs.reaction()[k];
    }
    out.load.push_back(P);
    if (tip) {
      const auto [k1, k2] = face_k(prob->model, tip[0], tip[1], dx, delta);
      out.opening.push_back(k1);
      out.shear.push_back(k2);
    }
  }
  compute_damage(prob->model, d);
  out.damage.push_back(d);
  out.broken = count_broken(prob->model) - prob->model.precracked_bonds;
  out.x = prob->model.x;
  return out;
}

// The crack of the last frame from the seed: its longest branch (post cracks' analysis).
post::Branch crack(const SpecimenRun& r, Vec3 seed, double dx, double delta) {
  post::CrackOptions opt;
  opt.direction = {0, 1, 0};
  opt.seeds = {seed};
  opt.spacing = dx;
  opt.horizon = delta;
  opt.nucleation = false;
  const post::CrackHistory h = post::analyze_cracks(r.x, r.damage, {0.0, 1.0}, opt);
  post::Branch best;
  for (const auto& b : h.frames.back().branches)
    if (b.length > best.length) best = b;
  return best;
}

// The angle of the chord from the seed to the end of a branch, to +y, positive towards -x.
double chord_to_notch(const post::Branch& b, Vec3 seed) {
  const Vec3 end = std::hypot(b.points.front().x - seed.x, b.points.front().y - seed.y) >
                           std::hypot(b.points.back().x - seed.x, b.points.back().y - seed.y)
                       ? b.points.front()
                       : b.points.back();
  return std::atan2(-(end.x - seed.x), end.y - seed.y) * 180 / std::numbers::pi;
}

// He & Hutchinson 2000 with the pure-bending factor at M = Qc (examples/pmma-a4pb/a4pb_plot.py).
std::pair<double, double> a4pb_k(double P, double c) {
  const double W = 0.016, B = 0.008, a = 0.0048, al = a / W, Q = P * 16.0 / 64.0;
  const double fb =
      1.122 - 1.40 * al + 7.33 * al * al - 13.08 * std::pow(al, 3) + 14.0 * std::pow(al, 4);
  const double fs =
      std::pow(al, 1.5) / std::sqrt(1 - al) *
      (7.264 - 9.37 * al + 2.74 * al * al + 1.87 * std::pow(al, 3) - 1.04 * std::pow(al, 4));
  return {6 * Q * c * std::sqrt(std::numbers::pi * a) * fb / (W * W * B),
          Q / (B * std::sqrt(W)) * fs};
}

// The A4PB deck at dx = 1 mm (delta = 3.015 mm; the example: 0.5 mm), 16 load steps to 0.6 of
// the example's displacement (the peak comes at about 0.43).
std::string coarse_a4pb(const std::string& file) {
  std::string deck = example_deck("pmma-a4pb/" + file);
  deck = edit(deck, "spacing: 5.0e-4", "spacing: 1.0e-3");
  deck = edit(deck, "steps: 60", "steps: 16\n  final_time: 0.6");
  return deck;
}

TEST(PmmaA4pb, CracksLeaveTheNotchAtThePeakTurnedTowardsTheInnerLoadPin) {
  const double dx = 1.0e-3, delta = 3.015 * dx;
  // G0 of the 2D LPS at this horizon (as in test_senb.cpp): 3 kappa2 s_c^2 delta / pi.
  const double G0 = 3 * (3.9e9 + 0.93e9 / 3) * 1.3e-2 * 1.3e-2 * delta / std::numbers::pi;
  const double K0 = std::sqrt(kEPrime * G0);
  double angle[2] = {0, 0}, peaks[2] = {0, 0};
  const double offsets[2] = {0.006, 0.003};
  for (int k = 0; k < 2; ++k) {
    const double c = offsets[k];
    const SpecimenRun r = run_specimen(coarse_a4pb(k == 0 ? "a4pb-c6.yaml" : "a4pb-c3.yaml"),
                                       {"load_inner", "load_outer"}, -1);
    std::size_t peak = 0;
    for (std::size_t s = 0; s < r.load.size(); ++s)
      if (r.load[s] > r.load[peak]) peak = s;
    EXPECT_GT(peak, 5u) << "c = " << c;
    EXPECT_LT(peak + 2, r.load.size()) << "c = " << c << ": no drop after the peak";
    EXPECT_LT(r.load.back(), 0.8 * r.load[peak]) << "c = " << c;
    EXPECT_GT(r.broken, 100u) << "c = " << c;
    // At the peak, the mixed-mode K by He & Hutchinson: the energy release rate
    // (K_I^2 + K_II^2)/E' is below the model's G0 (bond stretch breaks a mixed-mode crack
    // before G reaches G0, as in the CENS). Measured 0.670 (c = 6) and 0.540 (c = 3) of sqrt(E'G0).
    const auto [k1, k2] = a4pb_k(r.load[peak], c);
    const double ratio = std::hypot(k1, k2) / K0;
    EXPECT_GT(ratio, 0.4) << "c = " << c;
    EXPECT_LT(ratio, 0.95) << "c = " << c;
    peaks[k] = r.load[peak];
    const Vec3 seed{-c, 0.0048, 0};
    const post::Branch b = crack(r, seed, dx, delta);
    ASSERT_GT(b.length, 2 * delta) << "c = " << c << ": no crack from the notch";
    angle[k] = chord_to_notch(b, seed);
    std::printf(
        "A4PB c = %.0f mm (reduced): peak %.0f N at step %zu, K_I %.3g, K_II %.3g MPa m^0.5, "
        "sqrt(K_I^2 + K_II^2)/sqrt(E'G0) = %.3f; crack %.1f mm at %.1f deg to the notch\n",
        c * 1e3, r.load[peak], peak + 1, k1 / 1e6, k2 / 1e6, ratio, b.length * 1e3, angle[k]);
  }
  // Turned towards the inner load pin (-x) (at this coarse horizon by 18 and 9 degrees only;
  // the example's runs: README), and the smaller offset, with less bending at the notch,
  // breaks at a higher load.
  for (int k = 0; k < 2; ++k) {
    EXPECT_GT(angle[k], 3.0) << "c = " << offsets[k];
    EXPECT_LT(angle[k], 45.0) << "c = " << offsets[k];
  }
  EXPECT_GT(peaks[1], 1.1 * peaks[0]);
}

TEST(PmmaCens, ModeTwoNotchCrackGrowsAtFortyFiveDegrees) {
  const double dx = 5.0e-4, delta = 3.015 * dx;
  std::string deck = example_deck("pmma-cens/cens.yaml");
  deck = edit(deck, "spacing: 2.5e-4", "spacing: 5.0e-4");
  // the grips: one horizon of nodes at this spacing (three columns)
  deck = edit(deck, "-0.007996", "-0.007242");
  deck = edit(deck, "[0.007996", "[0.007242");
  deck = edit(deck, "steps: 50", "steps: 40");
  const double tip[2] = {0, 0.021};
  const SpecimenRun r = run_specimen(deck, {"grip_left"}, -1, tip, dx, delta);
  // Mode II alone at the tip while it stands: K_I within 5% of K_II (the antisymmetry).
  for (std::size_t s = 0; s < 10; ++s)
    EXPECT_LT(std::abs(r.opening[s]), 0.05 * std::abs(r.shear[s])) << "step " << s + 1;
  EXPECT_LT(r.shear[5], 0) << "the left face slides back (-y) against the right one";
  // Initiation: the last step before the load falls 2% below the linear rise. Its K_II against
  // sqrt(E' G0): the bond stretch model starts a mode II crack below the mode I toughness, as
  // a maximum principal strain criterion does (0.54 K_IC in the singular field), below the
  // maximum tangential stress criterion's 0.87 K_IC.
  const double G0 = 3 * (3.9e9 + 0.93e9 / 3) * 1.3e-2 * 1.3e-2 * delta / std::numbers::pi;
  const double K0 = std::sqrt(kEPrime * G0);
  std::size_t init = 0;
  const double k0 = r.load[2] / 3;
  while (init < r.load.size() && r.load[init] > 0.98 * k0 * static_cast<double>(init + 1)) ++init;
  ASSERT_LT(init, r.load.size()) << "the crack never grew";
  ASSERT_GT(init, 5u);
  const double kii = std::abs(r.shear[init - 1]);
  EXPECT_GT(kii / K0, 0.4);
  EXPECT_LT(kii / K0, 0.87);
  const Vec3 seed{0, 0.021, 0};
  const post::Branch b = crack(r, seed, dx, delta);
  ASSERT_GT(b.length, 2 * delta) << "no crack from the notch";
  const double angle = chord_to_notch(b, seed);
  EXPECT_GT(angle, 35.0);
  EXPECT_LT(angle, 60.0);
  std::printf(
      "CENS (reduced): initiation at step %zu, %.0f N, K_II %.3g MPa m^0.5 = %.3f sqrt(E'G0); "
      "crack %.1f mm at %.1f deg to the notch\n",
      init, r.load[init - 1], kii / 1e6, kii / K0, b.length * 1e3, angle);
}

}  // namespace
}  // namespace peridot

namespace peridot {
namespace {

// The end of a crack branch farther from the origin (the K-field square's crack tip).
Vec3 far_end(const post::Branch& b) {
  return std::hypot(b.points.front().x, b.points.front().y) >
                 std::hypot(b.points.back().x, b.points.back().y)
             ? b.points.front()
             : b.points.back();
}

// examples/pmma-cens/mode2-kfield.yaml with PMB and the energy criterion: a square about a
// crack tip whose outer layer follows Williams' mode II field. The crack kinks below the crack
// line by about the maximum tangential stress angle, 70.5 degrees (measured 74.7 at this
// lattice, the example's).
TEST(PmmaCens, EnergyCriterionKinksAModeTwoCrackByAboutTheMtsAngle) {
  const double dx = 1.25e-4, delta = 3.015 * dx;
  std::string deck = example_deck("pmma-cens/mode2-kfield.yaml");
  deck = edit(deck, "    model: lps", "    model: pmb");
  deck = edit(deck, "    bulk_modulus: 3.9e9\n    shear_modulus: 0.93e9\n",
              "    youngs_modulus: 2.857e9\n");
  deck = edit(deck, "failure: {critical_stretch: 1.3e-2}",
              "failure: {fracture_energy: 256, criterion: energy}");
  const SpecimenRun r = run_specimen(deck, {"outer"}, 1);
  const Vec3 tip{0, 0, 0};
  const post::Branch b = crack(r, tip, dx, delta);
  ASSERT_GT(b.length, delta) << "no crack from the tip";
  // the chord from the tip to the far end, below the crack line (+x)
  const Vec3 end = far_end(b);
  const double kink = std::atan2(-end.y, end.x) * 180 / std::numbers::pi;
  EXPECT_GT(kink, 60.0);
  EXPECT_LT(kink, 85.0);
  std::printf("mode II K-field, PMB energy criterion: crack %.2f mm, kink %.1f deg (MTS 70.5)\n",
              b.length * 1e3, kink);
}

// LPS with criterion: stress (a bond breaks when lambda theta + 2G s reaches E s_c): on the same
// square lattice the stretch criterion runs the crack along the lattice diagonal (45.0 deg) and,
// jittered, normal to the crack (87.5 deg); the stress criterion kinks it by about MTS's angle.
TEST(PmmaCens, StressCriterionKinksAModeTwoLpsCrackByAboutTheMtsAngle) {
  const double dx = 1.25e-4, delta = 3.015 * dx;
  std::string deck = example_deck("pmma-cens/mode2-kfield.yaml");
  deck = edit(deck, "failure: {critical_stretch: 1.3e-2}",
              "failure: {critical_stretch: 1.3e-2, criterion: stress}");
  const SpecimenRun r = run_specimen(deck, {"outer"}, 1);
  const post::Branch b = crack(r, Vec3{0, 0, 0}, dx, delta);
  ASSERT_GT(b.length, 2 * delta) << "no crack from the tip";
  const Vec3 end = far_end(b);
  const double kink = std::atan2(-end.y, end.x) * 180 / std::numbers::pi;
  EXPECT_GT(kink, 62.0);
  EXPECT_LT(kink, 80.0);
  std::printf("mode II K-field, LPS stress criterion: crack %.2f mm, kink %.1f deg (MTS 70.5)\n",
              b.length * 1e3, kink);
}

// The same square held to Williams' mode I field (K_I to 3 MPa m^0.5) with criterion: stress:
// the crack runs straight ahead (the criterion kinks mode II cracks, not mode I ones).
TEST(PmmaCens, StressCriterionLeavesAModeOneLpsCrackStraight) {
  const double dx = 1.25e-4, delta = 3.015 * dx;
  std::string deck = example_deck("pmma-cens/mode2-kfield.yaml");
  deck = edit(deck, "failure: {critical_stretch: 1.3e-2}",
              "failure: {critical_stretch: 1.3e-2, criterion: stress}");
  deck = edit(deck,
              "\"1.2e6*t/(2*0.93e9)*sqrt(sqrt(x^2+y^2)/(2*pi))*sin(atan2(y,x)/2)*(2.442+2*cos("
              "atan2(y,x)/2)^2)\"",
              "\"3.0e6*t/(2*0.93e9)*sqrt(sqrt(x^2+y^2)/(2*pi))*cos(atan2(y,x)/2)*(0.442+2*sin("
              "atan2(y,x)/2)^2)\"");
  deck = edit(deck,
              "\"-1.2e6*t/(2*0.93e9)*sqrt(sqrt(x^2+y^2)/(2*pi))*cos(atan2(y,x)/2)*(0.442-2*sin("
              "atan2(y,x)/2)^2)\"",
              "\"3.0e6*t/(2*0.93e9)*sqrt(sqrt(x^2+y^2)/(2*pi))*sin(atan2(y,x)/2)*(2.442-2*cos("
              "atan2(y,x)/2)^2)\"");
  deck = edit(deck, "steps: 40", "steps: 30");
  const SpecimenRun r = run_specimen(deck, {"outer"}, 1);
  const post::Branch b = crack(r, Vec3{0, 0, 0}, dx, delta);
  ASSERT_GT(b.length, 2 * delta) << "no crack from the tip";
  const Vec3 end = far_end(b);
  const double angle = std::atan2(end.y, end.x) * 180 / std::numbers::pi;
  EXPECT_GT(end.x, 0.0);
  EXPECT_LT(std::abs(angle), 5.0);
  std::printf("mode I K-field, LPS stress criterion: crack %.2f mm at %.1f deg\n", b.length * 1e3,
              angle);
}

}  // namespace
}  // namespace peridot
