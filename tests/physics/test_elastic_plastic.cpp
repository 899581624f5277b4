// Elastic-plastic state-based solid (material/elastic_plastic.hpp): a bulk node under uniaxial
// stress yields at Y (3D with overlap partial volumes, plane stress, plane strain), hydrostatic
// expansion never yields, the plateau and elastic unloading of a bar, the energy balance with the
// plastic work counted.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <functional>
#include <string>

#include "../support.hpp"
#include "peridot/solver/explicit.hpp"

using namespace peridot;

namespace {

constexpr double kE = 200e9, kNu = 0.3, kY = 400e6, kDx = 1e-3;

std::string material(const std::string& extra = "") {
  return fmt::format(
      "{{model: elastic_plastic, density: 7800, youngs_modulus: {}, poissons_ratio: {}, "
      "yield_stress: {}{}}}",
      kE, kNu, kY, extra);
}

// A cube of n^3 cells; disc: more discretization keys.
std::string cube_deck(int n, const std::string& disc, const std::string& extra = "") {
  const double L = n * kDx;
  return fmt::format(
      "discretization: {{spacing: 1.0e-3, horizon_factor: 3.015{}}}\n"
      "blocks: [{{name: cube, material: m, shape: {{box: {{min: [0, 0, 0], max: [{}, {}, "
      "{}]}}}}}}]\n"
      "materials: {{m: {}}}\n"
      "solver: {{final_time: 1.0e-6}}\n",
      disc, L, L, L, material(extra));
}

std::string plate_deck(int n, const std::string& plane) {
  const double L = n * kDx;
  return fmt::format(
      "discretization: {{spacing: 1.0e-3, horizon_factor: 3.015, dimension: 2, thickness: "
      "1.0e-3, plane: {}}}\n"
      "blocks: [{{name: p, material: m, shape: {{rectangle: {{min: [0, 0], max: [{}, {}]}}}}}}]\n"
      "materials: {{m: {}}}\n"
      "solver: {{final_time: 1.0e-6}}\n",
      plane, L, L, material());
}

// Sets u = diag(strain) (x - c) on every node (c the centre, z = 0 in 2D).
void affine(Model& m, double centre, const std::array<double, 3>& strain) {
  for (std::size_t n = 0; n < m.num_nodes; ++n)
    for (int d = 0; d < 3; ++d)
      m.u[3 * n + d] = strain[d] * (m.x[3 * n + d] - (d < m.dimension ? centre : 0.0));
}

// Drives every node along u = strain(k) (x - c), k = 0, 1, ..., committing each step, and
// returns the first k at which the node nearest the centre has plastic strain (-1: none).
int yield_onset(Problem& prob, double centre, int steps,
                const std::function<std::array<double, 3>(int)>& strain) {
  Model& m = prob.model;
  const std::size_t i = test::nearest_node(m, centre, centre, m.dimension == 3 ? centre : 0.0);
  const StateArray* eq = m.state.find("plastic_strain", 0);
  for (int k = 0; k <= steps; ++k) {
    affine(m, centre, strain(k));
    prob.compute_forces(false, nullptr);
    m.state.commit();
    if (eq->read()[i] > 0) return k;
  }
  return -1;
}

}  // namespace

TEST(ElasticPlastic, BulkNodeYieldsAtYUnderUniaxialStress3D) {
  // The lattice sums at delta = 3 dx make the plain lattice's deviatoric response along an axis
  // 16% softer than the continuum (the onset then reads 1.094 Y in strain x E); overlap partial
  // volumes bring the sums to the continuum.
  auto prob = test::problem_from_yaml(cube_deck(15, ", partial_volume: overlap"));
  const double de = kY / kE / 200;
  const int k = yield_onset(*prob, 7.5e-3, 400, [&](int s) {
    return std::array<double, 3>{s * de, -kNu * s * de, -kNu * s * de};
  });
  // The step before the onset is elastic, the onset step plastic: Y lies between.
  const double lo = (k - 1) * de * kE / kY, hi = k * de * kE / kY;
  std::printf("3D bulk node, uniaxial stress: yields between %.4f Y and %.4f Y\n", lo, hi);
  EXPECT_GT(hi, 0.97);
  EXPECT_LT(lo, 1.03);
}

TEST(ElasticPlastic, BulkNodeYieldsAtYUnderUniaxialStress2D) {
  for (const char* plane : {"stress", "strain"}) {
    auto prob = test::problem_from_yaml(plate_deck(31, plane));
    const bool ps = std::string(plane) == "stress";
    // Uniaxial in-plane stress sigma: plane stress eps = sigma/E, eps_y = -nu eps; plane strain
    // eps = (1 - nu^2) sigma/E, eps_y = -nu/(1 - nu) eps.
    const double per_sigma = ps ? 1 / kE : (1 - kNu * kNu) / kE;
    const double lat = ps ? kNu : kNu / (1 - kNu), de = kY * per_sigma / 200;
    const int k = yield_onset(*prob, 15.5e-3, 400, [&](int s) {
      return std::array<double, 3>{s * de, -lat * s * de, 0};
    });
    const double lo = (k - 1) / 200.0, hi = k / 200.0;
    std::printf("2D plane %s bulk node, uniaxial stress: yields between %.4f Y and %.4f Y\n", plane,
                lo, hi);
    EXPECT_GT(hi, 0.97) << plane;
    EXPECT_LT(lo, 1.03) << plane;
  }
}

TEST(ElasticPlastic, HydrostaticExpansionNeverYields) {
  // e^d = e - theta |xi|/3 is 0 in every bond of every node, surface nodes included (theta = 3s
  // exactly), whatever the stretch: no node yields, far past the uniaxial yield strain.
  auto prob = test::problem_from_yaml(cube_deck(9, ""));
  Model& m = prob->model;
  const double s = 20 * kY / kE;
  affine(m, 4.5e-3, {s, s, s});
  prob->compute_forces(true, nullptr);
  m.state.commit();
  const double* eq = m.state.find("plastic_strain", 0)->read();
  double most = 0;
  for (std::size_t i = 0; i < m.num_nodes; ++i) most = std::max(most, eq[i]);
  EXPECT_EQ(most, 0.0);
  // The bulk node's mean stress is 3K s (its stress output).
  const std::size_t c = test::nearest_node(m, 4.5e-3, 4.5e-3, 4.5e-3);
  const double* sig = m.state.find("stress", 0)->read();
  const double K = kE / (3 * (1 - 2 * kNu));
  std::printf("hydrostatic 20 eps_y: max plastic strain %g; bulk mean stress / (3Ks) = %.4f\n",
              most, (sig[6 * c] + sig[6 * c + 1] + sig[6 * c + 2]) / (9 * K * s));
}
