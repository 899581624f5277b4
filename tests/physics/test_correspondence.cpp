// Correspondence solid (material/correspondence.hpp): an affine field gives the exact deformation
// gradient and the classical stress at every node; E and nu measured from the force resultants
// across mid-planes of affinely deformed bars (3D, plane stress, plane strain); a zero-energy
// checkerboard drifts without control and oscillates with it; J2 yields at Y (3D, plane stress,
// plane strain) and flows at Y + H eps_p; the P-wave speed; energy conservation (smooth and random
// initial velocities at the computed stable time step) and the energy balance with plastic work;
// a node that a pre-crack leaves with a singular shape tensor is failed and reported.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <functional>
#include <random>
#include <string>

#include "../support.hpp"
#include "peridot/material/classical.hpp"
#include "peridot/material/correspondence.hpp"
#include "peridot/run/quasi_static_run.hpp"
#include "peridot/solver/explicit.hpp"

using namespace peridot;

namespace {

constexpr double kE = 200e9, kNu = 0.3, kRho = 7800, kY = 400e6;
const double kK = kE / (3 * (1 - 2 * kNu)), kG = kE / (2 * (1 + kNu));
const double kLambda = kK - 2 * kG / 3;

std::string material(const std::string& extra = "") {
  return fmt::format(
      "{{model: correspondence, density: {}, youngs_modulus: {}, poissons_ratio: {}{}}}", kRho, kE,
      kNu, extra);
}

// A box of nx x ny x nz cells of 1 mm (2D: nz = 0, plane stress or strain).
std::string box_deck(int nx, int ny, int nz, const std::string& mat, const std::string& disc = "",
                     const std::string& rest = "solver: {final_time: 1.0e-6}\n") {
  const double dx = 1e-3;
  if (nz == 0)
    return fmt::format(
        "discretization: {{spacing: 1.0e-3, horizon_factor: 3.015, dimension: 2, thickness: "
        "1.0e-3{}}}\n"
        "blocks: [{{name: b, material: m, shape: {{rectangle: {{min: [0, 0], max: [{}, {}]}}}}}}]\n"
        "materials: {{m: {}}}\n{}",
        disc, nx * dx, ny * dx, mat, rest);
  return fmt::format(
      "discretization: {{spacing: 1.0e-3, horizon_factor: 3.015{}}}\n"
      "blocks: [{{name: b, material: m, shape: {{box: {{min: [0, 0, 0], max: [{}, {}, {}]}}}}}}]\n"
      "materials: {{m: {}}}\n{}",
      disc, nx * dx, ny * dx, nz * dx, mat, rest);
}

// u = H (x - c).
void affine(Model& m, const std::array<double, 9>& H, const std::array<double, 3>& c) {
  for (std::size_t n = 0; n < m.num_nodes; ++n)
    for (int r = 0; r < 3; ++r) {
      double s = 0;
      for (int k = 0; k < 3; ++k) s += H[3 * r + k] * (m.x[3 * n + k] - c[k]);
      m.u[3 * n + r] = s;
    }
}

// Resultant internal force on the nodes with x_d > at (minus: what the rest pulls with).
double resultant(const Model& m, int d, double at) {
  double s = 0;
  for (std::size_t i = 0; i < m.num_nodes; ++i)
    if (m.x[3 * i + d] > at) s -= m.f[3 * i + d] * m.volume[i];
  return s;
}

}  // namespace

TEST(Correspondence, LinearFieldGivesExactDeformationGradientAndStress) {
  // A jittered cube with overlap partial volumes (every bond weight differs): F = N K^-1 is
  // exactly I + H at every node, surfaces and corners included, and the stress is the classical
  // stress of F.
  const std::array<double, 9> H = {2e-3, -1e-3, 5e-4, 3e-4, -1.5e-3, 8e-4, -6e-4, 2e-4, 1e-3};
  for (int dim : {3, 2}) {
    for (const char* plane : {"stress", "strain"}) {
      if (dim == 3 && std::string(plane) == "strain") continue;
      const std::string disc = fmt::format(", jitter: 0.2, seed: 3, partial_volume: overlap{}",
                                           dim == 2 ? fmt::format(", plane: {}", plane) : "");
      auto prob = test::problem_from_yaml(box_deck(9, 8, dim == 3 ? 7 : 0, material(), disc));
      Model& m = prob->model;
      std::array<double, 9> h = H;
      if (dim == 2) h = {H[0], H[1], 0, H[3], H[4], 0, 0, 0, 0};
      affine(m, h, {4e-3, 4e-3, 3e-3});
      prob->compute_forces(true, nullptr);
      classical::Mat3 Hm;
      for (int k = 0; k < 9; ++k) Hm.a[k] = h[k];
      classical::Response expect;
      const auto pl = dim == 3                         ? classical::Plane::None
                      : std::string(plane) == "strain" ? classical::Plane::Strain
                                                       : classical::Plane::Stress;
      ASSERT_TRUE(classical::svk({kLambda, kG}, pl, Hm, expect));
      const double* sh = m.state.find("shape_inverse", 0)->read();
      const double* sig = m.state.find("stress", 0)->read();
      double worst_f = 0, worst_s = 0;
      for (std::size_t i = 0; i < m.num_nodes; ++i) {
        for (int c = 0; c < (dim == 3 ? 9 : 8); ++c)
          worst_f = std::max(worst_f, std::abs(sh[19 * i + 9 + c] - Hm.a[c]));
        for (int c = 0; c < 6; ++c)
          worst_s = std::max(worst_s, std::abs(sig[6 * i + c] - expect.sigma.v[c]));
      }
      const double scale = classical::von_mises(expect.sigma);
      std::printf("%dD %s: max |(F - I) - H| = %.2e, max |sigma - sigma(F)| = %.2e of %.3e Pa\n",
                  dim, dim == 2 ? plane : "", worst_f, worst_s, scale);
      EXPECT_LT(worst_f, 1e-10 * 2e-3);  // relative to |H|
      EXPECT_LT(worst_s, 1e-10 * scale);
    }
  }
}

