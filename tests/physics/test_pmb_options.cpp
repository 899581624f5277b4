// The options around the bond models: 2D PMB (plane stress and strain), a manufactured
// quadratic displacement field against linear elasticity (PMB and LPS, 2D), partial volumes,
// the surface correction and the calibration of influence functions.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "../support.hpp"

using namespace peridot;

namespace {

constexpr double kDx = 1e-3, kH = 1e-3, kPi = std::numbers::pi;

// The documented linear partial-volume ramp, in units of dx (h = dx/2): 1 up to factor - 1/2,
// then factor + 1/2 - r; stored as float by the library.
double ramp(double r, double factor, bool partial) {
  if (!partial || r <= factor - 0.5) return 1.0;
  return static_cast<float>(factor + 0.5 - r);
}

// A 2D square plate [-15, 15]^2 spacings, thickness 1 mm.
std::string plate_deck(const std::string& disc_extra, const std::string& material,
                       const std::string& displacement) {
  return fmt::format(
      "discretization: {{spacing: 1.0e-3, dimension: 2, thickness: 1.0e-3{}}}\n"
      "blocks: [{{name: p, material: m, shape: {{rectangle: {{min: [-0.015, -0.015], max: [0.015, "
      "0.015]}}}}}}]\n"
      "materials: {{m: {{{}}}}}\n"
      "initial_conditions: [{{block: p, displacement: [{}]}}]\n"
      "solver: {{final_time: 1.0e-6}}\n",
      disc_extra, material, displacement);
}

std::string cube_deck(int n, const std::string& disc_extra, const std::string& material,
                      const std::string& displacement) {
  const double L = n * kDx;
  return fmt::format(
      "discretization: {{spacing: 1.0e-3{}}}\n"
      "blocks: [{{name: c, material: m, shape: {{box: {{min: [0, 0, 0], max: [{}, {}, {}]}}}}}}]\n"
      "materials: {{m: {{{}}}}}\n"
      "initial_conditions: [{{block: c, displacement: [{}]}}]\n"
      "solver: {{final_time: 1.0e-6}}\n",
      disc_extra, L, L, L, material, displacement);
}

}  // namespace

TEST(PmbOptions, PlaneStressAndPlaneStrainConstants) {
  const double E = 72e9, G0 = 3.8, factor = 3.015, delta = factor * kDx, s = 1e-4;
  for (const bool strain : {false, true}) {
    const std::string plane = strain ? "strain" : "stress";
    auto prob = test::problem_from_yaml(
        plate_deck(", horizon_factor: 3.015, plane: " + plane,
                   "model: pmb, density: 2440, youngs_modulus: 72e9, failure: {fracture_energy: "
                   "3.8}",
                   "\"1e-4*x\", \"1e-4*y\""));
    const Material& mat = *prob->materials[0];
    // REFERENCE (Silling-Askari, 2D): plane stress c = 9E/(pi h delta^3), s0 = sqrt(4 pi G0 /
    // (9 E delta)); plane strain c = 48E/(5 pi h delta^3), s0 = sqrt(5 pi G0/(12 E delta)).
    const double c = strain ? 48 * E / (5 * kPi * kH * std::pow(delta, 3))
                            : 9 * E / (kPi * kH * std::pow(delta, 3));
    const double s0 = strain ? std::sqrt(5 * kPi * G0 / (12 * E * delta))
                             : std::sqrt(4 * kPi * G0 / (9 * E * delta));
    EXPECT_NEAR(mat.micromodulus(), c, 1e-12 * c) << plane;
    EXPECT_NEAR(mat.critical_stretch(), s0, 1e-12 * s0) << plane;
    // The 2D energy release rate identity G0 = 9 E s0^2 delta/(4 pi) (plane stress).
    if (!strain) {
      EXPECT_NEAR(9 * E * s0 * s0 * delta / (4 * kPi), G0, 1e-12 * G0);
    }

    // Isotropic expansion at a bulk node: W = sum 1/4 c s^2 |xi| V, V = dx^2 h; 1e-10 for the
    // round-off of the stretch.
    prob->compute_forces(true, nullptr);
    const Model& m = prob->model;
    const std::size_t i = test::nearest_node(m, 0, 0, 0);
    const double W = test::lattice_sum2(
        factor, [&](int, int, double r) { return 0.25 * c * s * s * r * kDx * kDx * kDx * kH; });
    const double kappa2 = strain ? 0.8 * E : 0.75 * E;
    std::printf(
        "PMB 2D plane %s: c = %.6e, s0 = %.6e, W = %.6e, lattice / continuum 2 kappa2 s^2 = "
        "%.5f\n",
        plane.c_str(), mat.micromodulus(), mat.critical_stretch(), m.strain_energy_density[i],
        W / (2 * kappa2 * s * s));
    EXPECT_NEAR(m.strain_energy_density[i], W, 1e-10 * W) << plane;
    // The lattice sum differs from the continuum by the discretisation error: +2.5% on the
    // square lattice at delta = 3.015 dx (the same in both planes: c is calibrated to kappa2);
    // tolerance 5%.
    EXPECT_NEAR(W / (2 * kappa2 * s * s), 1.0, 0.05) << plane;
  }
}

