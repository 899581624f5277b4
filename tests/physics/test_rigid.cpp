// Rigid blocks: translation under a constant force, rotation under an off-centre force, free
// rotation, rigid bodies in contact, and a rigid ogive-nosed projectile from a deck.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "../support.hpp"
#include "peridot/rigid/rigid.hpp"

namespace peridot {
namespace {

// A rigid box 4 x 2 x 1 mm (spacing 0.5 mm) centred at the origin, with extra deck text.
std::string box_deck(const std::string& extra, const std::string& solver = "final_time: 2.0e-5") {
  return R"(
discretization: {spacing: 5.0e-4, horizon_factor: 3.015}
materials:
  m: {model: pmb, density: 2000, bulk_modulus: 1.0e10}
blocks:
  - {name: body, material: m, rigid: true, shape: {box: {min: [-2.0e-3, -1.0e-3, -5.0e-4], max: [2.0e-3, 1.0e-3, 5.0e-4]}}}
)" + extra +
         "solver: {" + solver + "}\n";
}

TEST(Rigid, ConstantForceAcceleratesAsForceOverMass) {
  auto prob = test::problem_from_yaml(
      box_deck("boundary_conditions:\n  - {block: body, body_force: [3.0e6, -1.0e6, 2.0e6]}\n"));
  ASSERT_TRUE(prob->rigid);
  Model& m = prob->model;
  auto solver = test::explicit_solver(*prob);
  solver.set_rigid(prob->rigid.get());
  solver.initialize(false);
  const auto start = rigid::block_motion(m, m.blocks[0]);
  const double vol = start.mass / 2000;
  const double F[3] = {3.0e6 * vol, -1.0e6 * vol, 2.0e6 * vol};
  for (long s = 1; s <= prob->steps; ++s) solver.step(false);
  const double t = solver.time();
  const auto& body = prob->rigid->bodies()[0];
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(body.force[c], F[c], 1e-9 * std::abs(F[c]));
    EXPECT_NEAR(body.velocity[c], F[c] / start.mass * t, 1e-9 * std::abs(F[c] / start.mass * t));
    EXPECT_NEAR(body.com[c] - start.position[c], 0.5 * F[c] / start.mass * t * t,
                1e-9 * std::abs(F[c] / start.mass * t * t));
  }
  EXPECT_LT(norm(body.angular_velocity()), 1e-9);
  // Every node moves with the body.
  for (std::size_t i = 0; i < m.num_nodes; ++i)
    for (int c = 0; c < 3; ++c)
      ASSERT_NEAR(m.v[3 * i + c], body.velocity[c], 1e-9 * norm(body.velocity));
}

// A force F along y on the nodes nearest the face x = 2 mm: the body's centre accelerates as F/M
// and it spins about z as I_zz theta'' = T(theta), T = F sum_i (x_i cos theta - y_i sin theta) /
// n_face for the face's nodes (the force keeps its direction while the lever turns).
TEST(Rigid, OffCentreForceRotatesAsTheRigidBodyEquationsSay) {
  const double b = 2.0e8;  // N/m^3 on the face nodes
  auto prob = test::problem_from_yaml(
      box_deck("node_sets:\n  face: {block: body, box: {min: [1.7e-3, -2, -2], max: [3, 2, 2]}}\n"
               "boundary_conditions:\n  - {node_set: face, body_force: [0, " +
                   std::to_string(b) + ", 0]}\n",
               "final_time: 4.0e-4"));
  Model& m = prob->model;
  auto solver = test::explicit_solver(*prob);
  solver.set_rigid(prob->rigid.get());
  solver.initialize(false);
  // Independent mass properties from the nodes.
  double M = 0, Izz = 0;
  for (std::size_t i = 0; i < m.num_nodes; ++i) {
    const double mi = m.density[i] * m.volume[i];
    M += mi;
    Izz += mi * (m.x[3 * i] * m.x[3 * i] + m.x[3 * i + 1] * m.x[3 * i + 1]);
  }
  std::vector<std::array<double, 3>> face;  // x, y, force
  for (std::uint32_t i : prob->node_sets[0].nodes)
    face.push_back({m.x[3 * i], m.x[3 * i + 1], b * m.volume[i]});
  auto torque = [&](double th) {
    double T = 0;
    for (const auto& f : face) T += f[2] * (f[0] * std::cos(th) - f[1] * std::sin(th));
    return T;
  };
  double Fy = 0;
  for (const auto& f : face) Fy += f[2];
  // Reference: RK4 of theta'' = T(theta)/Izz with a fine step.
  double th = 0, w = 0;
  const double T_end = prob->time_step * static_cast<double>(prob->steps);
  const int N = 20000;
  const double h = T_end / N;
  for (int k = 0; k < N; ++k) {
    auto acc = [&](double x) { return torque(x) / Izz; };
    const double k1t = w, k1w = acc(th);
    const double k2t = w + 0.5 * h * k1w, k2w = acc(th + 0.5 * h * k1t);
    const double k3t = w + 0.5 * h * k2w, k3w = acc(th + 0.5 * h * k2t);
    const double k4t = w + h * k3w, k4w = acc(th + h * k3t);
    th += h / 6 * (k1t + 2 * k2t + 2 * k3t + k4t);
    w += h / 6 * (k1w + 2 * k2w + 2 * k3w + k4w);
  }
  for (long s = 1; s <= prob->steps; ++s) solver.step(false);
  const auto& body = prob->rigid->bodies()[0];
  const Vec3 omega = body.angular_velocity();
  ASSERT_GT(th, 0.5);  // a real rotation, not a small-angle check
  EXPECT_NEAR(omega.z, w, 2e-3 * std::abs(w));
  EXPECT_NEAR(std::atan2(body.rotation[3], body.rotation[0]), th, 2e-3 * th);
  EXPECT_LT(std::hypot(omega.x, omega.y), 1e-9 * std::abs(omega.z));
  // The centre of mass accelerates as F/M whatever the rotation.
  const double t = solver.time();
  EXPECT_NEAR(body.velocity.y, Fy / M * t, 1e-9 * Fy / M * t);
  EXPECT_NEAR(body.velocity.x, 0, 1e-9 * Fy / M * t);
}

