// Fracture features: the energy that breaking bonds across a plane takes against G0 (stretch and
// energy criteria), the energy criterion's per-bond test, no-fail regions, interfaces between
// blocks and unbonded interfaces.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "../support.hpp"

using namespace peridot;

namespace {

constexpr double kDx = 1e-3, kPi = std::numbers::pi;

// A slab of nodes around the plane z = 0 (which lies between two lattice layers); returns the
// energy per unit area that breaking every bond across the plane takes, summed over the
// lattice: sum over bonds i (z < 0, in a central patch of columns) -> j (z > 0) of the bond's
// breaking energy (1/2 c omega s0^2 |xi| for the stretch criterion, w_c for the energy one)
// V_i V_j, divided by the patch's area (its columns times dx^2, or dx times the thickness in
// 2D). Nodes of the patch are at least a horizon inside the slab, so their families are whole.
double plane_work(int dimension, double factor, const std::string& partial, bool by_energy,
                  double G0) {
  const double delta = factor * kDx;
  const int half = static_cast<int>(std::ceil(factor)) + 3;  // patch +-3 columns, margin delta
  const double L = half * kDx, H = (std::ceil(factor) + 1) * kDx;
  const std::string mat = fmt::format(
      "{{model: pmb, density: 1000, youngs_modulus: 1.0e9, failure: {{fracture_energy: {}{}}}}}",
      G0, by_energy ? ", criterion: energy" : "");
  std::string deck;
  if (dimension == 3)
    deck = fmt::format(
        "discretization: {{spacing: {}, horizon_factor: {}, partial_volume: {}}}\n"
        "blocks: [{{name: s, material: m, shape: {{box: {{min: [{}, {}, {}], max: [{}, {}, "
        "{}]}}}}}}]\n"
        "materials: {{m: {}}}\nsolver: {{final_time: 1.0e-6}}\n",
        kDx, factor, partial, -L, -L, -H, L, L, H, mat);
  else
    deck = fmt::format(
        "discretization: {{spacing: {}, horizon_factor: {}, partial_volume: {}, dimension: 2, "
        "thickness: {}}}\n"
        "blocks: [{{name: s, material: m, shape: {{rectangle: {{min: [{}, {}], max: [{}, "
        "{}]}}}}}}]\n"
        "materials: {{m: {}}}\nsolver: {{final_time: 1.0e-6}}\n",
        kDx, factor, partial, kDx, -L, -H, L, H, mat);
  auto prob = test::problem_from_yaml(deck);
  const Model& m = prob->model;
  const double c = prob->pairs.c_of(0, 0), s0 = prob->pairs.s0_of(0, 0);
  MaterialContext ctx;
  ctx.horizon = delta;
  ctx.dimension = dimension;
  ctx.thickness = kDx;
  const double wc = critical_bond_energy(G0, ctx);
  const int normal = dimension == 3 ? 2 : 1;
  const double patch = 3 * kDx;
  double work = 0;
  std::size_t columns = 0;
  for (std::size_t i = 0; i < m.num_nodes; ++i) {
    const double* xi = &m.x[3 * i];
    if (xi[normal] > 0 || std::abs(xi[0]) > patch) continue;
    if (dimension == 3 && std::abs(xi[1]) > patch) continue;
    if (xi[normal] > -kDx) ++columns;  // the layer just below the plane: one node per column
    for (std::uint64_t k = m.families.offset[i]; k < m.families.offset[i + 1]; ++k) {
      const std::size_t j = m.families.neighbor[k];
      if (m.x[3 * j + normal] < 0) continue;
      double r2 = 0;
      for (int d = 0; d < 3; ++d) r2 += (m.x[3 * j + d] - xi[d]) * (m.x[3 * j + d] - xi[d]);
      const double w = m.bond_scale.empty() ? 1.0 : m.bond_scale[k];
      const double e = by_energy ? w * wc : 0.5 * c * w * s0 * s0 * std::sqrt(r2);
      work += e * m.volume[i] * m.volume[j];
    }
  }
  const double area = static_cast<double>(columns) * (dimension == 3 ? kDx * kDx : kDx * kDx);
  return work / area;
}

}  // namespace

