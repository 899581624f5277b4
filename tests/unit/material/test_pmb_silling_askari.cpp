// The Silling-Askari failure criterion of LAMMPS peri/pmb (failure.alpha): s0_i = s00 - alpha
// s_min_i from the previous evaluation, a bond breaking when s > min(s0_i, s0_j). A hand-made
// three-node case checks s0 and every break decision; a jittered block checks that alpha = 0 is
// bitwise the plain criterion and that alpha > 0 does not depend on the thread count.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>

#include "../../support.hpp"
#include "peridot/material/pmb.hpp"

using namespace peridot;

namespace {

// Three nodes on a line, dx = 1 mm, horizon 2.5 dx: bonds 0-1 and 1-2 (|xi| = dx), 0-2 (2 dx).
std::string three_nodes(double alpha, const std::string& extra = "") {
  return "discretization: {spacing: 1.0e-3, horizon_factor: 2.5}\n"
         "blocks:\n"
         "  - {name: a, material: m, shape: {box: {min: [0, 0, 0], max: [0.003, 0.001, 0.001]}}}\n"
         "materials:\n"
         "  m: {model: pmb, density: 2200, bulk_modulus: 1.0e10,\n"
         "      failure: {critical_stretch: 0.01, alpha: " +
         std::to_string(alpha) + extra +
         "}}\n"
         "solver: {final_time: 1.0e-6}\n";
}

struct Line {
  std::unique_ptr<Problem> prob;
  std::size_t n[3];
  void set(double u1, double u2) {  // x displacements of nodes 1 and 2 (node 0 fixed), in dx
    Model& m = prob->model;
    for (double& u : m.u) u = 0;
    m.u[3 * n[1]] = u1 * 1.0e-3;
    m.u[3 * n[2]] = u2 * 1.0e-3;
  }
  bool intact(int a, int b) const {
    const Model& m = prob->model;
    const std::size_t k = test::reverse_bond(m, n[b], n[a]);  // bond a -> b
    EXPECT_NE(k, std::string::npos);
    EXPECT_EQ(m.intact[k], m.intact[test::reverse_bond(m, n[a], n[b])]);
    return m.intact[k] != 0;
  }
  double s0(int a) const {
    const auto& pmb = dynamic_cast<const PmbMaterial&>(*prob->materials[0]);
    return pmb.silling_askari_s0().at(n[a]);
  }
};

Line make_line(double alpha, const std::string& extra = "") {
  Line l{test::problem_from_yaml(three_nodes(alpha, extra)), {}};
  const Model& m = l.prob->model;
  EXPECT_EQ(m.num_nodes, 3u);
  for (int a = 0; a < 3; ++a) l.n[a] = test::nearest_node(m, 0.5e-3 + a * 1.0e-3, 0.5e-3, 0.5e-3);
  EXPECT_EQ(m.num_bonds(), 6u);
  return l;
}

template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

}  // namespace