TEST(PmbOptions, QuadraticFieldForce) {
  // Manufactured solution (PDMATLAB2D style): u_x = a x^2, u_y = 0 in plane stress. Linear
  // elasticity: f = div sigma = (E/(1 - nu^2)) 2a e_x. At the bulk node near the origin the
  // strain 2 a x is 1e-5 and the force is the lattice sum of the quadratic part of u.
  const double a = 1e-2, E = 72e9;
  struct Config {
    double factor;
    bool partial;
  };
  const Config configs[] = {{3.015, false}, {3.015, true}, {4.015, false}, {4.015, true}};

  // PMB, nu = 1/3: f = (9E/8) 2a. Linearised lattice sum: f_x = a c sum w xi_x^4/|xi|^3 V.
  for (const Config& cf : configs) {
    auto prob = test::problem_from_yaml(
        plate_deck(fmt::format(", horizon_factor: {}, partial_volume: {}", cf.factor,
                               cf.partial ? "linear" : "none"),
                   "model: pmb, density: 2440, youngs_modulus: 72e9", "\"1e-2*x*x\", 0"));
    prob->compute_forces(false, nullptr);
    const Model& m = prob->model;
    const std::size_t i = test::nearest_node(m, 0, 0, 0);
    const double c = prob->materials[0]->micromodulus();
    const double lattice =
        a * c * kDx * kDx * kDx * kH * test::lattice_sum2(cf.factor, [&](int p, int, double r) {
          return ramp(r, cf.factor, cf.partial) * std::pow(p, 4) / (r * r * r);
        });
    const double theory = 9 * E / 8 * 2 * a;
    const double fx = m.f[3 * i], fy = m.f[3 * i + 1];
    std::printf(
        "PMB quadratic field, delta = %.3f dx, partial volume %-6s: f_x = %.6e, lattice %.6e, "
        "linear elasticity %.6e: f_x/theory - 1 = %+.4f; f_y/f_x = %.1e\n",
        cf.factor, cf.partial ? "linear" : "none", fx, lattice, theory, fx / theory - 1, fy / fx);
    // The library against the linearised lattice sum: 1e-3 (the nonlinear terms are a |xi|,
    // 3e-5 relative).
    EXPECT_NEAR(fx, lattice, 1e-3 * std::abs(lattice));
    // f_y vanishes by the mirror symmetry y -> -y of the family (round-off only).
    EXPECT_LT(std::abs(fy), 1e-6 * std::abs(fx));
    // Against linear elasticity. With full cell volumes the lattice error is 3.7% at both
    // horizons: tolerance 5%. The linear partial-volume ramp (only bonds with centres inside
    // the horizon) lowers the sum by 13-14% here: no tolerance against theory is claimed for it,
    // only the lattice-sum match above.
    if (!cf.partial) {
      EXPECT_NEAR(fx / theory, 1.0, 0.05);
    }
  }

  // LPS plane stress, E = 72 GPa, nu = 0.3: f = (E/(1 - nu^2)) 2a = (kappa2 + G) 2a. The
  // dilatation of the quadratic field is exact on the lattice (theta = 2 a x); the deviatoric
  // part carries the lattice error: f_x = (2 kappa2 - 4G) a + 16 G a R, with
  // R = sum w xi_x^4/|xi|^2 V / sum w |xi|^2 V (3/8 in the continuum).
  const double nu = 0.3, G = E / (2 * (1 + nu)), kappa2 = E / (2 * (1 - nu));
  for (const Config& cf : configs) {
    auto prob = test::problem_from_yaml(plate_deck(
        fmt::format(", horizon_factor: {}, partial_volume: {}", cf.factor,
                    cf.partial ? "linear" : "none"),
        "model: lps, density: 2440, youngs_modulus: 72e9, poissons_ratio: 0.3", "\"1e-2*x*x\", 0"));
    prob->compute_forces(false, nullptr);
    const Model& m = prob->model;
    const std::size_t i = test::nearest_node(m, 0, 0, 0);
    const double R =
        test::lattice_sum2(cf.factor,
                           [&](int p, int, double r) {
                             return ramp(r, cf.factor, cf.partial) * std::pow(p, 4) / (r * r);
                           }) /
        test::lattice_sum2(
            cf.factor, [&](int, int, double r) { return ramp(r, cf.factor, cf.partial) * r * r; });
    const double lattice = (2 * kappa2 - 4 * G) * a + 16 * G * a * R;
    const double theory = E / (1 - nu * nu) * 2 * a;
    const double fx = m.f[3 * i], fy = m.f[3 * i + 1];
    std::printf(
        "LPS quadratic field, delta = %.3f dx, partial volume %-6s: f_x = %.6e, lattice %.6e, "
        "linear elasticity %.6e: f_x/theory - 1 = %+.4f; f_y/f_x = %.1e\n",
        cf.factor, cf.partial ? "linear" : "none", fx, lattice, theory, fx / theory - 1, fy / fx);
    EXPECT_NEAR(fx, lattice, 1e-3 * std::abs(lattice));
    EXPECT_LT(std::abs(fy), 1e-6 * std::abs(fx));
    // Measured: full volumes +1.2% (3.015), +1.6% (4.015); linear partial volumes -0.85% and
    // -0.66%. Tolerances: 2.5% with full volumes, 1.5% with partial volumes.
    EXPECT_NEAR(fx / theory, 1.0, cf.partial ? 0.015 : 0.025);
  }
}