// Without any correction (full cell volumes, centre distance within the horizon) the lattice
// is within 15% at delta/dx = 3 and 5% at 6 (3D stretch criterion: +12.0%, +2.4%); the overlap
// partial volumes bring it within 1% (stretch) and 3% (energy). The linear ramp under-weights
// the edge (-14% at 3, -9% at 6; table in docs/theory.md), so it is not held to these.
TEST(Fracture, WorkToBreakAcrossAPlaneMatchesG0) {
  const double G0 = 100.0;
  struct Case {
    int dim;
    double factor;
    const char* partial;
    bool energy;
    double tol;
  };
  const Case cases[] = {{3, 3.015, "none", false, 0.15},    {3, 6.015, "none", false, 0.05},
                        {3, 3.015, "overlap", false, 0.01}, {3, 6.015, "overlap", false, 0.005},
                        {2, 3.015, "none", false, 0.15},    {2, 6.015, "none", false, 0.05},
                        {2, 3.015, "overlap", false, 0.01}, {2, 6.015, "overlap", false, 0.005},
                        {3, 3.015, "none", true, 0.15},     {3, 6.015, "none", true, 0.05},
                        {3, 3.015, "overlap", true, 0.03},  {3, 6.015, "overlap", true, 0.01},
                        {2, 3.015, "none", true, 0.15},     {2, 6.015, "none", true, 0.05},
                        {2, 3.015, "overlap", true, 0.03},  {2, 6.015, "overlap", true, 0.01}};
  for (const Case& c : cases) {
    const double ratio = plane_work(c.dim, c.factor, c.partial, c.energy, G0) / G0;
    EXPECT_NEAR(ratio, 1.0, c.tol)
        << c.dim << "D delta/dx = " << c.factor << ", partial volume " << c.partial
        << (c.energy ? ", energy" : ", stretch") << " criterion";
  }
}

namespace {

// A 3D PMB or LPS bar [0, 20] x [0, 6] x [0, 6] mm; extra: deck text appended.
std::string bar_deck(const std::string& failure, const std::string& displacement,
                     const std::string& extra, const char* model = "pmb") {
  const std::string moduli = std::string(model) == "pmb" ? "youngs_modulus: 1.0e9"
                                                         : "bulk_modulus: 1.0e9, "
                                                           "shear_modulus: 0.5e9";
  return fmt::format(
      "discretization: {{spacing: 1.0e-3, horizon_factor: 3.015}}\n"
      "blocks: [{{name: bar, material: m, shape: {{box: {{min: [0, 0, 0], max: [0.02, 0.006, "
      "0.006]}}}}}}]\n"
      "materials: {{m: {{model: {}, density: 1000, {}, failure: {{{}}}}}}}\n"
      "initial_conditions: [{{block: bar, displacement: [{}]}}]\n"
      "solver: {{final_time: 1.0e-6}}\n{}",
      model, moduli, failure, displacement, extra);
}

bool in_grip(const Model& m, std::size_t i) {
  return m.x[3 * i] < 0.005;
}

}  // namespace