TEST(Correspondence, AffineFieldIsInEquilibriumAtInteriorNodes) {
  // Regular lattice: a node farther than two horizons from every face has neighbours with its own
  // shape tensor, so f = sum q (A_i + A_j) xi = 2 A sum q xi = 0.
  auto prob = test::problem_from_yaml(box_deck(15, 15, 15, material()));
  Model& m = prob->model;
  affine(m, {1e-3, 2e-4, 0, 2e-4, -3e-4, 1e-4, 0, 1e-4, 5e-4}, {7.5e-3, 7.5e-3, 7.5e-3});
  prob->compute_forces(false, nullptr);
  double interior = 0, surface = 0;
  for (std::size_t i = 0; i < m.num_nodes; ++i) {
    bool inside = true;
    for (int d = 0; d < 3; ++d)
      inside = inside && m.x[3 * i + d] > 6.1e-3 && m.x[3 * i + d] < 15e-3 - 6.1e-3;
    const double f = std::hypot(m.f[3 * i], m.f[3 * i + 1], m.f[3 * i + 2]);
    (inside ? interior : surface) = std::max(inside ? interior : surface, f);
  }
  std::printf("affine field: max |f| interior %.2e, surface %.2e N/m^3\n", interior, surface);
  EXPECT_GT(surface, 0.0);
  EXPECT_LT(interior, 1e-10 * surface);
}

TEST(Correspondence, ForceIsTheDerivativeOfTheEnergy) {
  // f_i = -(1/V_i) d(sum_k V_k W_k)/du_i, W the classical energy plus Silling's control energy,
  // by central differences at a random displacement of a jittered block: the model is
  // hyperelastic (linear_elastic, and j2_plastic in its elastic range; 3D and plane stress,
  // where F_zz comes from tau_zz = 0).
  const std::string elastic = material();
  const std::string j2_elastic = material(", classical: {model: j2_plastic, yield_stress: 1e12}");
  for (const auto& [mat, nz] : {std::pair{elastic, 5}, std::pair{j2_elastic, 5},
                                std::pair{elastic, 0}, std::pair{j2_elastic, 0}}) {
    auto prob = test::problem_from_yaml(box_deck(6, 5, nz, mat,
                                                 ", jitter: 0.2, seed: 4, partial_volume: "
                                                 "overlap"));
    Model& m = prob->model;
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> d(-1e-6, 1e-6);
    for (std::size_t k = 0; k < 3 * m.num_nodes; ++k)
      m.u[k] = m.dimension == 2 && k % 3 == 2 ? 0 : d(rng);
    auto energy = [&] {
      prob->compute_forces(true, nullptr);
      double e = 0;
      for (std::size_t i = 0; i < m.num_nodes; ++i) e += m.strain_energy_density[i] * m.volume[i];
      return e;
    };
    energy();
    const std::vector<double> f = m.f;
    double worst = 0, scale = 0;
    for (std::size_t n = 0; n < m.num_nodes; n += 5)
      for (int c = 0; c < m.dimension; ++c) {
        const double h = 1e-9, u0 = m.u[3 * n + c];
        m.u[3 * n + c] = u0 + h;
        const double ep = energy();
        m.u[3 * n + c] = u0 - h;
        const double em = energy();
        m.u[3 * n + c] = u0;
        const double fd = -(ep - em) / (2 * h) / m.volume[n];
        worst = std::max(worst, std::abs(fd - f[3 * n + c]));
        scale = std::max(scale, std::abs(f[3 * n + c]));
      }
    std::printf("%s, %dD: max |f + dE/du / V| = %.2e of max |f| %.3e\n",
                mat == elastic ? "linear_elastic" : "j2_plastic (elastic)", m.dimension,
                worst / scale, scale);
    EXPECT_LT(worst, 1e-7 * scale);
  }
}

