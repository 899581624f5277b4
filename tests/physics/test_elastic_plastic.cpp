// Elastic-plastic state-based solid (material/elastic_plastic.hpp): a bulk node under uniaxial
// stress yields at Y (3D with overlap partial volumes, plane stress, plane strain), hydrostatic
// expansion never yields, the plateau and elastic unloading of a bar, the energy balance with the
// plastic work counted. Beside it, the same breaking plate in LPS (numerical and analytic m) and
// in the viscoelastic solid: the balance closes as dt^2 once families have lost bonds.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <functional>
#include <string>

#include "../support.hpp"
#include "peridot/config/config.hpp"
#include "peridot/run/quasi_static_run.hpp"
#include "peridot/solver/explicit.hpp"

using namespace peridot;

namespace {

constexpr double kE = 200e9, kNu = 0.3, kY = 400e6, kDx = 1e-3;

std::string material(const std::string& extra = "", double Y = kY) {
  return fmt::format(
      "{{model: elastic_plastic, density: 7800, youngs_modulus: {}, poissons_ratio: {}, "
      "yield_stress: {}{}}}",
      kE, kNu, Y, extra);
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

namespace {

// A 2D plane-stress bar 40 x 10 mm, held over x < 3 mm and pulled over x > 37 mm by u_x =
// 0.2 mm g(t): g rises to 1 at t = 0.7, then falls to 0.5 at t = 1 (quasi-static relaxation, 20
// load steps).
std::string bar_deck() {
  return fmt::format(
      "discretization: {{spacing: 1.0e-3, horizon_factor: 3.015, dimension: 2, thickness: "
      "1.0e-3}}\n"
      "blocks: [{{name: bar, material: m, shape: {{rectangle: {{min: [0, 0], max: [0.04, "
      "0.01]}}}}}}]\n"
      "materials: {{m: {}}}\n"
      "node_sets:\n"
      "  left: {{block: bar, rectangle: {{min: [0, 0], max: [0.003, 0.01]}}}}\n"
      "  right: {{block: bar, rectangle: {{min: [0.037, 0], max: [0.04, 0.01]}}}}\n"
      "boundary_conditions:\n"
      "  - {{node_set: left, displacement: [0, 0]}}\n"
      "  - {{node_set: right, displacement: {{x: \"2.0e-4 * (t < 0.7 ? t / 0.7 : 1 - (t - 0.7) / "
      "0.6)\"}}}}\n"
      "solver: {{type: quasi_static, final_time: 1, steps: 20, tolerance: 1.0e-6}}\n",
      material());
}

// Mean x displacement of the column of nodes at x = x0, and mean sigma_xx of the nodes at x =
// x0 more than a horizon from the long edges.
double column_ux(const Model& m, double x0) {
  double s = 0;
  int n = 0;
  for (std::size_t i = 0; i < m.num_nodes; ++i)
    if (std::abs(m.x[3 * i] - x0) < 1e-6) {
      s += m.u[3 * i];
      ++n;
    }
  return s / n;
}
double column_sigma_xx(const Model& m, double x0) {
  const double* sig = m.state.find("stress", 0)->read();
  double s = 0;
  int n = 0;
  for (std::size_t i = 0; i < m.num_nodes; ++i)
    if (std::abs(m.x[3 * i] - x0) < 1e-6 && m.x[3 * i + 1] > 3.1e-3 && m.x[3 * i + 1] < 6.9e-3) {
      s += sig[6 * i];
      ++n;
    }
  return s / n;
}

}  // namespace

TEST(ElasticPlastic, BarPlateausAtYAndUnloadsElastically) {
  const config::Config cfg = config::parse_deck(bar_deck(), "test.yaml", ".");
  auto prob = build_problem(cfg);
  QuasiStaticSolver qs = quasi_static_solver(*prob, quasi_static_options(cfg.solver, prob->steps));
  ASSERT_TRUE(qs.initialize(true).converged);
  const Model& m = prob->model;
  std::vector<double> strain, stress;
  for (long s = 0; s < prob->steps; ++s) {
    const LoadStepReport rep = qs.step(true);
    ASSERT_TRUE(rep.converged) << rep.message;
    // The middle of the bar: strain over 14.5..25.5 mm, stress at 20.5 mm away from the edges.
    strain.push_back((column_ux(m, 25.5e-3) - column_ux(m, 14.5e-3)) / 11e-3);
    stress.push_back(column_sigma_xx(m, 20.5e-3));
  }
  // Loading: the first step's slope (elastic) and the plateau at the peak (step 14, t = 0.7).
  const double slope0 = stress[0] / strain[0];
  const double plateau = stress[13];
  // Unloading: the slope over the 6 unloading steps.
  const double slope1 = (stress[13] - stress[19]) / (strain[13] - strain[19]);
  std::printf(
      "plane-stress bar: elastic slope %.4g GPa (E = %.4g), plateau %.4f Y at strain %.2f eps_y, "
      "unloading slope / loading slope = %.4f\n",
      slope0 / 1e9, kE / 1e9, plateau / kY, strain[13] / (kY / kE), slope1 / slope0);
  EXPECT_NEAR(plateau / kY, 1.0, 0.03);
  EXPECT_NEAR(slope1 / slope0, 1.0, 0.02);
  EXPECT_GT(strain[13], 2 * kY / kE);  // well into the plastic range
  // Work done = elastic energy + plastic work (in dissipated_energy).
  const double work = qs.external_work(), stored = strain_energy(m), plastic = dissipated_energy(m);
  std::printf("  external work %.5g J = strain %.5g + plastic %.5g (%.2e)\n", work, stored, plastic,
              (work - stored - plastic) / work);
  EXPECT_GT(plastic, 0.5 * work);
  EXPECT_NEAR(work, stored + plastic, 1e-2 * work);
}

TEST(ElasticPlastic, ExplicitEnergyBalanceClosesWithPlasticWork) {
  // The free plate of Lps.EnergyConservation with 5 times its smooth initial velocity and Y = 100
  // MPa: it yields in stretching, bending and twisting; kinetic + strain energy + plastic work
  // stays the initial kinetic energy.
  const auto b =
      test::explicit_energy_balance(test::free_plate_deck(material("", 100e6), 5), 400, 10);
  std::printf(
      "explicit elastic-plastic plate: plastic work %.3g of the initial kinetic energy, "
      "largest imbalance %.2e of it\n",
      b.dissipated / b.initial, b.worst / b.initial);
  EXPECT_GT(b.dissipated, 0.1 * b.initial);
  EXPECT_LT(b.worst, 1e-2 * b.initial);
}

namespace {

// The free plate of ExplicitEnergyBalanceClosesWithPlasticWork (Y = 100 MPa) at 10 times the
// smooth initial velocity of Lps.EnergyConservation, over 200 stable time steps in n steps;
// extra: more material keys. The largest |KE + SE + dissipated - E0| over the steps as a
// fraction of E0, whether the dissipated energy ever fell, the bonds broken.
struct Balance {
  double worst = 0, dissipated = 0, fall = 0;
  std::size_t broken = 0;
};
Balance plate_balance(const std::string& mat, int n) {
  const std::string deck = test::free_plate_deck(mat, 10);
  const double dt = test::problem_from_yaml(deck)->time_step;
  auto prob = test::problem_from_yaml(test::edit(
      deck, "final_time: 1.0e-3", fmt::format("final_time: {}, steps: {}", 200 * dt, n)));
  Model& m = prob->model;
  ExplicitSolver solver = test::explicit_solver(*prob);
  solver.initialize(true);
  const double e0 = kinetic_energy(m) + strain_energy(m);
  Balance b;
  for (int s = 1; s <= n; ++s) {
    solver.step(true);
    const double d = dissipated_energy(m);
    b.fall = std::max(b.fall, b.dissipated - d);
    b.dissipated = d;
    b.worst = std::max(
        b.worst, std::abs(kinetic_energy(m) + strain_energy(m) + d - e0 - solver.external_work()));
  }
  b.worst /= e0;
  b.dissipated /= e0;
  b.fall /= e0;
  b.broken = count_broken(m);
  return b;
}

const char* kFailure = ", failure: {critical_stretch: 4.0e-3}";

}  // namespace

TEST(ElasticPlastic, PlasticWorkBalanceIsSecondOrderInTheTimeStep) {
  // Plastic flow, no failure: velocity Verlet's energy error, with the plastic work by the
  // trapezoidal rule, falls as dt^2.
  const Balance coarse = plate_balance(material("", 100e6), 200);
  const Balance fine = plate_balance(material("", 100e6), 400);
  const double order = std::log2(coarse.worst / fine.worst);
  std::printf(
      "plastic plate: plastic work %.3f E0; worst imbalance %.2e (dt), %.2e (dt/2): order %.2f\n",
      fine.dissipated, coarse.worst, fine.worst, order);
  EXPECT_GT(fine.dissipated, 0.1);
  EXPECT_LT(coarse.worst, 1e-3);
  EXPECT_NEAR(order, 2.0, 0.3);
}

TEST(ElasticPlastic, EnergyBalanceClosesWhileBondsBreak) {
  // The plate yields and breaks (14,944 bonds at dt): the energy that leaves with breaking
  // bonds is charged as LPS charges it (the drop of the node's energy less velocity Verlet's
  // half-kick share), the force is the gradient of the energy once families have lost bonds, and
  // the plastic work's trapezoidal rule uses the norm over the bonds left. The balance then holds
  // as LPS's does on the same plate, and closes nearly as dt^2 (1.67: the work of the isotropic
  // force state on the plastic flow, at nodes that lost bonds, is taken at the step's end).
  const std::string lps_mat =
      std::string("{model: lps, density: 7800, youngs_modulus: 2e11, poissons_ratio: 0.3") +
      kFailure + "}";
  const Balance lps = plate_balance(lps_mat, 200);
  const Balance elastic = plate_balance(material(kFailure, 1e12), 200);
  const Balance coarse = plate_balance(material(kFailure, 100e6), 200);
  const Balance fine = plate_balance(material(kFailure, 100e6), 400);
  const double order = std::log2(coarse.worst / fine.worst);
  std::printf(
      "breaking plate: worst imbalance LPS %.2e (%zu bonds broken), elastic_plastic never "
      "yielding %.2e (%zu), yielding %.2e (%zu; dissipated %.3f E0), at dt/2 %.2e: order %.2f\n",
      lps.worst, lps.broken, elastic.worst, elastic.broken, coarse.worst, coarse.broken,
      coarse.dissipated, fine.worst, order);
  EXPECT_GT(coarse.broken, 10000u);
  EXPECT_GT(coarse.dissipated, 0.05);
  EXPECT_LT(elastic.worst, 2 * lps.worst + 1e-4);
  EXPECT_LT(coarse.worst, 2 * lps.worst + 1e-4);
  EXPECT_GT(order, 1.5);
  // The dissipated energy never falls: the dilatation is the elastic one, which a failing bond
  // with a large plastic extension does not move by that extension.
  EXPECT_EQ(coarse.fall, 0.0);
  EXPECT_EQ(fine.fall, 0.0);
  EXPECT_EQ(elastic.fall, 0.0);
  EXPECT_EQ(lps.fall, 0.0);
}

namespace {

// The plate of EnergyBalanceClosesWhileBondsBreak in an elastic LPS (extra: more keys) or a
// viscoelastic solid: at dt and dt/2, printed with the order of the worst imbalance in dt.
struct Orders {
  Balance coarse, fine;
  double order;
};
Orders balance_orders(const char* name, const std::string& mat) {
  Orders o{plate_balance(mat, 200), plate_balance(mat, 400), 0};
  o.order = std::log2(o.coarse.worst / o.fine.worst);
  std::printf(
      "breaking %s plate: %zu bonds broken; worst imbalance %.2e (dt), %.2e (dt/2): order "
      "%.2f\n",
      name, o.coarse.broken, o.coarse.worst, o.fine.worst, o.order);
  return o;
}

std::string lps_material(const std::string& extra = "") {
  return std::string("{model: lps, density: 7800, youngs_modulus: 2e11, poissons_ratio: 0.3") +
         kFailure + extra + "}";
}

}  // namespace

TEST(Lps, EnergyBalanceClosesWhileBondsBreak) {
  // Once a family has lost bonds, sum w |xi|^2 V over the bonds left is less than m, and the
  // force state is the derivative of the node's energy only with the term -(b/m) |xi| S/m, S =
  // sum w e^d |xi| V = theta (m - m')/tf: with it the balance closes as dt^2.
  const Orders o = balance_orders("LPS", lps_material());
  EXPECT_GT(o.coarse.broken, 2000u);
  EXPECT_GT(o.order, 1.7);
  EXPECT_EQ(o.coarse.fall, 0.0);
}

TEST(Lps, AnalyticWeightedVolumeConservesEnergyAsDtSquared) {
  // With the continuum m, sum w |xi|^2 V over a family is not m (at the surface by far): S is not
  // 0 for whole families either, and without its term the force is not the gradient of W (main
  // before the fix: 2.78e-3 at dt, 2.94e-3 at dt/2). The term is kept for every node there, with
  // failure (7,486 bonds broken) and without.
  const Orders intact = balance_orders(
      "LPS (analytic m, no failure)",
      std::string("{model: lps, density: 7800, youngs_modulus: 2e11, poissons_ratio: "
                  "0.3, weighted_volume: analytic}"));
  const Orders o = balance_orders("LPS (analytic m)", lps_material(", weighted_volume: analytic"));
  EXPECT_EQ(intact.coarse.broken, 0u);
  EXPECT_GT(intact.order, 1.7);
  EXPECT_GT(o.coarse.broken, 2000u);
  EXPECT_GT(o.order, 1.7);
}

TEST(Viscoelastic, EnergyBalanceClosesWhileBondsBreak) {
  // The back extensions of the bonds left carry the old family's history, so S = sum w (e^d -
  // lambda e^b) |xi| V is not 0 once bonds break; with the S term in the force state and
  // failing bonds charged as LPS charges them the balance closes as dt^2.
  const Orders o = balance_orders(
      "viscoelastic",
      std::string("{model: viscoelastic, density: 8000, bulk_modulus: 1.6e11, shear_modulus: "
                  "7.9e10, relaxation_fraction: 0.5, relaxation_time: 2.0e-6") +
          kFailure + "}");
  EXPECT_GT(o.coarse.broken, 1000u);
  EXPECT_GT(o.order, 1.7);
}