// Under a uniform 2% stretch every bond exceeds s0 = 0.5%: all break, except those with an end
// in the no-fail region, and a pre-crack still cuts bonds there.
TEST(Fracture, NoFailRegionKeepsItsBonds) {
  const std::string extra =
      "node_sets: {grip: {box: {min: [-1, -1, -1], max: [0.005, 1, 1]}}}\n"
      "no_fail: [grip]\n"
      "precracks: [{rectangle: {corner: [0.0025, -1, -1], edge1: [0, 2, 0], edge2: [0, 0, "
      "2]}}]\n";
  for (const char* model : {"pmb", "lps"}) {
    auto prob = test::problem_from_yaml(
        bar_deck("critical_stretch: 0.005", "0.02*x, 0.02*y, 0.02*z", extra, model));
    Model& m = prob->model;
    // Pre-cracked bonds: those crossing x = 2.5 mm.
    std::vector<std::uint8_t> cut(m.num_bonds());
    for (std::size_t i = 0; i < m.num_nodes; ++i)
      for (std::uint64_t k = m.families.offset[i]; k < m.families.offset[i + 1]; ++k) {
        const std::size_t j = m.families.neighbor[k];
        cut[k] = (m.x[3 * i] - 0.0025) * (m.x[3 * j] - 0.0025) < 0;
        EXPECT_EQ(m.intact[k] == kBondBroken, cut[k] != 0) << model;
      }
    prob->compute_forces(true, nullptr);
    std::size_t kept = 0, broken = 0;
    for (std::size_t i = 0; i < m.num_nodes; ++i)
      for (std::uint64_t k = m.families.offset[i]; k < m.families.offset[i + 1]; ++k) {
        const std::size_t j = m.families.neighbor[k];
        if (cut[k]) {
          EXPECT_EQ(m.intact[k], kBondBroken);
        } else if (in_grip(m, i) || in_grip(m, j)) {
          EXPECT_EQ(m.intact[k], kBondNoFail) << model << " bond " << i << "-" << j;
          ++kept;
        } else {
          EXPECT_EQ(m.intact[k], kBondBroken) << model << " bond " << i << "-" << j;
          ++broken;
        }
      }
    EXPECT_GT(kept, 1000u);
    EXPECT_GT(broken, 10000u);
  }
  // Without the no-fail region every bond breaks.
  auto prob =
      test::problem_from_yaml(bar_deck("critical_stretch: 0.005", "0.02*x, 0.02*y, 0.02*z", ""));
  prob->compute_forces(false, nullptr);
  EXPECT_EQ(count_broken(prob->model), prob->model.num_bonds());
}

namespace {

// Two PMB blocks side by side along x, a: x < 0 (s0 = 1%), b: x > 0 (s0 = 3%), under a uniform
// stretch of 1.5%.
std::string pair_deck(const std::string& interfaces) {
  return "discretization: {spacing: 1.0e-3, horizon_factor: 3.015}\n"
         "blocks:\n"
         "  - {name: a, material: weak, shape: {box: {min: [-0.008, 0, 0], max: [0, 0.006, "
         "0.006]}}}\n"
         "  - {name: b, material: strong, shape: {box: {min: [0, 0, 0], max: [0.008, 0.006, "
         "0.006]}}}\n"
         "materials:\n"
         "  weak: {model: pmb, density: 1000, youngs_modulus: 1.0e9, failure: {critical_stretch: "
         "0.01}}\n"
         "  strong: {model: pmb, density: 1000, youngs_modulus: 1.0e9, failure: "
         "{critical_stretch: 0.03}}\n"
         "initial_conditions: [{block: a, displacement: [0.015*x, 0.015*y, 0.015*z]}, {block: b, "
         "displacement: [0.015*x, 0.015*y, 0.015*z]}]\n"
         "solver: {final_time: 1.0e-6}\n" +
         interfaces;
}

// Counts intact bonds by block pair: [aa, ab, bb].
std::array<std::size_t, 3> intact_by_pair(const Model& m) {
  std::array<std::size_t, 3> n{};
  for (std::size_t i = 0; i < m.num_nodes; ++i)
    for (std::uint64_t k = m.families.offset[i]; k < m.families.offset[i + 1]; ++k)
      if (m.intact[k]) ++n[m.block[i] + m.block[m.families.neighbor[k]]];
  return n;
}

std::array<std::size_t, 3> bonds_by_pair(const Model& m) {
  std::array<std::size_t, 3> n{};
  for (std::size_t i = 0; i < m.num_nodes; ++i)
    for (std::uint64_t k = m.families.offset[i]; k < m.families.offset[i + 1]; ++k)
      ++n[m.block[i] + m.block[m.families.neighbor[k]]];
  return n;
}

}  // namespace

TEST(Fracture, InterfaceBondsTakeTheWeakerCriticalStretchByDefault) {
  auto prob = test::problem_from_yaml(pair_deck(""));
  EXPECT_DOUBLE_EQ(prob->pairs.s0_of(0, 1), 0.01);
  EXPECT_DOUBLE_EQ(prob->pairs.s0_of(1, 0), 0.01);
  const auto all = bonds_by_pair(prob->model);
  ASSERT_GT(all[1], 0u);
  prob->compute_forces(false, nullptr);
  const auto kept = intact_by_pair(prob->model);
  EXPECT_EQ(kept[0], 0u);      // a-a: 1.5% > 1%
  EXPECT_EQ(kept[1], 0u);      // a-b: the weaker 1%
  EXPECT_EQ(kept[2], all[2]);  // b-b: 1.5% < 3%
}