namespace {

struct Moduli {
  double E, nu;
};

// E and nu from the force resultants across the mid-planes of a bar under uniaxial strain
// eps along x: sigma_xx = (lambda + 2 mu) eps across x, sigma_yy = lambda eps across y.
Moduli measured_moduli(int dim, const std::string& plane) {
  const int nx = 24, ny = 24, nz = dim == 3 ? 24 : 0;
  const double dx = 1e-3;
  auto prob = test::problem_from_yaml(
      box_deck(nx, ny, nz, material(), dim == 2 ? ", plane: " + plane : ""));
  Model& m = prob->model;
  const double eps = 1e-5;
  affine(m, {eps, 0, 0, 0, 0, 0, 0, 0, 0}, {0, 0, 0});
  prob->compute_forces(false, nullptr);
  const double depth = dim == 3 ? nz * dx : 1e-3;
  const double sxx = resultant(m, 0, nx * dx / 2) / (ny * dx * depth);
  const double syy = resultant(m, 1, ny * dx / 2) / (nx * dx * depth);
  // Isotropic in the plane: sxx = (L + 2M) eps, syy = L eps, with L, M the Lame constants of the
  // model's dimension (plane stress: L = lambda' and the in-plane E, nu are the 3D ones).
  const double M = 0.5 * (sxx - syy) / eps, L = syy / eps;
  if (dim == 3) return {M * (3 * L + 2 * M) / (L + M), L / (2 * (L + M))};
  if (plane == "stress") {
    const double nu = L / (L + 2 * M);
    return {2 * M * (1 + nu), nu};
  }
  const double nu = L / (2 * (L + M));
  return {2 * M * (1 + nu), nu};
}

}  // namespace

TEST(Correspondence, YoungsModulusAndPoissonsRatioFromForceResultants) {
  // Uniaxial strain eps x in a 24-cell bar (cube, square): the resultants of the internal force
  // on the nodes past the mid-planes x = L/2 and y = L/2 are sigma_xx A and sigma_yy A; E and nu
  // follow from the two (the stresses of uniaxial stress are the same constants).
  for (const auto& [dim, plane] :
       {std::pair{3, std::string("")}, std::pair{2, std::string("stress")},
        std::pair{2, std::string("strain")}}) {
    const Moduli mod = measured_moduli(dim, plane);
    std::printf("%dD %s: E/E0 - 1 = %.2e, nu/nu0 - 1 = %.2e\n", dim, plane.c_str(), mod.E / kE - 1,
                mod.nu / kNu - 1);
    EXPECT_NEAR(mod.E / kE, 1.0, 0.02) << dim << "D " << plane;
    EXPECT_NEAR(mod.nu / kNu, 1.0, 0.02) << dim << "D " << plane;
  }
}

TEST(Correspondence, UniaxialStressBarByRelaxation) {
  // A bar 40 x 6 x 6 mm, fixed over x < 3 mm, pulled by a traction of 200 MPa spread as a body
  // force over x > 37 mm, solved quasi-statically (dynamic relaxation, free lateral surfaces):
  // E from the axial strain between x = 14.5 and 25.5 mm, nu from the lateral contraction of the
  // section at x = 20.5 mm.
  const double sigma = 2e8, layer = 3e-3, W = 6e-3;
  const std::string deck = fmt::format(
      "discretization: {{spacing: 1.0e-3, horizon_factor: 3.015}}\n"
      "blocks: [{{name: bar, material: m, shape: {{box: {{min: [0, 0, 0], max: [0.04, {0}, "
      "{0}]}}}}}}]\n"
      "materials: {{m: {1}}}\n"
      "node_sets:\n"
      "  left: {{block: bar, box: {{min: [0, 0, 0], max: [0.003, {0}, {0}]}}}}\n"
      "  right: {{block: bar, box: {{min: [0.037, 0, 0], max: [0.04, {0}, {0}]}}}}\n"
      "boundary_conditions:\n"
      "  - {{node_set: left, displacement: [0, 0, 0]}}\n"
      "  - {{node_set: right, body_force: {{x: \"{2:.17g} * t\"}}}}\n"
      "solver: {{type: quasi_static, steps: 1, method: relaxation, tolerance: 1e-6}}\n",
      W, material(), sigma / layer);
  const config::Config cfg = config::parse_deck(deck, "test.yaml", ".");
  auto prob = build_problem(cfg);
  QuasiStaticSolver qs = quasi_static_solver(*prob, quasi_static_options(cfg.solver, prob->steps));
  ASSERT_TRUE(qs.initialize(false).converged);
  const LoadStepReport rep = qs.step(false);
  ASSERT_TRUE(rep.converged) << rep.message;
  const Model& m = prob->model;
  // Mean u_d over the nodes of the section x = x0 (side: 0 all, +1 top row y > yc, -1 bottom).
  auto mean = [&](double x0, int d, int side) {
    double s = 0;
    int n = 0;
    for (std::size_t i = 0; i < m.num_nodes; ++i) {
      const double y = m.x[3 * i + 1];
      if (std::abs(m.x[3 * i] - x0) > 1e-5) continue;
      if ((side > 0 && y < W - 1e-3) || (side < 0 && y > 1e-3)) continue;
      s += m.u[3 * i + d];
      ++n;
    }
    return s / n;
  };
  const double ex = (mean(0.0255, 0, 0) - mean(0.0145, 0, 0)) / 0.011;
  const double ey = (mean(0.0205, 1, 1) - mean(0.0205, 1, -1)) / (W - 1e-3);
  const double E = sigma / ex, nu = -ey / ex;
  std::printf("bar by relaxation (%ld iterations): E = %.4g GPa (%+.2f%%), nu = %.4f (%+.2f%%)\n",
              rep.iterations, E / 1e9, 100 * (E / kE - 1), nu, 100 * (nu / kNu - 1));
  EXPECT_NEAR(E / kE, 1.0, 0.02);
  EXPECT_NEAR(nu / kNu, 1.0, 0.02);
}