// Free rotation of an asymmetric body about an axis that is not principal: angular momentum is
// conserved exactly and the kinetic energy to the integrator's accuracy; the body tumbles.
TEST(Rigid, FreeRotationConservesAngularMomentumAndEnergy) {
  auto prob = test::problem_from_yaml(box_deck(
      "initial_conditions:\n  - {block: body, velocity: [\"300*z - 500*y\", \"500*x - 1000*z\", "
      "\"1000*y - 300*x\"]}\n",
      // The body is rigid: its bonds carry no force, so the bonds' stable time step (8x below
      // this one) does not bound it; in a deck of rigid blocks only that bound is still the
      // stable time step (a scale for the step), hence the flag.
      "final_time: 2.0e-2, time_step: 2.0e-6, allow_unstable_time_step: true"));
  Model& m = prob->model;
  auto solver = test::explicit_solver(*prob);
  solver.set_rigid(prob->rigid.get());
  solver.initialize(false);
  const Vec3 L0 = prob->rigid->bodies()[0].angular_momentum;
  const Vec3 w0 = prob->rigid->bodies()[0].angular_velocity();
  const double e0 = kinetic_energy(m);
  EXPECT_NEAR(w0.x, 1000, 1e-6);
  EXPECT_NEAR(w0.y, 300, 1e-6);
  EXPECT_NEAR(w0.z, 500, 1e-6);
  double worst = 0, turned = 0;
  for (long s = 1; s <= prob->steps; ++s) {
    solver.step(false);
    worst = std::max(worst, std::abs(kinetic_energy(m) - e0) / e0);
    const Vec3 w = prob->rigid->bodies()[0].angular_velocity();
    turned = std::max(turned, norm(w - w0) / norm(w0));
  }
  const Vec3 L = prob->rigid->bodies()[0].angular_momentum;
  EXPECT_LT(norm(L - L0), 1e-12 * norm(L0));
  EXPECT_LT(worst, 1e-4);
  EXPECT_GT(turned, 0.1);  // the angular velocity does move in the body: it is not trivial
}

