// Energy balance of explicit runs: conservation without failure, and with failure once the
// energy of broken bonds and the work of prescribed motion are accounted.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "../support.hpp"
#include "peridot/solver/explicit.hpp"

using namespace peridot;

namespace {

struct Balance {
  double initial, worst_error, scale;
  std::size_t broken;
};

Balance run_balance(const std::string& deck, int steps) {
  auto prob = test::problem_from_yaml(deck);
  Model& m = prob->model;
  ExplicitSolver solver = test::explicit_solver(*prob);
  solver.initialize(true);
  const double e0 = kinetic_energy(m) + strain_energy(m);
  Balance b{e0, 0, 0, 0};
  for (int s = 1; s <= steps; ++s) {
    solver.step(true);
    const double total = kinetic_energy(m) + strain_energy(m) + dissipated_energy(m);
    const double err = total - e0 - solver.external_work();
    b.worst_error = std::max(b.worst_error, std::abs(err));
    b.scale = std::max({b.scale, e0, std::abs(solver.external_work()), total});
  }
  b.broken = count_broken(m);
  std::printf(
      "energy balance over %d steps: worst |error| %.3e J = %.3e of %.3e J; %zu broken "
      "bonds\n",
      steps, b.worst_error, b.worst_error / b.scale, b.scale, b.broken);
  return b;
}

const char* kPlate =
    "discretization: {spacing: 1.0e-3, horizon_factor: 3.015}\n"
    "blocks: [{name: p, material: m, shape: {box: {min: [0, 0, 0], max: [0.03, 0.015, "
    "0.006]}}}]\n";

}  // namespace

TEST(Energy, ConservedWithoutFailure) {
  // Smooth initial velocity (stretching, bending and twisting modes of a free plate 60 x 15 x 6
  // spacings): kinetic and strain energy exchange, their sum stays put. Velocity Verlet's energy
  // error is bounded and of order (omega dt)^2 for the excited modes.
  const std::string deck =
      "discretization: {spacing: 1.0e-3, horizon_factor: 3.015}\n"
      "blocks: [{name: p, material: m, shape: {box: {min: [0, 0, 0], max: [0.06, 0.015, "
      "0.006]}}}]\n"
      "materials: {m: {model: pmb, density: 8000, bulk_modulus: 1.6e11}}\n"
      "initial_conditions: [{block: p, velocity: [\"5*sin(pi*x/0.06)\", \"3*cos(pi*x/0.06)\", "
      "\"2*sin(pi*(y-0.0075)/0.06)\"]}]\n"
      "solver: {final_time: 1.0e-3}\n";
  const Balance b = run_balance(deck, 1000);
  EXPECT_EQ(b.broken, 0u);
  EXPECT_LT(b.worst_error, 1e-3 * b.initial) << "initial " << b.initial;
}

TEST(Energy, ErrorIsSecondOrderInTheTimeStep) {
  auto deck = [](int steps) {
    return std::string(kPlate) +
           "materials: {m: {model: pmb, density: 8000, bulk_modulus: 1.6e11}}\n"
           "initial_conditions: [{block: p, velocity: [\"5*sin(pi*x/0.03)\", 0, 0]}]\n"
           "solver: {final_time: 2.0e-5, steps: " +
           std::to_string(steps) + "}\n";
  };
  const Balance coarse = run_balance(deck(200), 200), fine = run_balance(deck(400), 400);
  const double order = std::log2(coarse.worst_error / fine.worst_error);
  EXPECT_NEAR(order, 2.0, 0.3) << coarse.worst_error << " vs " << fine.worst_error;
}

TEST(Energy, BalancedWithFailure) {
  // Fast expansion breaks many bonds: kinetic + strain + dissipated stays at the initial energy.
  const std::string deck =
      std::string(kPlate) +
      "materials: {m: {model: pmb, density: 8000, bulk_modulus: 1.6e11, failure: "
      "{critical_stretch: 1.5e-3}}}\n"
      "initial_conditions: [{block: p, velocity: [\"1e4*(x-0.015)\", \"1e4*(y-0.0075)\", "
      "\"0\"]}]\n"
      "solver: {final_time: 1.0e-3}\n";
  const Balance b = run_balance(deck, 600);
  EXPECT_GT(b.broken, 1000u);
  EXPECT_LT(b.worst_error, 1e-2 * b.scale) << "initial " << b.initial;
}

TEST(Energy, BalancedWithPrescribedVelocityAndFailure) {
  // An edge driven at 40 m/s into a pre-cracked plate: the work of the constraint enters.
  const std::string deck =
      std::string(kPlate) +
      "materials: {m: {model: pmb, density: 8000, bulk_modulus: 1.6e11, failure: "
      "{critical_stretch: 1.0e-3}}}\n"
      "precracks: [{rectangle: {corner: [0, 0.0075, -1], edge1: [0.01, 0, 0], edge2: [0, 0, 3]}}]\n"
      "node_sets: {edge: {box: {min: [0, 0, 0], max: [0.002, 0.0075, 0.006]}}}\n"
      "boundary_conditions: [{node_set: edge, velocity: {x: \"40*min(1, t/2e-6)\"}}]\n"
      "solver: {final_time: 1.0e-3}\n";
  const Balance b = run_balance(deck, 600);
  EXPECT_GT(b.broken, 100u);
  EXPECT_LT(b.worst_error, 1e-2 * b.scale);
}

TEST(Energy, BodyForceWorkIsAccounted) {
  const std::string deck = std::string(kPlate) +
                           "materials: {m: {model: pmb, density: 8000, bulk_modulus: 1.6e11}}\n"
                           "boundary_conditions: [{block: p, body_force: [\"1e9*sin(pi*x/0.03)\", "
                           "0, \"-2e8*t/1e-6\"]}]\n"
                           "solver: {final_time: 1.0e-3}\n";
  const Balance b = run_balance(deck, 400);
  EXPECT_GT(b.scale, 0);
  EXPECT_LT(b.worst_error, 1e-3 * b.scale);
}