namespace {

// Lattice parity (-1)^(a+b) of a node of a 2D plate of 1 mm cells.
double parity(const Model& m, std::size_t i) {
  const long p = std::lround(m.x[3 * i] / 1e-3 - 0.5) + std::lround(m.x[3 * i + 1] / 1e-3 - 0.5);
  return p % 2 ? -1.0 : 1.0;
}

// A plate of 80 x 80 cells released with the checkerboard velocity v0 (-1)^(a+b) along x. Over
// the central 16 x 16 nodes, which no signal from the edges reaches within the run (P waves
// cross at most 30 cells), the largest checkerboard amplitude |sum (-1)^(a+b) u_x| / n in the
// first and in the second half of the run.
std::pair<double, double> checkerboard_run(const std::string& control, double v0, double dt,
                                           int steps) {
  auto prob = test::problem_from_yaml(
      box_deck(80, 80, 0, material(", zero_energy_control: " + control), ", plane: strain",
               fmt::format("solver: {{time_step: {}, steps: {}}}\n", dt, steps)));
  Model& m = prob->model;
  std::vector<std::size_t> centre;
  for (std::size_t i = 0; i < m.num_nodes; ++i) {
    m.v[3 * i] = v0 * parity(m, i);
    if (std::abs(m.x[3 * i] - 0.04) < 8e-3 && std::abs(m.x[3 * i + 1] - 0.04) < 8e-3)
      centre.push_back(i);
  }
  ExplicitSolver solver = test::explicit_solver(*prob);
  solver.initialize(false);
  double first = 0, second = 0;
  for (int s = 1; s <= steps; ++s) {
    solver.step(false);
    double a = 0;
    for (std::size_t i : centre) a += parity(m, i) * m.u[3 * i];
    a = std::abs(a) / static_cast<double>(centre.size());
    (s <= steps / 2 ? first : second) = std::max(s <= steps / 2 ? first : second, a);
  }
  return {first, second};
}

}  // namespace

TEST(Correspondence, CheckerboardGrowsWithoutControlAndStaysBoundedWithIt) {
  // The checkerboard u_j = a (-1)^(a+b) leaves F = I at every bulk node (the odd bonds cancel
  // in pairs): no force resists it. Released with the checkerboard velocity v0, it drifts as
  // v0 t without control. Silling's control gives it the frequency omega^2 = 2 k Q / rho
  // (Q = sum V over the family; about half of the bonds are odd, each pulling with 4 k a), so its
  // amplitude stays near v0 / omega. Six periods of that oscillation, at the controlled step.
  const double v0 = 0.01;
  auto controlled = test::problem_from_yaml(box_deck(80, 80, 0, material(), ", plane: strain"));
  const double dt = controlled->time_step;
  const auto* mat = dynamic_cast<const CorrespondenceMaterial*>(controlled->materials[0].get());
  ASSERT_NE(mat, nullptr);
  const double Q = M_PI * 3.015e-3 * 3.015e-3 * 1e-3;
  const double omega = std::sqrt(2 * mat->control_stiffness() * Q / kRho);
  const int steps = static_cast<int>(std::ceil(6 * 2 * M_PI / omega / dt));
  const auto [free1, free2] = checkerboard_run("{form: none}", v0, dt, steps);
  const auto [ctl1, ctl2] = checkerboard_run("{form: silling}", v0, dt, steps);
  const auto [pd1, pd2] = checkerboard_run("{form: peridigm, coefficient: 100}", v0, dt, steps);
  const double bound = v0 / omega;
  std::printf(
      "checkerboard over %d steps (6 periods of the control), largest amplitude in the first "
      "and second half: without control %.3g then %.3g m (v0 t = %.3g m at the end); silling "
      "C = 0.5 %.3g then %.3g m (v0/omega = %.3g m); peridigm C_HG = 100/m %.3g then %.3g m\n",
      steps, free1, free2, v0 * steps * dt, ctl1, ctl2, bound, pd1, pd2);
  EXPECT_GT(free2, 1.8 * free1);
  EXPECT_GT(free2, 0.9 * v0 * steps * dt);
  EXPECT_LT(ctl2, 1.1 * ctl1);
  EXPECT_LT(ctl2, 1.5 * bound);
  EXPECT_LT(pd2, 1.1 * pd1);
  EXPECT_LT(pd2, 0.2 * free2);
}

