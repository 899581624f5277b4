// Pressure loads on lattice surface facets (loading/surface.hpp, loading/loads.hpp) and the
// Friedlander function: the resultant on a flat face is p A into the body, a uniform pressure on
// a closed body has no resultant, a free body gains the momentum A times the integral of p, and
// a clamped plate bends as plate theory says.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "../support.hpp"
#include "peridot/loading/expression.hpp"
#include "peridot/loading/surface.hpp"
#include "peridot/parallel/reduce.hpp"
#include "peridot/run/quasi_static_run.hpp"

using namespace peridot;

namespace {

const std::string kSteel = "{model: pmb, density: 8000, youngs_modulus: 200.0e9}";

// A 10 x 8 x 6 mm box of 1 mm cells (2D: 10 x 8 mm, 1 mm thick), with a node set `top` (the
// layer z > 5 mm; 2D: y > 7 mm) and the given extra discretization keys and conditions.
std::string box_deck(const std::string& conditions, const std::string& disc = "",
                     int dimension = 3) {
  if (dimension == 2)
    return fmt::format(
        "discretization: {{spacing: 1.0e-3, dimension: 2, thickness: 1.0e-3{}}}\n"
        "blocks: [{{name: b, material: m, shape: {{rectangle: {{min: [0, 0], max: [0.01, "
        "0.008]}}}}}}]\n"
        "materials: {{m: {}}}\n"
        "node_sets: {{top: {{rectangle: {{min: [0, 0.007], max: [0.01, 0.008]}}}}}}\n"
        "boundary_conditions:\n{}"
        "solver: {{time_step: 1.0e-8, steps: 10}}\n",
        disc, kSteel, conditions);
  return fmt::format(
      "discretization: {{spacing: 1.0e-3{}}}\n"
      "blocks: [{{name: b, material: m, shape: {{box: {{min: [0, 0, 0], max: [0.01, 0.008, "
      "0.006]}}}}}}]\n"
      "materials: {{m: {}}}\n"
      "node_sets: {{top: {{box: {{min: [0, 0, 0.005], max: [0.01, 0.008, 0.006]}}}}}}\n"
      "boundary_conditions:\n{}"
      "solver: {{time_step: 1.0e-8, steps: 10}}\n",
      disc, kSteel, conditions);
}

// The resultant sum_i b_i V_i of the body forces at time t (deterministic sums).
Vec3 resultant(const Problem& prob, double t) {
  const Model& m = prob.model;
  std::vector<double> b;
  prob.loads.body_force(m, t, b);
  Vec3 f;
  for (int c = 0; c < 3; ++c)
    f[c] =
        deterministic_sum(m.num_nodes, [&](std::size_t i) { return b[3 * i + c] * m.volume[i]; });
  return f;
}

TEST(Pressure, FlatFaceCarriesPTimesAreaIntoTheBody) {
  const double p = 2.5e6, area = 0.01 * 0.008;
  for (const std::string disc : {"", ", jitter: 0.2"}) {
    auto prob = test::problem_from_yaml(
        box_deck(fmt::format("  - {{node_set: top, pressure: {}, facing: [0, 0, 1]}}\n", p), disc));
    const Vec3 f = resultant(*prob, 0.0);
    EXPECT_NEAR(f.z, -p * area, 1e-14 * p * area) << disc;
    EXPECT_EQ(f.x, 0.0);
    EXPECT_EQ(f.y, 0.0);
    // Without facing the layer's edge nodes also push on the sides: those cancel, the top
    // still carries p A.
    prob = test::problem_from_yaml(
        box_deck(fmt::format("  - {{node_set: top, pressure: {}}}\n", p), disc));
    const Vec3 g = resultant(*prob, 0.0);
    EXPECT_NEAR(g.z, -p * area, 1e-14 * p * area) << disc;
    EXPECT_NEAR(g.x, 0.0, 1e-14 * p * area);
    EXPECT_NEAR(g.y, 0.0, 1e-14 * p * area);
  }
  // 2D: the facet area is spacing x thickness; the top edge is 10 mm long, 1 mm thick.
  auto prob = test::problem_from_yaml(
      box_deck(fmt::format("  - {{node_set: top, pressure: {}, facing: [0, 1]}}\n", p), "", 2));
  const Vec3 f = resultant(*prob, 0.0);
  EXPECT_NEAR(f.y, -p * 0.01 * 0.001, 1e-14 * p * 0.01 * 0.001);
  EXPECT_EQ(f.x, 0.0);
}

TEST(Pressure, FacetsOfAColumnAndOfAThinSheet) {
  // Two nodes side by side in x: the first has every facet but +x, the second every one but -x.
  const std::vector<Vec3> x = {{0, 0, 0}, {1, 0, 0}};
  const std::vector<double> dx = {1, 1};
  const auto bits = exposed_facets(x, dx, 3);
  EXPECT_EQ(bits[0], 0x3f & ~facet_bit(0, 1));
  EXPECT_EQ(bits[1], 0x3f & ~facet_bit(0, -1));
  // A node of a finer lattice in the neighbouring cell covers the facet.
  const std::vector<Vec3> y = {{0, 0, 0}, {0.75, 0.25, -0.25}};
  const std::vector<double> dy = {1, 0.5};
  EXPECT_EQ(exposed_facets(y, dy, 3)[0], 0x3f & ~facet_bit(0, 1));
  // 2D: only x and y facets.
  EXPECT_EQ(exposed_facets(x, dx, 2)[0], facet_bit(0, -1) | facet_bit(1, 1) | facet_bit(1, -1));
}

TEST(Pressure, UniformPressureOnAClosedBodyHasNoResultant) {
  // A sphere's staircase surface, and a box with a spatially uniform but time-varying pressure.
  const double p = 1.0e7;
  const std::string sphere =
      "discretization: {spacing: 1.0e-3}\n"
      "blocks: [{name: s, material: m, shape: {sphere: {center: [0, 0, 0], radius: 0.0061}}}]\n"
      "materials: {m: " +
      kSteel +
      "}\n"
      "boundary_conditions: [{block: s, pressure: 1.0e7}]\n"
      "solver: {time_step: 1.0e-8, steps: 10}\n";
  auto prob = test::problem_from_yaml(sphere);
  const Vec3 f = resultant(*prob, 0.0);
  // The facets' total area is about 4 pi r^2 x 1.5 (a staircase); |F| against p times it.
  const double scale = p * 4 * std::numbers::pi * 0.0061 * 0.0061 * 1.5;
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(f[c], 0.0, 1e-14 * scale) << c;
  EXPECT_GT(prob->loads.pressures.front().nodes.size(), 100u);
  prob = test::problem_from_yaml(box_deck("  - {block: b, pressure: \"1e7 * sin(1e6 * t)\"}\n"));
  const Vec3 g = resultant(*prob, 1.0e-6);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(g[c], 0.0, 1e-14 * 1e7 * 4.4e-4) << c;
  // Every surface node of the box takes part (the 10 x 8 x 6 box has 480 - 8 x 6 x 4 = 288).
  EXPECT_EQ(prob->loads.pressures.front().nodes.size(), 288u);
}

// Integral of the Friedlander curve from 0 to t (t >= 0): p_s t_d int_0^u (1 - s) e^(-b s) ds.
double friedlander_integral(double t, double ps, double td, double b) {
  const double u = t / td, e = std::exp(-b * u);
  return ps * td * ((1 - e) / b - (1 - e * (1 + b * u)) / (b * b));
}

TEST(Pressure, FriedlanderValuesAndPositiveImpulse) {
  const Expression f("friedlander(t, 2e5, 1e-3, 1.5)");
  EXPECT_EQ(f(0, 0, 0, -1e-9), 0.0);
  EXPECT_EQ(f(0, 0, 0, 0), 2e5);
  EXPECT_DOUBLE_EQ(f(0, 0, 0, 2.5e-4), 2e5 * 0.75 * std::exp(-1.5 * 0.25));
  EXPECT_EQ(f(0, 0, 0, 1e-3), 0.0);
  EXPECT_LT(f(0, 0, 0, 2e-3), 0.0);  // the negative phase
  EXPECT_DOUBLE_EQ(f(0, 0, 0, 2e-3), 2e5 * -1.0 * std::exp(-3.0));
  // Arrival at t_a by shifting t.
  const Expression g("friedlander(t - 1e-4, 2e5, 1e-3, 1.5)");
  EXPECT_EQ(g(0, 0, 0, 5e-5), 0.0);
  EXPECT_EQ(g(0, 0, 0, 1e-4), 2e5);
  // Positive-phase impulse by Simpson's rule against p_s t_d [1/b - (1 - e^-b)/b^2].
  for (double b : {0.5, 1.0, 3.0}) {
    const Expression h(fmt::format("friedlander(t, 2e5, 1e-3, {})", b));
    const int n = 2000;
    const double dt = 1e-3 / n;
    double s = h(0, 0, 0, 0) + h(0, 0, 0, 1e-3);
    for (int k = 1; k < n; ++k) s += (k % 2 ? 4 : 2) * h(0, 0, 0, k * dt);
    s *= dt / 3;
    const double impulse = 2e5 * 1e-3 * (1 / b - (1 - std::exp(-b)) / (b * b));
    EXPECT_NEAR(s, impulse, 1e-12 * impulse) << b;
    EXPECT_NEAR(friedlander_integral(1e-3, 2e5, 1e-3, b), impulse, 1e-14 * impulse);
  }
  EXPECT_NEAR(friedlander_integral(1e-3, 1, 1e-3, 1.0) / 1e-3, 0.3679, 1e-4);  // b = 1
  // t_d <= 0 is not a curve: NaN, which a condition refuses as a non-finite value.
  EXPECT_TRUE(std::isnan(Expression("friedlander(t, 1, 0, 1)")(0, 0, 0, 1)));
  // Wrong arity does not parse.
  EXPECT_THROW(Expression("friedlander(t, 1, 2)"), std::invalid_argument);
  EXPECT_THROW(Expression("friedlander(t, 1, 2, 3, 4)"), std::invalid_argument);
}

// A free box with a Friedlander pulse on its top face: velocity Verlet gives
//   P(n+1) = P(n) + dt/2 (F(n) + F(n+1)),  F(n) = sum_i V_i f_i(t_n) = -p(t_n) A e_z
// (the internal forces sum to zero to round-off), so P(t_n) is A times the trapezoidal rule of p
// over the steps, to round-off. Against the exact integral the trapezoidal rule errs by up to
// p_s dt / 2 at the pulse's jump at t_a, and by O(dt^2) elsewhere.
TEST(Pressure, FreeBodyGainsMomentumAreaTimesImpulse) {
  const double ps = 1.0e6, td = 2.0e-6, b = 0.5, area = 0.01 * 0.008;
  const std::string load = fmt::format("friedlander(t - 2e-7, {}, {}, {})", ps, td, b);
  std::string deck =
      box_deck("  - {node_set: top, pressure: \"" + load + "\", facing: [0, 0, 1]}\n");
  deck.replace(deck.find("time_step: 1.0e-8"), 17, "time_step: 5.0e-8");
  auto prob = test::problem_from_yaml(deck);
  Model& m = prob->model;
  ExplicitSolver solver = test::explicit_solver(*prob);
  solver.initialize(false);
  const Expression p(load);
  auto momentum = [&](int c) {
    return deterministic_sum(
        m.num_nodes, [&](std::size_t i) { return m.density[i] * m.volume[i] * m.v[3 * i + c]; });
  };
  double trapezoid = 0, worst = 0, t = 0, positive = 0;
  const double dt = solver.dt();
  ASSERT_EQ(dt, 5.0e-8);
  while (solver.time() < 6 * td) {
    solver.step(true);
    const double t1 = solver.time();
    trapezoid += 0.5 * (t1 - t) * (p(0, 0, 0, t) + p(0, 0, 0, t1));
    t = t1;
    worst = std::max(worst, std::abs(momentum(2) + area * trapezoid));
    if (positive == 0 && t1 >= 2e-7 + td) positive = -momentum(2);
    EXPECT_NEAR(momentum(0), 0.0, 1e-12 * area * ps * td);
    EXPECT_NEAR(momentum(1), 0.0, 1e-12 * area * ps * td);
  }
  const double exact = area * friedlander_integral(t - 2e-7, ps, td, b);
  std::printf(
      "momentum - A x trapezoid: at most %.3g of A p_s t_d; positive phase %.6g against "
      "%.6g; end %.6g against %.6g (dt/t_d = %.3g)\n",
      worst / (area * ps * td), positive, area * ps * td * (1 / b - (1 - std::exp(-b)) / (b * b)),
      -momentum(2), exact, dt / td);
  EXPECT_LT(worst, 1e-11 * area * ps * td);
  EXPECT_NEAR(-momentum(2), exact, area * ps * dt);
  // At the end of the positive phase: the positive-phase impulse.
  EXPECT_NEAR(positive, area * ps * td * (1 / b - (1 - std::exp(-b)) / (b * b)),
              area * ps * 2 * dt);
  // The pressure's work is counted as external work: kinetic + strain energy equal it.
  const double w = solver.external_work();
  EXPECT_GT(w, 0.0);
  EXPECT_NEAR(kinetic_energy(m) + strain_energy(m), w, 2e-3 * w);
}

}  // namespace

