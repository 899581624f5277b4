// A long-wavelength longitudinal pulse travels at the PMB P-wave speed sqrt(9K/(5 rho)), scaled
// by the stiffness of the discrete lattice under uniaxial strain, computed here from the same
// families.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "../support.hpp"
#include "peridot/solver/explicit.hpp"

using namespace peridot;

namespace {

// Centroid along x of the kinetic energy of the nodes with x > x_from.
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

TEST(Waves, LongitudinalPulseTravelsAtLatticePWaveSpeed) {
  // Bar 0.5 x 0.005 x 0.005 m, lateral displacement held at zero (uniaxial strain), a Gaussian
  // pulse of displacement (width 20 dx, ~7 horizons) released at rest at x0 = 0.15 m.
  const double K = 1.6e11, rho = 8000, x0 = 0.15;
  auto prob = test::problem_from_yaml(
      "discretization: {spacing: 1.0e-3, horizon_factor: 3.015}\n"
      "blocks: [{name: bar, material: m, shape: {box: {min: [0, 0, 0], max: [0.5, 0.005, "
      "0.005]}}}]\n"
      "materials: {m: {model: pmb, density: 8000, bulk_modulus: 1.6e11}}\n"
      "initial_conditions: [{block: bar, displacement: [\"1e-6*exp(-((x-0.15)/0.02)^2)\", 0, 0]}]\n"
      "boundary_conditions: [{block: bar, displacement: {y: 0, z: 0}}]\n"
      "solver: {final_time: 1.0}\n");
  Model& m = prob->model;

  // Uniaxial-strain modulus of the lattice, C11_i = 1/2 sum_j c xi_x^4/|xi|^3 V_j, averaged over
  // the bar's cross-section (long waves move the section as one); the continuum value is 9K/5.
  const double c = prob->materials[0]->micromodulus();
  double c11 = 0, vol = 0;
  for (std::size_t i = 0; i < m.num_nodes; ++i) {
    if (std::abs(m.x[3 * i] - 0.25) > 0.6e-3) continue;  // one cross-section, mid-bar
    double sum = 0;
    for (auto k = m.families.offset[i]; k < m.families.offset[i + 1]; ++k) {
      const std::size_t j = m.families.neighbor[k];
      const double dx = m.x[3 * j] - m.x[3 * i], dy = m.x[3 * j + 1] - m.x[3 * i + 1],
                   dz = m.x[3 * j + 2] - m.x[3 * i + 2];
      const double r = std::sqrt(dx * dx + dy * dy + dz * dz);
      sum += 0.5 * c * dx * dx * dx * dx / (r * r * r) * m.volume[j];
    }
    c11 += sum * m.volume[i];
    vol += m.volume[i];
  }
  c11 /= vol;
  const double ratio = c11 / (9 * K / 5);
  const double expected = std::sqrt(9 * K / (5 * rho)) * std::sqrt(ratio);
  EXPECT_GT(ratio, 0.2);  // sanity: the thin bar is far from the bulk lattice
  EXPECT_LT(ratio, 1.0);

  ExplicitSolver solver = test::explicit_solver(*prob);
  solver.initialize(false);
  auto run_until = [&](double t) {
    while (solver.time() + 0.5 * solver.dt() < t) solver.step(false);
  };
  const double t1 = 0.04 / expected, t2 = 0.2 / expected;
  run_until(t1);
  const double c1 = ke_centroid(m, x0), time1 = solver.time();
  run_until(t2);
  const double c2 = ke_centroid(m, x0), time2 = solver.time();
  const double speed = (c2 - c1) / (time2 - time1);
  std::printf(
      "measured %.1f m/s, expected %.1f m/s (continuum %.1f m/s, lattice ratio %.4f): "
      "error %+.2f%%\n",
      speed, expected, std::sqrt(9 * K / (5 * rho)), ratio, 100 * (speed / expected - 1));
  EXPECT_NEAR(speed / expected, 1.0, 0.02) << "measured " << speed << " m/s, expected " << expected
                                           << " m/s (lattice ratio " << ratio << ")";
}