// Two rigid spheres colliding head on through node-node contact: the contact is conservative,
// so they part with the kinetic energy they met with (and opposite momenta).
TEST(Rigid, RigidSpheresReboundElastically) {
  auto prob = test::problem_from_yaml(R"(
discretization: {spacing: 5.0e-4, horizon_factor: 3.015}
materials:
  m: {model: pmb, density: 1000, bulk_modulus: 1.0e10}
blocks:
  - {name: a, material: m, rigid: true, shape: {sphere: {center: [-2.9e-3, 0, 0], radius: 2.0e-3}}}
  - {name: b, material: m, rigid: true, shape: {sphere: {center: [2.9e-3, 2.0e-4, 0], radius: 2.0e-3}}}
initial_conditions:
  - {block: a, velocity: [20, 0, 0]}
  - {block: b, velocity: [-20, 0, 0]}
contact: {radius: 4.0e-4, spring_constant: 2.0e10, search_radius: 6.0e-4}
solver: {final_time: 8.0e-5}
)");
  Model& m = prob->model;
  auto solver = test::explicit_solver(*prob);
  solver.set_rigid(prob->rigid.get());
  solver.initialize(true);
  const double e0 = kinetic_energy(m);
  double peak = 0;
  for (long s = 1; s <= prob->steps; ++s) {
    solver.step(true);
    peak = std::max(peak, prob->contact->energy());
  }
  const auto& A = prob->rigid->bodies()[0];
  const auto& B = prob->rigid->bodies()[1];
  EXPECT_GT(peak, 0.2 * e0);
  EXPECT_EQ(prob->contact->energy(), 0.0);
  EXPECT_NEAR(kinetic_energy(m), e0, 1e-3 * e0);
  EXPECT_LT(A.velocity.x, 0);
  EXPECT_GT(B.velocity.x, 0);
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(A.mass * A.velocity[c] + B.mass * B.velocity[c], 0, 1e-10 * A.mass * 20);
    // Equal and opposite contact torques about each centre... the total angular momentum about
    // the origin is conserved.
  }
  const Vec3 Ltot = A.angular_momentum + B.angular_momentum + A.mass * cross(A.com, A.velocity) +
                    B.mass * cross(B.com, B.velocity);
  const double L0 = 2 * A.mass * 20 * 1.0e-4;  // initial: offset 0.2 mm between the lines
  EXPECT_NEAR(std::abs(Ltot.z), L0, 1e-3 * L0);
}

}  // namespace
}  // namespace peridot

namespace peridot {
namespace {

// A rigid steel projectile: an ogive of radius 4 mm, a 10 mm shank and a CRH-3 nose, pointing
// down -z, flying at 300 m/s. Its mass is the lattice's (at 8 nodes across the radius within 4%
// of rho times the exact volume), its centre of mass lies on the axis where the profile's
// moments put it (within half a spacing), and it flies as one body.
TEST(Rigid, OgiveProjectileFromADeck) {
  const double r = 4.0e-3, L = 1.0e-2, crh = 3.0, rho = 7850, top = 0.03;
  auto prob = test::problem_from_yaml(fmt::format(R"(
discretization: {{spacing: 5.0e-4, horizon_factor: 3.015}}
materials:
  steel: {{model: pmb, density: {}, bulk_modulus: 1.6e11}}
blocks:
  - {{name: projectile, material: steel, rigid: true,
     shape: {{ogive: {{base: [0, 0, {}], axis: [0, 0, -1], radius: {}, length: {},
                      caliber_radius_head: {}}}}}}}
initial_conditions:
  - {{block: projectile, velocity: [0, 0, -300]}}
solver: {{final_time: 2.0e-6}}
)",
                                                  rho, top, r, L, crh));
  ASSERT_TRUE(prob->rigid);
  Model& m = prob->model;
  // The exact volume and centroid (distance below the base) by quadrature of the profile.
  const double R = 2 * crh * r, c = R - r, Ln = std::sqrt(R * R - c * c);
  double vol = std::numbers::pi * r * r * L, moment = vol * L / 2;
  const int n = 20000;
  for (int k = 0; k < n; ++k) {
    const double z = (k + 0.5) * Ln / n, rho_z = std::sqrt(R * R - z * z) - c;
    const double dv = std::numbers::pi * rho_z * rho_z * Ln / n;
    vol += dv;
    moment += dv * (L + z);
  }
  const auto start = rigid::block_motion(m, m.blocks[0]);
  std::printf(
      "ogive projectile: %zu nodes, mass %.6g kg against rho V %.6g kg (%+.3f%%), centre "
      "%.4g mm below the base against %.4g mm\n",
      m.num_nodes, start.mass, rho * vol, 100 * (start.mass / (rho * vol) - 1),
      1e3 * (top - start.position.z), 1e3 * moment / vol);
  EXPECT_NEAR(start.mass, rho * vol, 0.04 * rho * vol);
  EXPECT_NEAR(start.position.x, 0.0, 1e-12);
  EXPECT_NEAR(start.position.y, 0.0, 1e-12);
  EXPECT_NEAR(top - start.position.z, moment / vol, 0.25e-3);
  auto solver = test::explicit_solver(*prob);
  solver.set_rigid(prob->rigid.get());
  solver.initialize(false);
  for (long s = 1; s <= prob->steps; ++s) solver.step(false);
  const auto end = rigid::block_motion(m, m.blocks[0]);
  EXPECT_NEAR(end.velocity.z, -300.0, 1e-9);
  EXPECT_NEAR(end.position.z - start.position.z, -300.0 * solver.time(), 1e-12);
}

}  // namespace
}  // namespace peridot