TEST(SillingAskari, ThreeNodesByHand) {
  const double s00 = 0.01, alpha = 0.25;
  Line l = make_line(alpha);
  // Evaluation 1 (every s0 is s00): s01 = -0.02, s12 = 0.009, s02 = -0.0055; nothing breaks.
  l.set(-0.02, -0.011);
  l.prob->compute_forces(false, nullptr);
  EXPECT_TRUE(l.intact(0, 1) && l.intact(1, 2) && l.intact(0, 2));
  // s0_i = s00 - alpha min_k s_ik (compression raises it).
  EXPECT_NEAR(l.s0(0), s00 - alpha * -0.02, 1e-12);
  EXPECT_NEAR(l.s0(1), s00 - alpha * -0.02, 1e-12);
  EXPECT_NEAR(l.s0(2), s00 - alpha * -0.0055, 1e-12);  // 0.011375
  // Evaluation 2: s01 = 0.012 < min(0.015, 0.015) holds; s12 = 0.0112 < min(0.015, 0.011375)
  // holds; s02 = 0.0116 > min(s0_0, s0_2) = 0.011375 breaks (it would hold against the max).
  // Every one of them exceeds s00: the plain criterion would break all three.
  l.set(0.012, 0.0232);
  l.prob->compute_forces(false, nullptr);
  EXPECT_TRUE(l.intact(0, 1));
  EXPECT_TRUE(l.intact(1, 2));
  EXPECT_FALSE(l.intact(0, 2));
  // s_min over the bonds intact at the start of the pass (0-2 included, it broke in it):
  // tension lowers s0 (no clamp at 0, as in LAMMPS).
  EXPECT_NEAR(l.s0(0), s00 - alpha * 0.0116, 1e-12);
  EXPECT_NEAR(l.s0(1), s00 - alpha * 0.0112, 1e-12);
  EXPECT_NEAR(l.s0(2), s00 - alpha * 0.0112, 1e-12);
  // Evaluation 3, same stretches: s01 = 0.012 > min(0.0071, 0.0072) and s12 = 0.0112 > 0.0072.
  l.prob->compute_forces(false, nullptr);
  EXPECT_FALSE(l.intact(0, 1));
  EXPECT_FALSE(l.intact(1, 2));
  // s_min is over the bonds intact at the start of the pass (both broke in it).
  EXPECT_NEAR(l.s0(0), s00 - alpha * 0.012, 1e-12);
  // A pass that starts with no intact bond leaves s0 = +infinity.
  l.prob->compute_forces(false, nullptr);
  EXPECT_EQ(l.s0(0), std::numeric_limits<double>::infinity());

  // The plain criterion (alpha = 0) on evaluation 2's stretches breaks every bond at once.
  Line p = make_line(0.0);
  p.set(-0.02, -0.011);
  p.prob->compute_forces(false, nullptr);
  EXPECT_TRUE(p.intact(0, 1) && p.intact(1, 2) && p.intact(0, 2));
  p.set(0.012, 0.0232);
  p.prob->compute_forces(false, nullptr);
  EXPECT_FALSE(p.intact(0, 1) || p.intact(1, 2) || p.intact(0, 2));
}

// failure.force_on_breaking_step (LAMMPS's order): a bond that breaks still pushes in the
// evaluation in which it breaks, and only then.
TEST(SillingAskari, ForceOnBreakingStepKeepsTheBreakingBondOnce) {
  Line a = make_line(0.0, ", force_on_breaking_step: true");
  Line b = make_line(0.0);
  // s01 = 0.005, s12 = 0.0112 > s00 = 0.01, s02 = 0.0081: bond 1-2 breaks in both.
  for (Line* l : {&a, &b}) {
    l->set(0.005, 0.0162);
    l->prob->compute_forces(false, nullptr);
    EXPECT_TRUE(l->intact(0, 1) && l->intact(0, 2));
    EXPECT_FALSE(l->intact(1, 2));
  }
  const double c = a.prob->materials[0]->micromodulus(), V = 1.0e-9;
  const Model &ma = a.prob->model, &mb = b.prob->model;
  // Node 2 still takes bond 2->1's force c s V along -x in a, not in b.
  const double bond = -c * 0.0112 * V;
  EXPECT_NEAR(ma.f[3 * a.n[2]] - mb.f[3 * b.n[2]], bond, 1e-9 * std::abs(bond));
  EXPECT_NEAR(ma.f[3 * a.n[1]] - mb.f[3 * b.n[1]], -bond, 1e-9 * std::abs(bond));
  EXPECT_NEAR(ma.f[3 * a.n[0]], mb.f[3 * b.n[0]], 1e-9 * std::abs(bond));
  // The next evaluation: the bond is gone in both.
  for (Line* l : {&a, &b}) l->prob->compute_forces(false, nullptr);
  for (int k = 0; k < 3; ++k)
    EXPECT_NEAR(ma.f[3 * a.n[k]], mb.f[3 * b.n[k]], 1e-9 * std::abs(bond));
}

namespace {
// Jittered block with the LAMMPS edge ramp (general kernel) and small random displacements.
const char* kBlock =
    "discretization: {spacing: 1.0e-3, horizon_factor: 3.015, jitter: 0.2, seed: 3,\n"
    "                 partial_volume: linear}\n"
    "blocks:\n"
    "  - {name: a, material: m, shape: {box: {min: [0, 0, 0], max: [0.011, 0.009, 0.007]}}}\n"
    "materials:\n"
    "  m: {model: pmb, density: 8000, bulk_modulus: 1.6e11, failure: {critical_stretch: 8.0e-4}}\n"
    "solver: {final_time: 1.0e-6}\n";
}  // namespace