namespace {

// Drives every node along u = diag(strain(k)) (x - c), k = 0, 1, ..., committing each step;
// calls each(k) after each step; returns the first k at which the centre node has plastic strain.
int drive(Problem& prob, int steps, const std::function<std::array<double, 3>(int)>& strain,
          const std::function<void(int)>& each = {}) {
  Model& m = prob.model;
  const StateArray* eq = m.state.find("plastic_strain", 0);
  int onset = -1;
  for (int k = 0; k <= steps; ++k) {
    const auto e = strain(k);
    affine(m, {e[0], 0, 0, 0, e[1], 0, 0, 0, e[2]}, {0, 0, 0});
    prob.compute_forces(true, nullptr);
    m.state.commit();
    if (onset < 0 && eq->read()[0] > 0) onset = k;
    if (each) each(k);
  }
  return onset;
}

std::string j2(double H = 0) {
  return material(fmt::format(
      ", classical: {{model: j2_plastic, yield_stress: {}, hardening_modulus: {}}}", kY, H));
}

}  // namespace

TEST(Correspondence, J2YieldsAtYUnderUniaxialStress) {
  // 3D, plane stress and plane strain: the lateral strains of uniaxial stress sigma (3D and plane
  // stress -nu eps, plane strain -nu/(1 - nu) eps with eps = (1 - nu^2) sigma/E). In plane
  // strain the out-of-plane stress nu sigma lowers the von Mises stress to
  // sigma sqrt(1 - nu + nu^2): yield at sigma = Y / sqrt(1 - nu + nu^2).
  for (int variant = 0; variant < 3; ++variant) {
    const int dim = variant == 0 ? 3 : 2;
    const bool ps = variant == 1;
    auto prob = test::problem_from_yaml(
        box_deck(6, 6, dim == 3 ? 6 : 0, j2(),
                 dim == 2 ? (ps ? ", plane: stress" : ", plane: strain") : ""));
    const double per_sigma = variant == 2 ? (1 - kNu * kNu) / kE : 1 / kE;
    const double lat = variant == 2 ? kNu / (1 - kNu) : kNu;
    const double de = kY * per_sigma / 200;
    const int k = drive(*prob, 400, [&](int s) {
      return std::array<double, 3>{s * de, -lat * s * de, dim == 3 ? -lat * s * de : 0.0};
    });
    const double at = variant == 2 ? 1 / std::sqrt(1 - kNu + kNu * kNu) : 1.0;
    const double lo = (k - 1) / 200.0 / at, hi = k / 200.0 / at;
    std::printf("J2 %s: yields between %.4f and %.4f of the expected stress\n",
                variant == 0 ? "3D" : (ps ? "plane stress" : "plane strain"), lo, hi);
    EXPECT_GT(hi, 0.97) << variant;
    EXPECT_LT(lo, 1.03) << variant;
  }
}

TEST(Correspondence, J2FlowsAtYPlusHardeningAndHydrostaticNeverYields) {
  // Uniaxial strain to 10 yield strains: past the onset the von Mises stress is Y + H eps_p (of
  // the Kirchhoff stress: J sigma_vm), the plastic work at least Y eps_p; hydrostatic expansion
  // of 20 yield strains stays elastic.
  const double H = 20e9;
  auto prob = test::problem_from_yaml(box_deck(6, 6, 6, j2(H)));
  Model& m = prob->model;
  const double de = kY / kE / 20;
  double worst = 0;
  drive(
      *prob, 200,
      [&](int s) {
        return std::array<double, 3>{s * de, 0, 0};
      },
      [&](int s) {
        const double eq = m.state.find("plastic_strain", 0)->read()[0];
        const double vm = m.state.find("von_mises_stress", 0)->read()[0];
        // The return keeps the Kirchhoff deviator on the yield surface: J sigma_vm = Y + H eps_p,
        // with J = 1 + eps under uniaxial strain.
        if (eq > 0) worst = std::max(worst, std::abs((1 + s * de) * vm / (kY + H * eq) - 1));
      });
  const double eq = m.state.find("plastic_strain", 0)->read()[0];
  const double wp = m.state.find("plastic_work", 0)->read()[0];
  std::printf(
      "uniaxial strain to %.4f: eps_p = %.4g, plastic work %.4g J/m^3, in flow worst "
      "|J sigma_vm/(Y + H eps_p) - 1| = %.2e\n",
      200 * de, eq, wp, worst);
  EXPECT_GT(eq, 0.0);
  EXPECT_GT(wp, kY * eq * 0.97);
  EXPECT_LT(worst, 1e-10);

  auto hydro = test::problem_from_yaml(box_deck(6, 6, 6, j2()));
  const double s = 20 * kY / kE;
  drive(*hydro, 10, [&](int k) {
    return std::array<double, 3>{k * s / 10, k * s / 10, k * s / 10};
  });
  double most = 0;
  const double* e = hydro->model.state.find("plastic_strain", 0)->read();
  for (std::size_t i = 0; i < hydro->model.num_nodes; ++i) most = std::max(most, e[i]);
  EXPECT_EQ(most, 0.0);
}

