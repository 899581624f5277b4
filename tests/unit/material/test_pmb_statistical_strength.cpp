// Statistical strength of PMB bonds (failure.weibull_modulus): each node's s0 is s0 times a
// Weibull draw of the given modulus, and a bond breaks when its stretch passes the smaller of
// its nodes' values. Checked: the draws have the modulus's scatter and the bonds' strengths the
// mean s0; under a uniform stretch exactly the bonds weaker than it break, as many as the
// Weibull distribution says (PMB, micro-plastic PMB and correspondence); the draw depends only
// on the seed and the node's serial index.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "../../support.hpp"
#include "peridot/material/pmb.hpp"

using namespace peridot;

namespace {

// A 24 x 24 x 24 mm block at 1 mm (13,824 nodes), horizon 3.015 dx.
std::string block(const std::string& failure) {
  return "discretization: {spacing: 1.0e-3, horizon_factor: 3.015}\n"
         "blocks:\n"
         "  - {name: a, material: m, shape: {box: {min: [0, 0, 0], max: [0.024, 0.024, "
         "0.024]}}}\n"
         "materials:\n"
         "  m: {model: pmb, density: 2200, bulk_modulus: 1.0e10, failure: {" +
         failure +
         "}}\n"
         "solver: {final_time: 1.0e-6}\n";
}

// The nodes' s0 values before the first step (what a checkpoint keeps).
std::vector<double> node_s0(Problem& p) {
  auto& pmb = dynamic_cast<PmbMaterial&>(*p.materials[0]);
  const auto kept = pmb.kept_values(p.model, p.model.blocks[0]);
  EXPECT_EQ(kept.size(), 1u);
  return *kept.at(0).values;
}

double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}

TEST(StatisticalStrength, NodesHaveTheModulusScatterAndBondsTheMeanStrength) {
  for (double k : {2.0, 5.0}) {
    auto p = test::problem_from_yaml(
        block("critical_stretch: 1.0e-3, weibull_modulus: " + std::to_string(k)));
    const Model& m = p->model;
    const std::vector<double> s = node_s0(*p);
    ASSERT_EQ(s.size(), m.num_nodes);
    // Node draws: Weibull with modulus k and mean 2^(1/k) s0.
    const double g1 = std::tgamma(1 + 1 / k), g2 = std::tgamma(1 + 2 / k);
    const double mu = mean(s);
    double var = 0;
    for (double x : s) var += (x - mu) * (x - mu);
    const double cv = std::sqrt(var / static_cast<double>(s.size() - 1)) / mu;
    EXPECT_NEAR(mu, 1.0e-3 * std::pow(2.0, 1 / k), 0.02 * mu) << k;
    EXPECT_NEAR(cv, std::sqrt(g2 / (g1 * g1) - 1), 0.04 * cv) << k;
    // Bond strengths min(s0_i, s0_j): mean s0.
    double sum = 0;
    for (std::size_t i = 0; i < m.num_nodes; ++i)
      for (std::size_t b = m.families.offset[i]; b < m.families.offset[i + 1]; ++b)
        sum += std::min(s[i], s[m.families.neighbor[b]]);
    EXPECT_NEAR(sum / static_cast<double>(m.num_bonds()), 1.0e-3, 0.02e-3) << k;
  }
}

TEST(StatisticalStrength, AUniformStretchBreaksExactlyTheWeakerBonds) {
  const double k = 3, s0 = 1.0e-3, eps = 0.8e-3;
  auto p = test::problem_from_yaml(
      block("critical_stretch: 1.0e-3, weibull_modulus: 3, strength_seed: 11"));
  Model& m = p->model;
  const std::vector<double> s = node_s0(*p);
  for (std::size_t i = 0; i < m.num_local(); ++i)
    for (int d = 0; d < 3; ++d) m.u[3 * i + d] = eps * m.x[3 * i + d];
  p->compute_forces(false, nullptr);
  std::size_t broken = 0, weaker = 0, wrong = 0;
  for (std::size_t i = 0; i < m.num_nodes; ++i)
    for (std::size_t b = m.families.offset[i]; b < m.families.offset[i + 1]; ++b) {
      // Every bond's stretch is eps to round-off; none sits within 1e-12 of it.
      const bool weak = std::min(s[i], s[m.families.neighbor[b]]) < eps;
      weaker += weak;
      broken += !m.intact[b];
      wrong += weak != !m.intact[b];
    }
  EXPECT_EQ(wrong, 0u);
  EXPECT_EQ(broken, weaker);
  // Bond strengths are Weibull with modulus k and scale s0 / Gamma(1 + 1/k): the fraction
  // weaker than eps. Bonds share nodes, so the count scatters more than independent draws do.
  const double scale = s0 / std::tgamma(1 + 1 / k);
  const double expected = 1 - std::exp(-std::pow(eps / scale, k));
  EXPECT_NEAR(static_cast<double>(broken) / static_cast<double>(m.num_bonds()), expected, 0.03);
  EXPECT_GT(broken, m.num_bonds() / 10);
  EXPECT_LT(broken, m.num_bonds() / 2);
}