// Fraction of a sphere of radius rc (the cell) at distance r inside a sphere of radius R: the
// lens volume over the cell's, written out here from the sphere-sphere intersection formula.
double lens_fraction(double r, double R, double rc) {
  if (r >= R + rc) return 0;
  if (r <= R - rc) return 1;
  const double hR = (rc - R + r) * (rc + R - r) / (2 * r);  // cap heights of the two spheres
  const double hc = (R - rc + r) * (R + rc - r) / (2 * r);
  const double caps = kPi * hR * hR * (3 * R - hR) / 3 + kPi * hc * hc * (3 * rc - hc) / 3;
  return caps / (4 * kPi * rc * rc * rc / 3);
}

TEST(PmbOptions, WeightedVolumeConvergesWithPartialVolumes) {
  const double factors[2] = {3.5, 6.5};
  double err_overlap[2] = {};
  for (int k = 0; k < 2; ++k) {
    const double factor = factors[k], delta = factor * kDx;
    const double continuum = 4 * kPi * std::pow(delta, 5) / 5;
    for (const std::string pv : {"linear", "overlap"}) {
      auto prob = test::problem_from_yaml(cube_deck(
          17, fmt::format(", horizon_factor: {}, partial_volume: {}", factor, pv),
          "model: lps, density: 8000, bulk_modulus: 1.6e11, shear_modulus: 7.9e10", "0, 0, 0"));
      const Model& m = prob->model;
      const std::size_t i = test::nearest_node(m, 8.5e-3, 8.5e-3, 8.5e-3);
      const double rc = std::cbrt(3 / (4 * kPi));  // the cell as a sphere, in spacings
      const double lattice =
          pv == "linear"
              ? test::lattice_sum3(
                    factor, [&](int, int, int, double r) { return ramp(r, factor, true) * r * r; })
              : test::lattice_sum3(factor + rc, [&](int, int, int, double r) {
                  return lens_fraction(r, factor, rc) * r * r;
                });
      const double err = m.weighted_volume[i] / continuum - 1;
      std::printf(
          "LPS weighted volume, partial_volume %s, delta = %.1f dx: m/(4 pi delta^5/5) - 1 "
          "= %+.4f (Peridigm, exact overlap: %s)\n",
          pv.c_str(), factor, err, k == 0 ? "+3.3%" : "+1.0%");
      // The library's m is the lattice sum with the documented weights: 1e-6 (float weights).
      EXPECT_NEAR(m.weighted_volume[i], lattice * std::pow(kDx, 5),
                  1e-6 * lattice * std::pow(kDx, 5))
          << pv;
      if (pv == "overlap") err_overlap[k] = err;
    }
  }
  // Overlap volumes converge toward 4 pi delta^5/5, within 5% at both horizons (measured +4.4%,
  // +1.1%). The linear ramp (PDLAMMPS: neighbours with centres inside the horizon only) is
  // biased low at first order in dx/delta (-13.6%, -6.0%); it is kept for LAMMPS comparisons.
  EXPECT_LT(std::abs(err_overlap[1]), std::abs(err_overlap[0]));
  EXPECT_LT(std::abs(err_overlap[0]), 0.05);
  EXPECT_LT(std::abs(err_overlap[1]), 0.05);
}