namespace {

double ke_centroid(const Model& m, double x_from) {
  double sw = 0, swx = 0;
  for (std::size_t i = 0; i < m.num_nodes; ++i) {
    if (m.x[3 * i] <= x_from) continue;
    const double* v = &m.v[3 * i];
    const double ke = m.density[i] * m.volume[i] * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    sw += ke;
    swx += ke * m.x[3 * i];
  }
  return swx / sw;
}

}  // namespace

TEST(Correspondence, LongitudinalPulseTravelsAtThePWaveSpeed) {
  // A bar 0.4 m x 3 x 3 mm with its lateral displacement held at 0 (uniaxial strain), a Gaussian
  // pulse 20 mm wide (6.6 horizons) released at rest: its kinetic energy centroid moves at
  // sqrt((K + 4G/3)/rho), the continuum value (F is exact for affine fields at every node, so
  // no lattice factor enters). What remains is dispersion: -0.65% with Silling's control, -1.9%
  // without it, -1.2% with Silling's control for a 15 mm pulse, -0.24% for 30 mm.
  const double x0 = 0.4 / 3;
  auto prob = test::problem_from_yaml(
      "discretization: {spacing: 1.0e-3, horizon_factor: 3.015}\n"
      "blocks: [{name: bar, material: m, shape: {box: {min: [0, 0, 0], max: [0.4, 0.003, "
      "0.003]}}}]\n"
      "materials: {m: " +
      material() +
      "}\n"
      "initial_conditions: [{block: bar, displacement: [\"1e-6*exp(-((x-0.4/3)/0.02)^2)\", 0, "
      "0]}]\n"
      "boundary_conditions: [{block: bar, displacement: {y: 0, z: 0}}]\n"
      "solver: {final_time: 1.0}\n");
  Model& m = prob->model;
  const double expected = std::sqrt((kK + 4 * kG / 3) / kRho);
  ExplicitSolver solver = test::explicit_solver(*prob);
  solver.initialize(false);
  auto run_until = [&](double t) {
    while (solver.time() + 0.5 * solver.dt() < t) solver.step(false);
  };
  run_until(0.04 / expected);
  const double c1 = ke_centroid(m, x0), t1 = solver.time();
  run_until(0.2 / expected);
  const double c2 = ke_centroid(m, x0), t2 = solver.time();
  const double speed = (c2 - c1) / (t2 - t1);
  std::printf("P wave: measured %.1f m/s, sqrt((K + 4G/3)/rho) = %.1f m/s: error %+.2f%%\n", speed,
              expected, 100 * (speed / expected - 1));
  EXPECT_NEAR(speed / expected, 1.0, 0.02);
}

namespace {

struct Balance {
  double initial, worst_error;
  double worst_first, worst_second;  // over the first and the second half of the run
};

Balance balance(const std::string& deck, int steps, const std::function<void(Model&)>& init = {}) {
  auto prob = test::problem_from_yaml(deck);
  Model& m = prob->model;
  if (init) init(m);
  ExplicitSolver solver = test::explicit_solver(*prob);
  solver.initialize(true);
  const double e0 = kinetic_energy(m) + strain_energy(m);
  Balance b{e0, 0, 0, 0};
  for (int s = 1; s <= steps; ++s) {
    solver.step(true);
    const double total = kinetic_energy(m) + strain_energy(m) + dissipated_energy(m);
    const double err = std::abs(total - e0 - solver.external_work());
    b.worst_error = std::max(b.worst_error, err);
    (2 * s <= steps ? b.worst_first : b.worst_second) =
        std::max(2 * s <= steps ? b.worst_first : b.worst_second, err);
  }
  std::printf(
      "energy over %d steps of %.3g s: worst |error| %.3e of %.3e J (%.2e; first half %.2e, "
      "second half %.2e)\n",
      steps, solver.dt(), b.worst_error, b.initial, b.worst_error / b.initial,
      b.worst_first / b.initial, b.worst_second / b.initial);
  return b;
}

const char* kSmooth =
    "initial_conditions: [{block: b, velocity: [\"3*sin(pi*x/0.01)\", \"2*cos(pi*x/0.01)\", "
    "\"2*sin(pi*(y-0.004)/0.01)\"]}]\n";

}  // namespace

