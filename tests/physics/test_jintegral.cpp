// The J-integral (post/jintegral.hpp) on peridynamic solutions, decks of tests/physics/jintegral/
// coarsened to dx = 1 mm (delta = 3.015 mm; docs/validation.md has them at 0.5 mm):
// - a centre-cracked LPS plate in plane stress and plane strain, quasi-static (Newton) under
//   frictionless displacement grips: J = K^2/E', K = sigma sqrt(pi a) sqrt(sec(pi a/W)) with
//   sigma the grip's reaction over W B, within 5%, on annuli from 2 delta out, and the annuli
//   agree with each other within 5% (path independence);
// - a centre-cracked PMB plate loaded until its crack grows: J at the growth load is the
//   fracture energy G0 that sets the critical stretch, within 10%.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>

#include "peridot/config/config.hpp"
#include "peridot/post/jintegral.hpp"
#include "peridot/run/quasi_static_run.hpp"

namespace peridot {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kW = 0.081, kA = 0.0205, kB = 1e-3;  // the decks' width, half crack, thickness

// A deck of tests/physics/jintegral/ with its text edited (each `from` must occur).
config::Config deck(const std::string& name,
                    const std::vector<std::pair<std::string, std::string>>& edits) {
  const std::string file = std::string(PERIDOT_SOURCE_DIR) + "/tests/physics/jintegral/" + name;
  std::ifstream in(file);
  std::stringstream ss;
  ss << in.rdbuf();
  std::string text = ss.str();
  for (const auto& [from, to] : edits) {
    const auto at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) text.replace(at, from.size(), to);
  }
  return config::parse_deck(text, file, std::string(PERIDOT_SOURCE_DIR) + "/tests/physics");
}

// The fields of a solved problem, with the deck's pre-crack (the segment along y = 0).
post::JFields fields_of(const Problem& p) {
  const Model& m = p.model;
  post::JFields f;
  f.positions.assign(m.x.begin(), m.x.begin() + 3 * m.num_nodes);
  f.displacement.assign(m.u.begin(), m.u.begin() + 3 * m.num_nodes);
  f.volume.assign(m.volume.begin(), m.volume.begin() + m.num_nodes);
  f.cracks.push_back(post::JFields::segment(Vec3{-kA, 0, 0}, Vec3{kA, 0, 0}));
  return f;
}

// The y reaction on node set `name` (the force its prescribed motion exerts on the body).
double reaction_y(const Problem& p, const QuasiStaticSolver& qs, const std::string& name) {
  const NodeSetData* set = nullptr;
  for (const auto& ns : p.node_sets)
    if (ns.name == name) set = &ns;
  EXPECT_NE(set, nullptr) << name;
  double R = 0;
  for (std::size_t k = 0; set && k < p.loads.dofs.size(); ++k) {
    const auto& dof = p.loads.dofs[k];
    if (dof.component == 1 && std::binary_search(set->nodes.begin(), set->nodes.end(), dof.node))
      R += qs.reaction()[k];
  }
  return R;
}

double k_centre_crack(double sigma) {
  return sigma * std::sqrt(kPi * kA) * std::sqrt(1 / std::cos(kPi * kA / kW));
}

post::JOptions annulus(double inner, double outer) {
  post::JOptions o;
  o.tip = {kA, 0, 0};
  o.inner = inner;
  o.radius = outer;
  o.gradient_radius = 3.015e-3;
  return o;
}