TEST(PmbOptions, SurfaceCorrectionRecoversYoungsModulus) {
  // PMB bars 40 x 10 x 10 and 40 x 6 x 6 spacings under the homogeneous uniaxial-stress field
  // u = (e x, -nu e y, -nu e z), nu = 1/4: E_eff = 2 sum W V / (e^2 sum V) against E = 3K/2.
  const double K = 1.6e11, E = 1.5 * K, e = 1e-4, nu = 0.25, delta = 3.015e-3;
  for (const int width : {10, 6}) {
    double error[2] = {};
    for (const bool corrected : {false, true}) {
      auto prob = test::problem_from_yaml(fmt::format(
          "discretization: {{spacing: 1.0e-3, horizon_factor: 3.015, surface_correction: {}}}\n"
          "blocks: [{{name: bar, material: m, shape: {{box: {{min: [0, 0, 0], max: [0.04, {}, "
          "{}]}}}}}}]\n"
          "materials: {{m: {{model: pmb, density: 8000, bulk_modulus: 1.6e11}}}}\n"
          "initial_conditions: [{{block: bar, displacement: [\"1e-4*x\", \"-0.25e-4*y\", "
          "\"-0.25e-4*z\"]}}]\n"
          "solver: {{final_time: 1.0e-6}}\n",
          corrected ? "true" : "false", width * 1e-3, width * 1e-3));
      prob->compute_forces(true, nullptr);
      const Model& m = prob->model;
      const std::size_t n = m.num_nodes;
      double se = 0, vol = 0;
      for (std::size_t i = 0; i < n; ++i) {
        se += m.strain_energy_density[i] * m.volume[i];
        vol += m.volume[i];
      }
      const double E_eff = 2 * se / (e * e * vol);
      error[corrected ? 1 : 0] = E_eff / E - 1;

      // The same energy computed here on the model's families, with the correction of Madenci &
      // Oterkus (2014) written out independently: per direction d the factor g_d(i) = W_bulk /
      // W_i of a unit stretch along d (W_bulk = c/4 (4 pi/5) delta^4/4 in the continuum), per bond
      // G = [sum_d (n_d / mean g_d)^2]^(-1/2).
      const double c = prob->materials[0]->micromodulus();
      const double bulk = 0.25 * c * (4 * kPi / 5) * std::pow(delta, 4) / 4;
      std::vector<double> g(3 * n, 1.0);
      auto xi = [&](std::size_t i, std::size_t j, int d) {
        return m.x[3 * j + d] - m.x[3 * i + d];
      };
      if (corrected)
        for (int d = 0; d < 3; ++d)
          for (std::size_t i = 0; i < n; ++i) {
            double w = 0;
            for (auto k = m.families.offset[i]; k < m.families.offset[i + 1]; ++k) {
              const std::size_t j = m.families.neighbor[k];
              const double r = std::hypot(xi(i, j, 0), xi(i, j, 1), xi(i, j, 2));
              const double s = xi(i, j, d) * xi(i, j, d) / (r * r);
              w += 0.25 * c * s * s * r * m.volume[j];
            }
            g[d * n + i] = bulk / w;
          }
      double se_ref = 0;
      for (std::size_t i = 0; i < n; ++i)
        for (auto k = m.families.offset[i]; k < m.families.offset[i + 1]; ++k) {
          const std::size_t j = m.families.neighbor[k];
          const double a = xi(i, j, 0), b = xi(i, j, 1), cz = xi(i, j, 2);
          const double r = std::hypot(a, b, cz);
          const double s = std::hypot((1 + e) * a, (1 - nu * e) * b, (1 - nu * e) * cz) / r - 1;
          double sum = 0;
          for (int d = 0; d < 3; ++d) {
            const double gbar = 0.5 * (g[d * n + i] + g[d * n + j]);
            sum += xi(i, j, d) * xi(i, j, d) / (r * r) / (gbar * gbar);
          }
          se_ref += 0.25 * c / std::sqrt(sum) * s * s * r * m.volume[j] * m.volume[i];
        }
      std::printf(
          "PMB bar %d x %d spacings, surface correction %s: E_eff/E - 1 = %+.4f "
          "(independent sum %+.4f)\n",
          width, width, corrected ? "on " : "off", E_eff / E - 1,
          2 * se_ref / (e * e * vol) / E - 1);
      EXPECT_EQ(corrected, !m.bond_scale.empty());
      // The library's energy is the independent sum: 1e-6 (the bond factors are stored as float).
      EXPECT_NEAR(se, se_ref, 1e-6 * se_ref) << (corrected ? "corrected" : "uncorrected");
    }
    // The missing bonds at the surfaces soften the bar (measured -14.6% at 10 x 10, -26.4% at
    // 6 x 6 without the correction). With it, the 10 x 10 bar is within 3% (measured -0.4%). The
    // 6 x 6 bar, where every node lies within a horizon of a surface, keeps +3.9%: the correction
    // makes each one-direction stretch exact, but the Poisson-coupled field also weighs
    // sum n_x^2 n_y^2 |xi|, which on this lattice is 0.384 of sum n_x^4 |xi| against 1/3 in the
    // continuum (bulk nodes: -5.3%); there the check is that the error falls at least fivefold.
    if (width == 10) {
      EXPECT_LT(std::abs(error[1]), 0.03);
    }
    EXPECT_LT(5 * std::abs(error[1]), std::abs(error[0])) << width;
  }
}

TEST(PmbOptions, InfluenceFunctionCalibration) {
  // 3D PMB, delta = 6.015 dx: the micromodulus is calibrated by the influence function's
  // moment (c = 18K/(4 pi I_3)), so the bulk isotropic-expansion energy approaches (9/2) K s^2
  // for every omega; 5% covers the lattice error at this horizon.
  const double K = 1.6e11, s = 1e-4;
  for (const std::string w : {"constant", "linear", "inverse", "gaussian"}) {
    auto prob = test::problem_from_yaml(
        cube_deck(15, ", horizon_factor: 6.015",
                  "model: pmb, density: 8000, bulk_modulus: 1.6e11, influence_function: " + w,
                  "\"1e-4*x\", \"1e-4*y\", \"1e-4*z\""));
    prob->compute_forces(true, nullptr);
    const Model& m = prob->model;
    const std::size_t i = test::nearest_node(m, 7.5e-3, 7.5e-3, 7.5e-3);
    const double ratio = m.strain_energy_density[i] / (4.5 * K * s * s);
    std::printf("PMB influence %-8s, delta = 6.015 dx: W/(4.5 K s^2) = %.5f\n", w.c_str(), ratio);
    EXPECT_NEAR(ratio, 1.0, 0.05) << w;
  }
}