TEST(SillingAskari, AlphaZeroIsThePlainCriterionBitwise) {
  const int threads_before = omp_get_max_threads();
  for (int threads : {1, 2}) {
    omp_set_num_threads(threads);
    auto prob = test::problem_from_yaml(kBlock);
    Model& m = prob->model;
    ASSERT_FALSE(m.bond_scale.empty());
    const double c = prob->materials[0]->micromodulus();
    const double s00 = prob->materials[0]->critical_stretch();
    test::randomize_state(m);
    Model ref = m;
    std::vector<double> prev(m.num_nodes, s00), next(m.num_nodes, 0.0);
    for (int pass = 0; pass < 3; ++pass) {
      const SillingAskari sa{s00, 0.0, 0, prev.data(), next.data(), false, prev.size()};
      pmb_forces_general(m, 0, m.num_nodes, c, s00, 0.0, nullptr, true, {}, &sa);
      pmb_forces_general(ref, 0, ref.num_nodes, c, s00, 0.0, nullptr, true);
      prev.swap(next);
      for (double& u : m.u) u *= 1.2;
      for (double& u : ref.u) u *= 1.2;
    }
    std::size_t broken = 0;
    for (auto b : m.intact) broken += b ? 0 : 1;
    EXPECT_GT(broken, m.num_bonds() / 20) << "too few bonds broke to exercise failure";
    EXPECT_TRUE(same_bits(m.intact, ref.intact));
    EXPECT_TRUE(same_bits(m.f, ref.f));
    EXPECT_TRUE(same_bits(m.dissipated, ref.dissipated));
    EXPECT_TRUE(same_bits(m.strain_energy_density, ref.strain_energy_density));
  }
  omp_set_num_threads(threads_before);
}

TEST(SillingAskari, AlphaBreaksDifferentlyAndIndependentlyOfThreads) {
  const int threads_before = omp_get_max_threads();
  std::string deck = kBlock;
  deck.replace(deck.find("8.0e-4}"), 7, "8.0e-4, alpha: 0.25}");
  std::vector<std::uint8_t> intact[2];
  std::vector<double> f[2];
  for (int threads : {1, 2}) {
    omp_set_num_threads(threads);
    auto prob = test::problem_from_yaml(deck);
    test::randomize_state(prob->model);
    for (int pass = 0; pass < 3; ++pass) {
      prob->compute_forces(false, nullptr);
      for (double& u : prob->model.u) u *= 1.2;
    }
    intact[threads - 1] = prob->model.intact;
    f[threads - 1] = prob->model.f;
  }
  EXPECT_TRUE(same_bits(intact[0], intact[1]));
  EXPECT_TRUE(same_bits(f[0], f[1]));
  // The same passes with alpha = 0 break a different set of bonds.
  auto plain = test::problem_from_yaml(kBlock);
  test::randomize_state(plain->model);
  for (int pass = 0; pass < 3; ++pass) {
    plain->compute_forces(false, nullptr);
    for (double& u : plain->model.u) u *= 1.2;
  }
  EXPECT_FALSE(same_bits(intact[0], plain->model.intact));
  omp_set_num_threads(threads_before);
}

// The AVX-512 path packs each neighbour's s0 from SillingAskari::size entries: a caller that
// leaves size at 0 would break every bond, so the kernel refuses it (an empty range is fine).
TEST(SillingAskari, KernelRefusesAnExtentThatDoesNotCoverTheNodes) {
  Line l = make_line(0.25);
  Model& m = l.prob->model;
  const double c = l.prob->materials[0]->micromodulus();
  const double s00 = l.prob->materials[0]->critical_stretch();
  std::vector<double> prev(m.num_nodes, s00), next(m.num_nodes, 0.0);
  const SillingAskari none{s00, 0.25, 0, prev.data(), next.data()};
  EXPECT_THROW(pmb_forces_general(m, 0, m.num_nodes, c, s00, 0.0, nullptr, false, {}, &none),
               std::invalid_argument);
  EXPECT_NO_THROW(pmb_forces_general(m, 0, 0, c, s00, 0.0, nullptr, false, {}, &none));
  // An extent of the right length that starts past the first node does not cover it either.
  const SillingAskari shifted{s00, 0.25, 1, prev.data(), next.data(), false, prev.size()};
  EXPECT_THROW(pmb_forces_general(m, 0, m.num_nodes, c, s00, 0.0, nullptr, false, {}, &shifted),
               std::invalid_argument);
  const SillingAskari all{s00, 0.25, 0, prev.data(), next.data(), false, prev.size()};
  EXPECT_NO_THROW(pmb_forces_general(m, 0, m.num_nodes, c, s00, 0.0, nullptr, false, {}, &all));
  for (std::uint8_t b : m.intact) EXPECT_EQ(b, 1) << "no displacement, no bond may break";
}