TEST(JIntegral, CentreCrackedPlateGivesKSquaredOverEPrime) {
  // Plane stress: the deck's PMMA (K = 3.9 GPa, G = 0.93 GPa, nu = 0.39). Plane strain: E = 3 GPa,
  // nu = 0.25. At this size (a = 6.8 delta) PMMA in plane strain gives J 4.9% under K^2/E' (the
  // PD crack acts slightly shorter than a; at dx = 0.5 mm, 2.1% under: docs/validation.md).
  for (bool strain : {false, true}) {
    std::vector<std::pair<std::string, std::string>> edits = {
        {"spacing: 5.0e-4", "spacing: 1.0e-3"}};
    double E = 9 * 3.9e9 * 0.93e9 / (3 * 3.9e9 + 0.93e9),
           nu = (3 * 3.9e9 - 2 * 0.93e9) / (2 * (3 * 3.9e9 + 0.93e9));
    if (strain) {
      edits.push_back({"plane: stress", "plane: strain"});
      edits.push_back({"bulk_modulus: 3.9e9", "youngs_modulus: 3.0e9"});
      edits.push_back({"shear_modulus: 0.93e9", "poissons_ratio: 0.25"});
      E = 3e9, nu = 0.25;
    }
    config::Config cfg = deck("ccp.yaml", edits);
    auto prob = build_problem(cfg);
    QuasiStaticSolver qs = quasi_static_solver(*prob, quasi_static_options(cfg.solver, 1));
    qs.initialize(false);
    const LoadStepReport rep = qs.step(false);
    ASSERT_TRUE(rep.converged) << rep.message;
    const double sigma = -reaction_y(*prob, qs, "top") / (kW * kB);  // the grip pulls up (+y)
    const post::JMaterial mat{E, nu, strain, kB};
    const double e_prime = strain ? E / (1 - nu * nu) : E;
    const double j_ref = std::pow(k_centre_crack(sigma), 2) / e_prime;
    const post::JFields f = fields_of(*prob);
    double lo = INFINITY, hi = 0;
    for (auto [rin, rout] : {std::pair{6.5e-3, 13e-3}, std::pair{8e-3, 16e-3},
                             std::pair{6.5e-3, 18e-3}, std::pair{9e-3, 18e-3}}) {
      const auto r = post::jintegral(f, mat, annulus(rin, rout));
      std::printf("centre crack, plane %s, %.1f < r < %.1f mm: J %.4g J/m^2, K^2/E' %.4g (%.3f)\n",
                  strain ? "strain" : "stress", rin * 1e3, rout * 1e3, r.j, j_ref, r.j / j_ref);
      EXPECT_NEAR(r.j, j_ref, 0.05 * j_ref) << rin << " < r < " << rout;
      lo = std::min(lo, r.j), hi = std::max(hi, r.j);
    }
    EXPECT_LT(hi / lo - 1, 0.05);  // path independence
    // The linear q of the textbook on the same fields: the same J within 5% (noisier).
    post::JOptions linear = annulus(8e-3, 16e-3);
    linear.smooth_q = false;
    EXPECT_NEAR(post::jintegral(f, mat, linear).j, j_ref, 0.05 * j_ref);
  }
}

TEST(JIntegral, PmbCrackGrowsAtTheFractureEnergy) {
  // PMB, plane stress, E = 3 GPa, G0 = 300 J/m^2: s0 = sqrt(4 pi G0 / (9 E delta)). The grips
  // move +-(100 + t 12) um in 12 steps of 1 um (2% of the load, 4% of J); the crack is at rest
  // up to about 104 um and grows by 108 um (measured). J at the last step before growth and J
  // scaled to the first step with growth ((v_k / v_k-1)^2: linear elasticity up to it) bracket
  // the growth load's J, and both are G0 within 10%.
  const double E = 3e9, G0 = 300, delta = 3.015e-3;
  const double s0 = std::sqrt(4 * kPi * G0 / (9 * E * delta));
  config::Config cfg = deck("pmb-growth.yaml", {{"spacing: 7.5e-4", "spacing: 1.0e-3"},
                                                {"9.8e-5 + 1.0e-5 * t", "1.03e-4 + 6.0e-6 * t"},
                                                {"-9.8e-5 - 1.0e-5 * t", "-1.03e-4 - 6.0e-6 * t"},
                                                {"steps: 10", "steps: 12"}});
  const long steps = 12;
  auto prob = build_problem(cfg);
  QuasiStaticSolver qs = quasi_static_solver(*prob, quasi_static_options(cfg.solver, steps));
  qs.initialize(false);
  post::JOptions o = annulus(8e-3, 16e-3);
  o.open_stretch = s0;
  const post::JMaterial mat{E, 1.0 / 3.0, false, kB};
  double j_before = 0, v_before = 0;
  for (long s = 0; s < steps; ++s) {
    const LoadStepReport rep = qs.step(false);
    ASSERT_TRUE(rep.converged) << "load step " << s + 1 << ": " << rep.message;
    const double v = 1.03e-4 + 6.0e-6 * qs.time();
    const std::size_t grown = count_broken(prob->model) - prob->model.precracked_bonds;
    const double j = post::jintegral(fields_of(*prob), mat, o).j;
    std::printf("PMB plate: grips +-%.4g um, J %.4g J/m^2 (G0 %.4g), %zu bonds broken\n", v * 1e6,
                j, G0, grown);
    if (grown == 0) {
      j_before = j, v_before = v;
      continue;
    }
    ASSERT_GT(j_before, 0) << "the crack grew at the first step: start the ramp lower";
    const double j_at = j_before * std::pow(v / v_before, 2);
    EXPECT_NEAR(j_before, G0, 0.1 * G0);
    EXPECT_NEAR(j_at, G0, 0.1 * G0);
    std::printf("PMB plate: crack growth between J %.4g and %.4g J/m^2, G0 %.4g\n", j_before, j_at,
                G0);
    return;
  }
  ADD_FAILURE() << "the crack did not grow";
}

}  // namespace
}  // namespace peridot