TEST(Fracture, InterfaceEntryGivesTheBondsBetweenBlocksTheirOwnLaw) {
  {
    auto prob = test::problem_from_yaml(
        pair_deck("interfaces: [{blocks: [b, a], critical_stretch: 0.02}]\n"));
    EXPECT_DOUBLE_EQ(prob->pairs.s0_of(0, 1), 0.02);
    EXPECT_DOUBLE_EQ(prob->pairs.s0_of(1, 0), 0.02);
    EXPECT_DOUBLE_EQ(prob->pairs.s0_of(0, 0), 0.01);
    const auto all = bonds_by_pair(prob->model);
    prob->compute_forces(false, nullptr);
    const auto kept = intact_by_pair(prob->model);
    EXPECT_EQ(kept[0], 0u);
    EXPECT_EQ(kept[1], all[1]);  // 1.5% < 2%
    EXPECT_EQ(kept[2], all[2]);
  }
  {
    // G0 gives the PMB critical stretch of the pair's (mean) micromodulus.
    const double G0 = 50.0;
    auto prob = test::problem_from_yaml(
        pair_deck(fmt::format("interfaces: [{{blocks: [a, b], fracture_energy: {}}}]\n", G0)));
    const double c = prob->pairs.c_of(0, 1), delta = 3.015e-3;
    EXPECT_NEAR(prob->pairs.s0_of(0, 1), std::sqrt(10.0 * G0 / (kPi * c * std::pow(delta, 5))),
                1e-12);
  }
}

TEST(Fracture, UnbondedInterfaceHasNoBondsAndTransmitsNothing) {
  auto bonded = test::problem_from_yaml(pair_deck(""));
  auto prob = test::problem_from_yaml(pair_deck("interfaces: [{blocks: [a, b], bonded: false}]\n"));
  const auto all = bonds_by_pair(bonded->model), left = bonds_by_pair(prob->model);
  EXPECT_GT(all[1], 0u);
  EXPECT_EQ(left[0], all[0]);
  EXPECT_EQ(left[1], 0u);
  EXPECT_EQ(left[2], all[2]);
  // b moves away at 1 m/s, with no strain: a stays exactly at rest.
  Model& m = prob->model;
  std::fill(m.u.begin(), m.u.end(), 0.0);
  for (std::size_t i = m.blocks[1].begin; i < m.blocks[1].end; ++i) m.v[3 * i] = 1.0;
  auto solver = test::explicit_solver(*prob);
  solver.initialize(false);
  for (int s = 0; s < 20; ++s) solver.step(false);
  for (std::size_t i = m.blocks[0].begin; i < m.blocks[0].end; ++i)
    for (int d = 0; d < 3; ++d) ASSERT_EQ(m.v[3 * i + d], 0.0);
  for (std::size_t i = m.blocks[1].begin; i < m.blocks[1].end; ++i)
    ASSERT_NEAR(m.v[3 * i], 1.0, 1e-12);
}