TEST(Correspondence, EnergyIsConservedWithoutFailure) {
  // A jittered free block with smooth stretching, bending and twisting velocities, at the
  // computed stable time step x 0.8: kinetic + strain energy (classical + control) stays put.
  const std::string disc = ", jitter: 0.1, seed: 2";
  auto probe = test::problem_from_yaml(box_deck(10, 8, 6, material(), disc));
  const Balance smooth =
      balance(box_deck(10, 8, 6, material(), disc,
                       std::string(kSmooth) + fmt::format("solver: {{time_step: {}, steps: 1}}\n",
                                                          probe->time_step / 4)),
              400);
  EXPECT_LT(smooth.worst_error, 1e-3 * smooth.initial);
  // Random velocities excite every mode, the highest ones included, at the default time step:
  // the error is Verlet's (its shadow energy differs by tens of percent for modes near the
  // limit) but it does not grow: the stable time step holds (twice that step diverges).
  const Balance noisy = balance(box_deck(8, 8, 8, material(), disc, "solver: {final_time: 1.0}\n"),
                                1000, [](Model& m) {
                                  std::mt19937_64 rng(5);
                                  std::uniform_real_distribution<double> d(-1.0, 1.0);
                                  for (std::size_t k = 0; k < 3 * m.num_nodes; ++k) m.v[k] = d(rng);
                                });
  EXPECT_LT(noisy.worst_error, 0.3 * noisy.initial);
  EXPECT_LT(noisy.worst_second, 1.2 * noisy.worst_first);
}

TEST(Correspondence, EnergyBalanceClosesWithPlasticWork) {
  // A sudden shear of 1e4/s on a free J2 block (H = 5 GPa) at half the default time step: plastic
  // flow (eps_p to 0.7%) takes about a third of the energy; kinetic + elastic + plastic work
  // stays at the initial energy (the error is second order in the time step: 7e-3 at the
  // default step, 1.7e-3 at half of it).
  const std::string v =
      "initial_conditions: [{block: b, velocity: [\"40*(y-0.004)/0.004\", 0, 0]}]\n";
  auto probe =
      test::problem_from_yaml(box_deck(8, 8, 8, j2(5e9), "", v + "solver: {final_time: 1}\n"));
  const Balance b = balance(
      box_deck(8, 8, 8, j2(5e9), "",
               v + fmt::format("solver: {{time_step: {}, steps: 1}}\n", probe->time_step / 2)),
      1200, [](Model&) {});
  EXPECT_LT(b.worst_error, 5e-3 * b.initial);
}

TEST(Correspondence, EnergyBalanceClosesThroughBondBreaking) {
  // A jittered plate 30 x 15 x 6 spacings expanding at 3e3/s breaks most of its bonds within 40
  // steps: kinetic + strain + dissipated stays at the initial energy. Two things make it close:
  // - A node that its neighbours' failures leave with a few bonds has a near-singular K (3 to 7
  //   bonds, its stable time step 10 to 100 times below the run's): velocity Verlet's solution
  //   grows without bound at it within a step or two, and its breaking charges that energy to
  //   `dissipated`. Such a node is failed (node_failure 4), and it carries no classical stress in
  //   the evaluation that leaves it so (nor one past the damage limit). Before: the error was
  //   2.9e8 J of 8.9 J, and no node had reason 4.
  // - The charge is W with the bonds less W without them, less half the work that the change of
  //   the node's forces does over the step's increments. Without that term the error is 1.3e-1
  //   (the stretch grows by a third of s0 per step here); with it 5.7e-3.
  const std::string rest =
      "initial_conditions: [{block: b, velocity: [\"3e3*(x-0.015)\", \"3e3*(y-0.0075)\", 0]}]\n"
      "solver: {final_time: 1.0}\n";
  const std::string mat = material(", failure: {critical_stretch: 1.5e-3}");
  auto prob = test::problem_from_yaml(box_deck(30, 15, 6, mat, ", jitter: 0.05, seed: 1", rest));
  Model& m = prob->model;
  ExplicitSolver solver = test::explicit_solver(*prob);
  solver.initialize(true);
  const double e0 = kinetic_energy(m) + strain_energy(m);
  double worst = 0;
  for (int s = 1; s <= 60; ++s) {
    solver.step(true);
    const double total = kinetic_energy(m) + strain_energy(m) + dissipated_energy(m);
    worst = std::max(worst, std::abs(total - e0 - solver.external_work()));
  }
  const double* fail = m.state.find("node_failure", 0)->read();
  std::size_t unstable = 0, failed = 0;
  for (std::size_t i = 0; i < m.num_nodes; ++i) {
    failed += fail[i] != 0;
    unstable += fail[i] == 4;
  }
  const std::size_t broken = count_broken(m);
  std::printf(
      "energy through breaking: worst |error| %.3e of %.3e J (%.2e); %zu of %zu bonds broken, "
      "%zu of %zu nodes failed (%zu with an unstable family); dissipated %.3e J\n",
      worst, e0, worst / e0, broken, m.num_bonds(), failed, m.num_nodes, unstable,
      dissipated_energy(m));
  EXPECT_GT(broken, m.num_bonds() / 2);
  EXPECT_GT(unstable, 0u);
  EXPECT_GT(dissipated_energy(m), 0.5 * e0);
  EXPECT_LT(worst, 1.5e-2 * e0);
}

