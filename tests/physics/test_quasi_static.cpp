// Quasi-static solver: a bar in uniaxial tension (fixed at one end, pulled by a body force on a
// layer at the other) solved by load stepping, against the classical answer (PMB with the
// surface correction) and against the explicit solution brought to rest by a slow, smooth
// ramp (time-averaged over the last period); Newton against relaxation; bond breaking.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <string>

#include "../support.hpp"
#include "peridot/config/config.hpp"
#include "peridot/run/quasi_static_run.hpp"
#include "peridot/solver/tangent.hpp"

namespace peridot {
namespace {

constexpr double kSigma = 2.0e8, kLayer = 0.003;

// The bar: fixed over x < 3 mm, a traction kSigma spread as a body force over x > L - 3 mm.
// load: the body force's time function (t is the load parameter or the time).
// W: the side of the square cross-section.
std::string bar_deck(const std::string& material, const std::string& solver, bool correction,
                     const std::string& load, double W) {
  return "discretization: {spacing: 1.0e-3, horizon_factor: 3.015, surface_correction: " +
         std::string(correction ? "true" : "false") +
         "}\n"
         "blocks:\n" +
         fmt::format(
             "  - {{name: bar, material: m, shape: {{box: {{min: [0, 0, 0], max: [0.04, "
             "{0}, {0}]}}}}}}\n",
             W) +
         "materials:\n  m: " + material + "\n" +
         fmt::format(
             "node_sets:\n"
             "  left: {{block: bar, box: {{min: [0, 0, 0], max: [0.003, {0}, {0}]}}}}\n"
             "  right: {{block: bar, box: {{min: [0.037, 0, 0], max: [0.04, {0}, {0}]}}}}\n",
             W) +
         "boundary_conditions:\n"
         "  - {node_set: left, displacement: [0, 0, 0]}\n"
         "  - {node_set: right, body_force: {x: \"" +
         fmt::format("{:.17g}", kSigma / kLayer) + " * (" + load +
         ")\"}}\n"
         "solver: " +
         solver + "\n";
}

struct Built {
  config::Config cfg;
  std::unique_ptr<Problem> prob;
};
Built build(const std::string& yaml) {
  Built b{config::parse_deck(yaml, "test.yaml", "."), nullptr};
  b.prob = build_problem(b.cfg);
  return b;
}

// Mean x displacement of the cross-section of nodes at x = x0.
double section_ux(const Model& m, double x0) {
  double s = 0;
  int n = 0;
  for (std::size_t i = 0; i < m.num_nodes; ++i)
    if (std::abs(m.x[3 * i] - x0) < 1e-5) {
      s += m.u[3 * i];
      ++n;
    }
  EXPECT_GT(n, 0);
  return s / n;
}

double middle_strain(const Model& m) {
  return (section_ux(m, 0.0255) - section_ux(m, 0.0145)) / 0.011;
}

// Solves the bar quasi-statically; returns the problem at t = 1.
Built solve_quasi_static(const std::string& material, bool correction, const std::string& method,
                         double tolerance, double W, int steps = 2) {
  Built b = build(bar_deck(material,
                           "{type: quasi_static, steps: " + std::to_string(steps) + ", method: " +
                               method + ", tolerance: " + fmt::format("{:g}", tolerance) + "}",
                           correction, "t", W));
  QuasiStaticSolver qs =
      quasi_static_solver(*b.prob, quasi_static_options(b.cfg.solver, b.prob->steps));
  LoadStepReport rep = qs.initialize(false);
  EXPECT_TRUE(rep.converged);
  for (long s = 0; s < b.prob->steps; ++s) {
    rep = qs.step(true);
    EXPECT_TRUE(rep.converged) << rep.message;
  }
  // The reaction at the fixed end balances the applied force kSigma A.
  double rx = 0;
  for (std::size_t k = 0; k < b.prob->loads.dofs.size(); ++k)
    if (b.prob->loads.dofs[k].component == 0) rx += qs.reaction()[k];
  EXPECT_NEAR(rx, -kSigma * W * W, 1e-4 * kSigma * W * W);
  // Work done = energy stored (elastic, no bond breaks).
  EXPECT_NEAR(qs.external_work(), strain_energy(b.prob->model), 2e-3 * qs.external_work());
  return b;
}

// The explicit solution under a (1 - cos) ramp of 300 us (about 10 periods of the bar's
// fundamental mode, 4 L / c0 = 31 us), displacements averaged over the last 31 us of a 361 us
// run: the vibration the ramp leaves is below 0.3% of the static answer and averages out.
std::vector<double> explicit_at_rest(const std::string& material, bool correction) {
  const double end = 3.61e-4, window = 3.1e-5;
  Built b = build(bar_deck(material, "{type: explicit, final_time: 3.61e-4}", correction,
                           "t < 3.0e-4 ? 0.5 * (1 - cos(pi * t / 3.0e-4)) : 1", 0.006));
  ExplicitSolver solver = test::explicit_solver(*b.prob);
  solver.initialize(false);
  const Model& m = b.prob->model;
  std::vector<double> mean(m.u.size(), 0.0);
  long samples = 0;
  while (solver.time() < end) {
    solver.step(false);
    if (solver.time() > end - window) {
      for (std::size_t d = 0; d < m.u.size(); ++d) mean[d] += m.u[d];
      ++samples;
    }
  }
  for (double& x : mean) x /= static_cast<double>(samples);
  return mean;
}

double max_abs(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s = std::max(s, std::abs(x));
  return s;
}

const std::string kPmb = "{model: pmb, density: 8000, youngs_modulus: 200.0e9}";
const std::string kLps =
    "{model: lps, density: 8000, youngs_modulus: 200.0e9, poissons_ratio: 0.3}";

// A 10 x 10 node cross-section (6 x 6 leaves the correction 4% short). Without the surface
// correction the bar is about 20% too soft.
TEST(QuasiStatic, PmbBarMatchesClassicalWithSurfaceCorrection) {
  const double E = 200.0e9;
  Built b = solve_quasi_static(kPmb, true, "relaxation", 1e-6, 0.01, 1);
  EXPECT_NEAR(middle_strain(b.prob->model), kSigma / E, 0.01 * kSigma / E);
  Built plain = solve_quasi_static(kPmb, false, "relaxation", 1e-6, 0.01, 1);
  EXPECT_GT(middle_strain(plain.prob->model), 1.1 * kSigma / E);
  std::printf("middle strain / (sigma/E): %.5f with the surface correction, %.5f without\n",
              middle_strain(b.prob->model) * E / kSigma,
              middle_strain(plain.prob->model) * E / kSigma);
}

namespace {
// The quasi-static field against the explicit solution brought to rest: within 1% of max |u|.
void expect_quasi_static_matches_explicit(const std::string& material, bool correction) {
  Built b = solve_quasi_static(material, correction, "relaxation", 1e-8, 0.006);
  const std::vector<double> ue = explicit_at_rest(material, correction);
  const Model& m = b.prob->model;
  double diff = 0;
  for (std::size_t d = 0; d < m.u.size(); ++d) diff = std::max(diff, std::abs(m.u[d] - ue[d]));
  EXPECT_LT(diff, 0.01 * max_abs(m.u));
  std::printf("max |u_qs - u_explicit| / max |u| = %.3g\n", diff / max_abs(m.u));
}
}  // namespace

TEST(QuasiStatic, PmbBarMatchesExplicitAtRest) {
  expect_quasi_static_matches_explicit(kPmb, true);
}

TEST(QuasiStatic, LpsBarMatchesExplicitAtRest) {
  expect_quasi_static_matches_explicit(kLps, false);
}

// Newton and relaxation reach the same equilibrium, to their tolerances; Newton in a few
// iterations per load step (the problem is nearly linear: quadratic convergence from the
// predictor).
void expect_newton_matches_relaxation(const std::string& material, const std::string& linear) {
  Built relax = solve_quasi_static(material, false, "relaxation", 1e-9, 0.006);
  Built b = build(bar_deck(
      material,
      "{type: quasi_static, steps: 2, method: newton, tolerance: 1e-10, linear_solver: " + linear +
          "}",
      false, "t", 0.006));
  QuasiStaticSolver qs =
      quasi_static_solver(*b.prob, quasi_static_options(b.cfg.solver, b.prob->steps));
  qs.initialize(false);
  for (int s = 0; s < 2; ++s) {
    const LoadStepReport rep = qs.step(false);
    EXPECT_TRUE(rep.converged) << rep.message;
    EXPECT_EQ(rep.fallbacks, 0) << rep.message;
    EXPECT_LE(rep.iterations, 4) << "Newton iterations at load step " << s + 1;
    std::printf("Newton load step %d: %ld iterations, relative residual %.3g\n", s + 1,
                rep.iterations, rep.residual);
    EXPECT_LE(rep.residual, 1e-10);
  }
  const Model& m = b.prob->model;
  double diff = 0;
  for (std::size_t d = 0; d < m.u.size(); ++d)
    diff = std::max(diff, std::abs(m.u[d] - relax.prob->model.u[d]));
  EXPECT_LT(diff, 1e-6 * max_abs(m.u));
  std::printf("max |u_newton - u_relaxation| / max |u| = %.3g\n", diff / max_abs(m.u));
}

TEST(QuasiStatic, NewtonMatchesRelaxationPmb) {
  expect_newton_matches_relaxation(kPmb, "ldlt");
}
TEST(QuasiStatic, NewtonMatchesRelaxationLps) {
  expect_newton_matches_relaxation(kLps, "cg");
}

// The assembled tangent against differences of forces at a deformed state: K v = -(f(u + h v)
// - f(u - h v)) V / 2h, for PMB and LPS, 3D and 2D, constant and linear influence, and a
// broken bond or two.
void expect_tangent_matches_forces(const std::string& yaml) {
  auto prob = test::problem_from_yaml(yaml);
  Model& m = prob->model;
  const std::size_t n3 = 3 * m.num_nodes;
  for (std::size_t d = 0; d < n3; ++d) {
    if (m.dimension == 2 && d % 3 == 2) continue;
    m.u[d] = 2e-5 * std::sin(1.7 * static_cast<double>(d) + 0.3);
  }
  m.intact[5] = 0;  // a broken bond (both ends)
  m.intact[test::reverse_bond(m, test::nearest_node(m, m.x[0], m.x[1], m.x[2]),
                              m.families.neighbor[5])] = 0;
  const ForceCall held{false, true};  // as the quasi-static solves evaluate
  prob->compute_forces(held, nullptr);
  std::vector<std::int64_t> free_index(n3);
  std::int64_t nf = 0;
  for (std::size_t d = 0; d < n3; ++d) free_index[d] = nf++;
  Eigen::SparseMatrix<double> K;
  assemble_tangent(m, prob->pairs, free_index, nf, K);
  Eigen::VectorXd v(nf);
  for (std::int64_t d = 0; d < nf; ++d)
    v[d] = (m.dimension == 2 && d % 3 == 2) ? 0.0 : std::cos(0.9 * static_cast<double>(d));
  const Eigen::VectorXd Kv = K * v;
  const double h = 1e-9;
  const std::vector<double> u0 = m.u;
  for (std::size_t d = 0; d < n3; ++d) m.u[d] = u0[d] + h * v[static_cast<Eigen::Index>(d)];
  prob->compute_forces(held, nullptr);
  const std::vector<double> fp = m.f;
  for (std::size_t d = 0; d < n3; ++d) m.u[d] = u0[d] - h * v[static_cast<Eigen::Index>(d)];
  prob->compute_forces(held, nullptr);
  double err = 0, scale = 0;
  for (std::size_t d = 0; d < n3; ++d) {
    const double fd = -(fp[d] - m.f[d]) * m.volume[d / 3] / (2 * h);
    err = std::max(err, std::abs(fd - Kv[static_cast<Eigen::Index>(d)]));
    scale = std::max(scale, std::abs(fd));
  }
  EXPECT_GT(scale, 0);
  EXPECT_LT(err, 1e-5 * scale);
  std::printf("tangent: max |K v - force difference| / max = %.3g\n", err / scale);
  // Symmetric (the forces derive from an energy).
  const Eigen::SparseMatrix<double> Kt = K.transpose();
  EXPECT_LT((K - Kt).norm(), 1e-10 * K.norm());
}

const std::string kBlock3 =
    "discretization: {spacing: 1.0e-3, horizon_factor: 3.015}\n"
    "blocks:\n  - {name: b, material: m, shape: {box: {min: [0, 0, 0], max: [0.006, 0.005, "
    "0.004]}}}\n"
    "solver: {type: explicit, final_time: 1.0e-6}\n";
const std::string kBlock2 =
    "discretization: {dimension: 2, thickness: 1.0e-3, spacing: 1.0e-3, horizon_factor: 3.015}\n"
    "blocks:\n  - {name: b, material: m, shape: {rectangle: {min: [0, 0], max: [0.008, "
    "0.006]}}}\n"
    "solver: {type: explicit, final_time: 1.0e-6}\n";

TEST(Tangent, PmbMatchesForceDifferences) {
  expect_tangent_matches_forces(kBlock3 + "materials:\n  m: " + kPmb + "\n");
  expect_tangent_matches_forces(kBlock2 + "materials:\n  m: " + kPmb + "\n");
}

TEST(Tangent, LpsMatchesForceDifferences) {
  expect_tangent_matches_forces(kBlock3 + "materials:\n  m: " + kLps + "\n");
  expect_tangent_matches_forces(kBlock2 + "materials:\n  m: " + kLps + "\n");
  expect_tangent_matches_forces(
      kBlock3 +
      "materials:\n  m: {model: lps, density: 8000, bulk_modulus: 1.0e11, shear_modulus: 6.0e10, "
      "influence_function: linear}\n");
}

// newton_krylov's sparser preconditioner matrix (keep_radius): a bond longer than the radius
// couples nothing. For PMB that is the tangent of the same body with those bonds broken, bit for
// bit; for LPS (whose dilatations still count them) no entry joins nodes farther apart than the
// radius and every row still sums to zero, so the rigid translations stay its null space. A
// radius past the horizon is the tangent itself.
Eigen::SparseMatrix<double> tangent_rows(const Model& m, const BondPairs& pairs, double keep) {
  const std::size_t n3 = 3 * m.num_nodes;
  std::vector<std::int64_t> index(n3);
  for (std::size_t d = 0; d < n3; ++d) index[d] = static_cast<std::int64_t>(d);
  std::vector<std::vector<Eigen::Triplet<double>>> rows;
  assemble_tangent_rows(m, pairs, index, index, false, rows, keep);
  std::vector<Eigen::Triplet<double>> all;
  for (const auto& r : rows) all.insert(all.end(), r.begin(), r.end());
  Eigen::SparseMatrix<double> K(static_cast<Eigen::Index>(n3), static_cast<Eigen::Index>(n3));
  K.setFromTriplets(all.begin(), all.end());
  return K;
}

// positions: check that no entry joins nodes farther apart than the radius (not in a periodic
// cell, whose columns are the images' sources across the cell).
void expect_sparser_preconditioner_matrix(const std::string& yaml, bool bond_based,
                                          bool positions = true) {
  auto prob = test::problem_from_yaml(yaml);
  Model& m = prob->model;
  const std::size_t n3 = 3 * m.num_nodes;
  for (std::size_t d = 0; d < n3; ++d) m.u[d] = 2e-5 * std::sin(1.7 * static_cast<double>(d) + 0.3);
  const ForceCall held{false, true};
  prob->compute_forces(held, nullptr);
  // 2 of the larger of the two ends' block spacings.
  auto keep2 = [&](std::size_t i, std::size_t j) {
    const double keep = 2 * std::max(m.blocks[m.block[i]].spacing, m.blocks[m.block[j]].spacing);
    return keep * keep;
  };
  const Eigen::SparseMatrix<double> K = tangent_rows(m, prob->pairs, 0.0);
  const Eigen::SparseMatrix<double> Kf = tangent_rows(m, prob->pairs, 2.0);
  const Eigen::SparseMatrix<double> Kh = tangent_rows(m, prob->pairs, 3.1);  // past delta
  EXPECT_EQ((Kh - K).norm(), 0.0);
  EXPECT_LT(Kf.nonZeros(), K.nonZeros() / 2) << "the radius must leave most entries out";
  double far_entry = 0;
  std::vector<std::uint8_t> coupled(m.num_nodes, 0);  // a row with an off-diagonal block
  for (int k = 0; k < Kf.outerSize(); ++k)
    for (Eigen::SparseMatrix<double>::InnerIterator it(Kf, k); it; ++it) {
      const auto i = static_cast<std::size_t>(it.row() / 3),
                 j = static_cast<std::size_t>(it.col() / 3);
      double r2 = 0;
      for (int c = 0; c < 3; ++c) r2 += std::pow(m.x[3 * j + c] - m.x[3 * i + c], 2);
      if (r2 > keep2(i, j) * (1 + 1e-6)) far_entry = std::max(far_entry, std::abs(it.value()));
      if (i != j) coupled[i] = 1;
    }
  if (positions) {
    EXPECT_EQ(far_entry, 0.0);
  }
  EXPECT_EQ(std::count(coupled.begin(), coupled.end(), 0), 0) << "a node kept no neighbour";
  // Rows sum to zero over each component's columns: K times a rigid translation.
  double largest = 0;
  std::vector<double> row_sum(3 * n3, 0.0);  // [3 row + c]
  for (int k = 0; k < Kf.outerSize(); ++k)
    for (Eigen::SparseMatrix<double>::InnerIterator it(Kf, k); it; ++it) {
      largest = std::max(largest, std::abs(it.value()));
      row_sum[3 * static_cast<std::size_t>(it.row()) + static_cast<std::size_t>(it.col() % 3)] +=
          it.value();
    }
  double worst_sum = 0;
  for (double v : row_sum) worst_sum = std::max(worst_sum, std::abs(v));
  EXPECT_GT(largest, 0);
  EXPECT_LT(worst_sum, 1e-9 * largest);
  if (bond_based) {
    for (std::size_t i = 0; i < m.num_nodes; ++i)
      for (std::uint64_t k = m.families.offset[i]; k < m.families.offset[i + 1]; ++k) {
        const std::size_t j = m.families.neighbor[k];
        double r2 = 0;
        for (int c = 0; c < 3; ++c) r2 += std::pow(m.x[3 * j + c] - m.x[3 * i + c], 2);
        if (r2 > keep2(i, j) * (1 + 1e-9)) m.intact[k] = 0;
      }
    EXPECT_EQ((tangent_rows(m, prob->pairs, 0.0) - Kf).norm(), 0.0);
  }
}

TEST(Tangent, SparserPreconditionerMatrixLeavesTheFarBondsOut) {
  expect_sparser_preconditioner_matrix(kBlock3 + "materials:\n  m: " + kPmb + "\n", true);
  expect_sparser_preconditioner_matrix(kBlock3 + "materials:\n  m: " + kLps + "\n", false);
  // A periodic cell: a bond to an image is measured by the image's own position (its source
  // across the cell is far, the image near).
  const std::string periodic =
      "discretization: {spacing: 1.0e-3, horizon_factor: 3.015, periodic: [x]}\n"
      "blocks:\n  - {name: b, material: m, shape: {box: {min: [0, 0, 0], max: [0.008, 0.005, "
      "0.004]}}}\n"
      "solver: {type: explicit, final_time: 1.0e-6}\n";
  expect_sparser_preconditioner_matrix(periodic + "materials:\n  m: " + kPmb + "\n", true, false);
  // Two blocks of spacings 3 and 1 mm: the radius counts in the larger of a bond's two ends'
  // spacings, so the coarse block keeps its nearest neighbours (in the smallest spacing, 2 mm,
  // it would keep none).
  const std::string two =
      "discretization: {spacing: 1.0e-3, horizon_factor: 3.015}\n"
      "blocks:\n"
      "  - {name: c, material: m, spacing: 3.0e-3, shape: {box: {min: [0, 0, 0], max: [0.012, "
      "0.009, 0.009]}}}\n"
      "  - {name: f, material: m, shape: {box: {min: [0.012, 0, 0], max: [0.018, 0.009, "
      "0.009]}}}\n"
      "solver: {type: explicit, final_time: 1.0e-6}\n";
  expect_sparser_preconditioner_matrix(two + "materials:\n  m: " + kPmb + "\n", true);
}

// The deck's preconditioner_radius reaches the solver's options; its default is 2 spacings,
// raised where the jitter puts nearest neighbours farther than that.
TEST(QuasiStatic, PreconditionerRadiusReachesTheKrylovOptions) {
  auto radius = [](const std::string& disc, const std::string& key) {
    const std::string deck = "discretization: {spacing: 1.0e-3, horizon_factor: 3.015" + disc +
                             "}\n"
                             "blocks:\n  - {name: b, material: m, shape: {box: {min: [0, 0, 0], "
                             "max: [0.006, 0.005, 0.004]}}}\n"
                             "materials:\n  m: " +
                             kPmb +
                             "\nnode_sets: {left: {block: b, box: {min: [0, 0, 0], max: [0.001, "
                             "0.005, 0.004]}}}\n"
                             "boundary_conditions: [{node_set: left, displacement: {x: \"1e-6 * "
                             "t\"}}]\n"
                             "solver: {type: quasi_static, steps: 1, method: newton_krylov" +
                             key + "}\n";
    const config::Config cfg = config::parse_deck(deck, "radius.yaml", ".");
    return quasi_static_options(cfg.solver, 1).krylov.radius_spacings;
  };
  EXPECT_EQ(radius("", ""), 2.0);
  EXPECT_EQ(radius("", ", preconditioner_radius: 3"), 3.0);
  EXPECT_NEAR(radius(", jitter: 0.4", ""), 1 + 2 * std::sqrt(3.0) * 0.4, 1e-12);
}

// A state that is NaN (here the volume of a node next to the fixed end, which makes its
// neighbours' forces and the reactions NaN) shows as a relative residual of NaN and an
// unconverged step, not as "relative residual 0".
TEST(QuasiStatic, NaNStateShowsAsNaN) {
  Built b = build(
      bar_deck(kPmb, "{type: quasi_static, steps: 1, max_iterations: 20}", false, "t", 0.006));
  Model& m = b.prob->model;
  const std::size_t i = test::nearest_node(m, 0.0035, 0.003, 0.003);
  m.volume[i] = std::numeric_limits<double>::quiet_NaN();
  QuasiStaticSolver qs =
      quasi_static_solver(*b.prob, quasi_static_options(b.cfg.solver, b.prob->steps));
  const LoadStepReport rep = qs.initialize(false);
  EXPECT_TRUE(std::isnan(rep.residual)) << rep.residual;
  EXPECT_FALSE(rep.converged);
}
}  // namespace
}  // namespace peridot