// The energy criterion breaks a bond when 1/2 c s^2 |xi| reaches w_c: under a uniform stretch
// the long bonds go first; under compression none breaks. The energy that leaves is the broken
// bonds' stored energy.
TEST(Fracture, EnergyCriterionBreaksBondsByTheirStoredEnergy) {
  const double G0 = 20.0, delta = 3.015e-3;
  const double wc = 4.0 * G0 / (kPi * std::pow(delta, 4));
  auto probe = test::problem_from_yaml(
      bar_deck(fmt::format("fracture_energy: {}, criterion: energy", G0), "0, 0, 0", ""));
  const double c = probe->pairs.c_of(0, 0);
  const double rstar = 1.9e-3;  // bonds longer than this break
  const double s = std::sqrt(2.0 * wc / (c * rstar));
  for (const double sign : {1.0, -1.0}) {
    const std::string u = fmt::format("{0}*x, {0}*y, {0}*z", sign * s);
    auto prob = test::problem_from_yaml(
        bar_deck(fmt::format("fracture_energy: {}, criterion: energy", G0), u, ""));
    Model& m = prob->model;
    prob->compute_forces(false, nullptr);
    double expected = 0;
    std::size_t broken = 0;
    for (std::size_t i = 0; i < m.num_nodes; ++i)
      for (std::uint64_t k = m.families.offset[i]; k < m.families.offset[i + 1]; ++k) {
        const std::size_t j = m.families.neighbor[k];
        double r2 = 0;
        for (int d = 0; d < 3; ++d) r2 += std::pow(m.x[3 * j + d] - m.x[3 * i + d], 2);
        const double r0 = std::sqrt(r2);
        const bool should = sign > 0 && r0 > rstar;
        ASSERT_EQ(m.intact[k] == kBondBroken, should) << "bond of length " << r0;
        if (should) {
          ++broken;
          expected += 0.25 * c * s * s * r0 * m.volume[j] * m.volume[i];
        }
      }
    if (sign > 0) {
      EXPECT_GT(broken, 0u);
      EXPECT_NEAR(dissipated_energy(m), expected, 1e-3 * expected);
    } else {
      EXPECT_EQ(broken, 0u);
    }
  }
}

TEST(Fracture, EnergyCriterionIsForBondBasedModels) {
  try {
    test::problem_from_yaml(
        bar_deck("fracture_energy: 20, criterion: energy", "0, 0, 0", "", "lps"));
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("criterion 'energy'"), std::string::npos) << e.what();
  }
}

// LPS's criterion: stress breaks a bond when lambda theta + 2G s reaches E s_c (the dilatation of
// the evaluation before). Under a uniform stretch s in every direction a family has theta = 3s
// (its weighted volume is summed over the same bonds), so sigma_n = 3K s and its bonds break at s =
// E s_c/(3K) = (1 - 2 nu) s_c, here 0.43 s_c, where the stretch criterion waits for s_c. The light
// version, for the sanitizer stage, of the K-field tests (PmmaCens.StressCriterion*).
TEST(Fracture, LpsStressCriterionBreaksAStretchedBodyAtItsNormalStress) {
  const double s0 = 0.005, K = 1.0e9, G = 0.5e9, E = 9 * K * G / (3 * K + G);
  ASSERT_NEAR(E * s0 / (3 * K), 0.4286 * s0, 1e-4 * s0);
  struct Case {
    const char* criterion;
    double s;     // the uniform stretch, in units of s_c
    bool breaks;  // the bonds between ends at theta = 3s
  };
  for (const Case c :
       {Case{"stretch", 0.5, false}, Case{"stress", 0.35, false}, Case{"stress", 0.5, true}}) {
    const std::string u = fmt::format("{0}*x, {0}*y, {0}*z", c.s * s0);
    auto prob = test::problem_from_yaml(bar_deck(
        fmt::format("critical_stretch: {}, criterion: {}", s0, c.criterion), u, "", "lps"));
    Model& m = prob->model;
    prob->compute_forces(false, nullptr);  // the dilatations the second evaluation reads
    const std::vector<double> theta = m.dilatation;
    prob->compute_forces(false, nullptr);
    std::size_t at_3s = 0, broken = 0;
    for (std::size_t i = 0; i < m.num_nodes; ++i) {
      for (std::uint64_t k = m.families.offset[i]; k < m.families.offset[i + 1]; ++k) {
        const std::size_t j = m.families.neighbor[k];
        broken += m.intact[k] == kBondBroken;
        // both ends with theta = 3s: their bonds carry sigma_n = 3K s
        if (std::abs(theta[i] - 3 * c.s * s0) > 1e-12 || std::abs(theta[j] - 3 * c.s * s0) > 1e-12)
          continue;
        ++at_3s;
        ASSERT_EQ(m.intact[k] == kBondBroken, c.breaks)
            << c.criterion << " criterion at s = " << c.s << " s_c";
      }
    }
    EXPECT_GT(at_3s, 1000u);
    if (!c.breaks) {
      EXPECT_EQ(broken, 0u) << c.criterion << " at " << c.s;
    }
  }
}