TEST(StatisticalStrength, MicroPlasticBondsBreakAtTheirWeakerEnd) {
  // EMU's micro-plastic bonds take the same draw: under a uniform stretch past their yield
  // stretch (s_Y = 1.4e7 / (2.749 K) = 5.1e-4 < eps) the bonds flow, and exactly those whose
  // weaker end's s0 w_n is below eps break; the others carry c s_Y.
  const double eps = 0.8e-3;
  std::string deck = block("critical_stretch: 1.0e-3, weibull_modulus: 3, strength_seed: 11");
  deck = test::edit(deck, "bulk_modulus: 1.0e10,", "bulk_modulus: 1.0e10, yield_stress: 1.4e7,");
  auto p = test::problem_from_yaml(deck);
  Model& m = p->model;
  for (std::size_t i = 0; i < m.num_local(); ++i)
    for (int d = 0; d < 3; ++d) m.u[3 * i + d] = eps * m.x[3 * i + d];
  p->compute_forces(false, nullptr);
  auto w = [&](std::size_t i) {
    return 1.0e-3 * weibull_strength(11, m.global_index.empty() ? i : m.global_index[i], 3.0);
  };
  std::size_t broken = 0, wrong = 0;
  for (std::size_t i = 0; i < m.num_nodes; ++i)
    for (std::size_t b = m.families.offset[i]; b < m.families.offset[i + 1]; ++b) {
      const bool weak = std::min(w(i), w(m.families.neighbor[b])) < eps;
      broken += !m.intact[b];
      wrong += weak != !m.intact[b];
    }
  EXPECT_EQ(wrong, 0u);
  EXPECT_GT(broken, m.num_bonds() / 10);
  EXPECT_LT(broken, m.num_bonds() / 2);
  // Without the draw no bond reaches s0 = 1e-3.
  auto q = test::problem_from_yaml(test::edit(deck, ", weibull_modulus: 3, strength_seed: 11", ""));
  Model& n = q->model;
  for (std::size_t i = 0; i < n.num_local(); ++i)
    for (int d = 0; d < 3; ++d) n.u[3 * i + d] = eps * n.x[3 * i + d];
  q->compute_forces(false, nullptr);
  EXPECT_EQ(std::count(n.intact.begin(), n.intact.end(), std::uint8_t{0}), 0);
}

TEST(StatisticalStrength, TheDrawDependsOnTheSeedAndTheNodeOnly) {
  EXPECT_EQ(weibull_strength(3, 17, 4.0), weibull_strength(3, 17, 4.0));
  EXPECT_NE(weibull_strength(3, 17, 4.0), weibull_strength(4, 17, 4.0));
  EXPECT_NE(weibull_strength(3, 17, 4.0), weibull_strength(3, 18, 4.0));
  auto a = test::problem_from_yaml(block("critical_stretch: 1.0e-3, weibull_modulus: 4"));
  auto b = test::problem_from_yaml(block("critical_stretch: 1.0e-3, weibull_modulus: 4"));
  auto c = test::problem_from_yaml(
      block("critical_stretch: 1.0e-3, weibull_modulus: 4, strength_seed: 1"));
  const auto sa = node_s0(*a), sb = node_s0(*b), sc = node_s0(*c);
  EXPECT_EQ(sa, sb);
  EXPECT_NE(sa, sc);
  for (std::size_t i = 0; i < sa.size(); i += 997)
    EXPECT_DOUBLE_EQ(sa[i], 1.0e-3 * weibull_strength(0, i, 4.0)) << i;
}

TEST(StatisticalStrength, BadKeysAreRefusedWithTheirPlace) {
  auto fails = [](const std::string& failure, const std::string& needle) {
    try {
      test::problem_from_yaml(block(failure));
      ADD_FAILURE() << failure << ": no error";
    } catch (const std::exception& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  fails("critical_stretch: 1.0e-3, weibull_modulus: 0", "weibull_modulus");
  fails("critical_stretch: 1.0e-3, weibull_modulus: 3, strength_seed: 1.5", "whole number");
  fails("critical_stretch: 1.0e-3, strength_seed: 2", "give weibull_modulus");
  fails("fracture_energy: 10, criterion: energy, weibull_modulus: 3", "criterion: energy");
}

}  // namespace

TEST(StatisticalStrength, CorrespondenceBondsBreakAtTheirWeakerEnd) {
  // The same draw for a correspondence block: under a uniform stretch exactly the bonds whose
  // weaker end's s0 w_n is below it break.
  const double eps = 0.8e-3;
  auto p = test::problem_from_yaml(
      "discretization: {spacing: 1.0e-3, horizon_factor: 3.015}\n"
      "blocks: [{name: a, material: m, shape: {box: {min: [0, 0, 0], max: [0.012, 0.012, "
      "0.012]}}}]\n"
      "materials: {m: {model: correspondence, density: 2200, youngs_modulus: 1.0e10, "
      "poissons_ratio: 0.25, failure: {critical_stretch: 1.0e-3, weibull_modulus: 3, "
      "strength_seed: 11}}}\n"
      "solver: {final_time: 1.0e-6}\n");
  Model& m = p->model;
  for (std::size_t i = 0; i < m.num_local(); ++i)
    for (int d = 0; d < 3; ++d) m.u[3 * i + d] = eps * m.x[3 * i + d];
  p->compute_forces(false, nullptr);
  auto w = [&](std::size_t i) {
    return 1.0e-3 * weibull_strength(11, m.global_index.empty() ? i : m.global_index[i], 3.0);
  };
  std::size_t broken = 0, wrong = 0;
  for (std::size_t i = 0; i < m.num_nodes; ++i)
    for (std::size_t b = m.families.offset[i]; b < m.families.offset[i + 1]; ++b) {
      const bool weak = std::min(w(i), w(m.families.neighbor[b])) < eps;
      broken += !m.intact[b];
      wrong += weak != !m.intact[b];
    }
  EXPECT_EQ(wrong, 0u);
  EXPECT_GT(broken, m.num_bonds() / 10);
  EXPECT_LT(broken, m.num_bonds() / 2);
}