TEST(Correspondence, PreCrackedFamiliesAreNotFailedAsUnstable) {
  // node_failure 4 tests a family that has lost bonds against the run's time step, and setup's
  // time step is taken over whole families: pre-cracks that cut families (one through the
  // middle, one leaving a slab of two rows under a face) in a jittered body that breaks nothing
  // must fail no node there, at the default safety factor.
  const std::string rest =
      "precracks:\n"
      "  - rectangle: {corner: [0.015, -0.001, -0.001], edge1: [0, 0.011, 0], edge2: [0, 0, "
      "0.008]}\n"
      "  - rectangle: {corner: [-0.001, 0.002, -0.001], edge1: [0.04, 0, 0], edge2: [0, 0, "
      "0.008]}\n"
      "initial_conditions: [{block: b, velocity: [\"20*(x-0.015)/0.015\", 0, 0]}]\n"
      "solver: {final_time: 1.0}\n";
  auto prob =
      test::problem_from_yaml(box_deck(30, 20, 6, material(), ", jitter: 0.05, seed: 3", rest));
  Model& m = prob->model;
  ExplicitSolver solver = test::explicit_solver(*prob);
  solver.initialize(true);
  for (int s = 0; s < 40; ++s) solver.step(true);
  const double* fail = m.state.find("node_failure", 0)->read();
  std::size_t failed = 0;
  for (std::size_t i = 0; i < m.num_nodes; ++i) failed += fail[i] != 0;
  EXPECT_GT(count_broken(m), 0u);  // the pre-cracks
  EXPECT_EQ(failed, 0u);
}

TEST(Correspondence, NodeWithSingularShapeTensorIsFailedAndReported) {
  // A pre-crack at x = 1 mm cuts the layer of nodes at x = 0.5 mm off the block: their bonds lie
  // in one plane, K is singular, and at the first evaluation every bond of theirs breaks (both
  // ends), they are marked node_failure = 1, and nothing is NaN.
  const std::string rest =
      "precracks: [{rectangle: {corner: [1.0e-3, -1, -1], edge1: [0, 3, 0], edge2: [0, 0, 3]}}]\n"
      "initial_conditions: [{block: b, velocity: [\"100*x\", 0, 0]}]\n"
      "solver: {final_time: 1.0}\n";
  auto prob = test::problem_from_yaml(box_deck(8, 6, 6, material(), "", rest));
  Model& m = prob->model;
  ExplicitSolver solver = test::explicit_solver(*prob);
  solver.initialize(true);
  for (int s = 0; s < 5; ++s) solver.step(true);
  const double* fail = m.state.find("node_failure", 0)->read();
  std::size_t failed = 0, wrong = 0;
  for (std::size_t i = 0; i < m.num_nodes; ++i) {
    const bool layer = m.x[3 * i] < 1e-3;
    failed += fail[i] != 0;
    if (layer != (fail[i] == 1)) ++wrong;
    if (layer) {
      for (auto k = m.families.offset[i]; k < m.families.offset[i + 1]; ++k) {
        EXPECT_EQ(m.intact[k], kBondBroken);
      }
    }
    for (int d = 0; d < 3; ++d) ASSERT_TRUE(std::isfinite(m.f[3 * i + d]));
    ASSERT_TRUE(std::isfinite(m.strain_energy_density[i]));
  }
  std::printf("failed nodes: %zu (the cut-off layer: 36)\n", failed);
  EXPECT_EQ(failed, 36u);
  EXPECT_EQ(wrong, 0u);
  // Both ends of every bond agree.
  for (std::size_t i = 0; i < m.num_nodes; ++i)
    for (auto k = m.families.offset[i]; k < m.families.offset[i + 1]; ++k) {
      const std::size_t j = m.families.neighbor[k];
      EXPECT_EQ(m.intact[k] != 0, m.intact[test::reverse_bond(m, i, j)] != 0);
    }
}