namespace {

constexpr double kE = 200.0e9, kNu = 0.25;  // PMB in 3D: nu = 1/4

// A clamped body under a pressure p t on its top face (t the load parameter, 2 load steps),
// solved quasi-statically by Newton; returns the mean z displacement of the set `centre` at
// t = 1/2 and t = 1, and checks that the clamps carry the whole load.
struct Bent {
  double half = 0, full = 0;
};
Bent bend(const std::string& geometry, double p, double loaded_area) {
  const std::string deck = geometry + fmt::format(
                                          "  - {{node_set: top, pressure: \"{:.17g} * t\", "
                                          "facing: [0, 0, 1]}}\n"
                                          "solver: {{type: quasi_static, steps: 2, method: "
                                          "newton, tolerance: 1.0e-8}}\n",
                                          p);
  const config::Config cfg = config::parse_deck(deck, "test.yaml", ".");
  auto prob = build_problem(cfg);
  QuasiStaticSolver qs = quasi_static_solver(*prob, quasi_static_options(cfg.solver, 2));
  EXPECT_TRUE(qs.initialize(false).converged);
  const NodeSetData* centre = nullptr;
  for (const auto& ns : prob->node_sets)
    if (ns.name == "centre") centre = &ns;
  auto mean_w = [&] {
    double s = 0;
    for (std::uint32_t i : centre->nodes) s += prob->model.u[3 * i + 2];
    return s / static_cast<double>(centre->nodes.size());
  };
  Bent out;
  for (int k = 0; k < 2; ++k) {
    const LoadStepReport rep = qs.step(false);
    EXPECT_TRUE(rep.converged) << rep.message;
    (k == 0 ? out.half : out.full) = -mean_w();
  }
  // The reactions balance the pressure's resultant p A.
  double rz = 0;
  for (std::size_t k = 0; k < prob->loads.dofs.size(); ++k)
    if (prob->loads.dofs[k].component == 2) rz += qs.reaction()[k];
  EXPECT_NEAR(rz, p * loaded_area, 1e-6 * p * loaded_area);
  return out;
}

// A beam of 80 x 4 x 4 cells clamped over 3 cells at each end, a uniform pressure on its top
// face: Timoshenko's clamped-clamped beam, w0 = q L^4 / (384 E I) + q L^2 / (8 kappa G A),
// kappa = 5/6 (the shear term is 3% here). A narrow plate strip; delta = 2 dx.
TEST(Pressure, ClampedBeamUnderPressureBendsAsTimoshenkoSays) {
  const double dx = 1e-3, L = 0.08, h = 0.004, b = 0.004, c = 3 * dx;
  const double I = b * h * h * h / 12, G = kE / (2 * (1 + kNu));
  const double p = 4.0e4, q = p * b;
  const double w_euler = q * L * L * L * L / (384 * kE * I);
  const double w_theory = w_euler + q * L * L / (8 * (5.0 / 6.0) * G * b * h);
  const std::string geometry = fmt::format(
      "discretization: {{spacing: {0}, horizon_factor: 2.015, surface_correction: true}}\n"
      "blocks: [{{name: beam, material: m, shape: {{box: {{min: [{1}, 0, 0], max: [{2}, {3}, "
      "{4}]}}}}}}]\n"
      "materials: {{m: {{model: pmb, density: 8000, youngs_modulus: {5}}}}}\n"
      "node_sets:\n"
      "  left: {{box: {{min: [{1}, 0, 0], max: [0, {3}, {4}]}}}}\n"
      "  right: {{box: {{min: [{6}, 0, 0], max: [{2}, {3}, {4}]}}}}\n"
      "  top: {{box: {{min: [0, 0, {7}], max: [{6}, {3}, {4}]}}}}\n"
      "  centre: {{box: {{min: [{8}, 0, 0], max: [{9}, {3}, {4}]}}}}\n"
      "boundary_conditions:\n"
      "  - {{node_set: left, displacement: [0, 0, 0]}}\n"
      "  - {{node_set: right, displacement: [0, 0, 0]}}\n",
      dx, -c, L + c, b, h, kE, L, h - dx, L / 2 - dx, L / 2 + dx);
  const Bent w = bend(geometry, p, L * b);
  std::printf(
      "clamped beam: w0 / Timoshenko = %.4f (/ Euler-Bernoulli %.4f); w(t/2) / w(t) = %.6f\n",
      w.full / w_theory, w.full / w_euler, w.half / w.full);
  EXPECT_NEAR(w.full / w_theory, 1.0, 0.05);
  EXPECT_NEAR(w.half / w.full, 0.5, 1e-3);  // small deflection: linear in p
}

// A square plate, span a = 40 cells, h = 4 cells (a/h = 10), clamped by a frame of 2 cells,
// uniform pressure on the top: thin-plate theory gives w0 = 0.00126 p a^4 / D,
// D = E h^3 / (12 (1 - nu^2)). At a/h = 10 transverse shear adds about 18% (Mindlin plate, Reddy
// 2006, clamped square plate 1.499 against 1.265 for nu = 0.3), and a peridynamic plate of few
// layers is softer still: w0 / w_thin = 1.33 here, 1.25 with 6 layers (examples/clamped-plate,
// too slow for a unit test; docs/validation.md). The test checks the band between the two.
TEST(Pressure, ClampedSquarePlateUnderPressureBendsNearPlateTheory) {
  const double dx = 1e-3, a = 0.04, h = 0.004, c = 2 * dx;
  const double D = kE * h * h * h / (12 * (1 - kNu * kNu));
  const double p = 1.0e-3 * h * D / (0.00126 * a * a * a * a);  // w_thin = h / 1000
  const double w_thin = 0.00126 * p * a * a * a * a / D;
  const std::string geometry = fmt::format(
      "discretization: {{spacing: {0}, horizon_factor: 1.515, surface_correction: true}}\n"
      "blocks: [{{name: plate, material: m, shape: {{box: {{min: [{1}, {1}, 0], max: [{2}, {2}, "
      "{3}]}}}}}}]\n"
      "materials: {{m: {{model: pmb, density: 8000, youngs_modulus: {4}}}}}\n"
      "node_sets:\n"
      "  frame: {{difference: [{{box: {{min: [{1}, {1}, 0], max: [{2}, {2}, {3}]}}}}, {{box: "
      "{{min: [0, 0, 0], max: [{5}, {5}, {3}]}}}}]}}\n"
      "  top: {{box: {{min: [0, 0, {6}], max: [{5}, {5}, {3}]}}}}\n"
      "  centre: {{box: {{min: [{7}, {7}, 0], max: [{8}, {8}, {3}]}}}}\n"
      "boundary_conditions:\n"
      "  - {{node_set: frame, displacement: [0, 0, 0]}}\n",
      dx, -c, a + c, h, kE, a, h - dx, a / 2 - dx, a / 2 + dx);
  const Bent w = bend(geometry, p, a * a);
  std::printf("clamped square plate: w0 / thin-plate theory = %.4f; w(t/2) / w(t) = %.6f\n",
              w.full / w_thin, w.half / w.full);
  EXPECT_GT(w.full / w_thin, 1.15);
  EXPECT_LT(w.full / w_thin, 1.45);
  EXPECT_NEAR(w.half / w.full, 0.5, 1e-3);
}

}  // namespace
