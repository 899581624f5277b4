// Contact between bodies: two elastic spheres colliding head-on.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "../support.hpp"
#include "peridot/rigid/rigid.hpp"

namespace peridot {
namespace {

// Two PMB spheres of radius 2 mm, 1.8 mm apart (more than a horizon: no bonds between them),
// approaching at +-v along x.
std::string spheres_deck(double v, const std::string& contact) {
  return R"(
discretization: {spacing: 5.0e-4, horizon_factor: 3.015}
materials:
  m: {model: pmb, density: 1000, bulk_modulus: 1.0e10}
blocks:
  - {name: left, material: m, shape: {sphere: {center: [-2.9e-3, 0, 0], radius: 2.0e-3}}}
  - {name: right, material: m, shape: {sphere: {center: [2.9e-3, 0, 0], radius: 2.0e-3}}}
initial_conditions:
  - {block: left, velocity: [)" +
         std::to_string(v) + R"(, 0, 0]}
  - {block: right, velocity: [)" +
         std::to_string(-v) + R"(, 0, 0]}
)" + contact +
         R"(
solver: {final_time: 7.0e-5}
)";
}

// Closest pair of nodes of the two spheres (among the nodes within 1 mm of the plane x = 0).
double min_cross_distance(const Model& m) {
  const BlockInfo &a = m.blocks[0], &b = m.blocks[1];
  auto near = [&](std::size_t i) { return std::abs(m.x[3 * i] + m.u[3 * i]) < 1e-3; };
  double best = INFINITY;
  for (std::size_t i = a.begin; i < a.end; ++i)
    for (std::size_t j = b.begin; j < b.end; ++j) {
      if (!near(i) || !near(j)) continue;
      double r2 = 0;
      for (int c = 0; c < 3; ++c) {
        const double d = m.x[3 * j + c] + m.u[3 * j + c] - m.x[3 * i + c] - m.u[3 * i + c];
        r2 += d * d;
      }
      best = std::min(best, r2);
    }
  return std::sqrt(best);
}

// k: the forms differ by a factor 30 in stiffness for the same k.
void collide(const std::string& form, const std::string& k) {
  const double v = 20, Rc = 4.0e-4;
  auto prob = test::problem_from_yaml(
      spheres_deck(v, "contact: {form: " + form + ", radius: 4.0e-4, spring_constant: " + k +
                          ", search_radius: 6.0e-4, search_every: 5}"));
  Model& m = prob->model;
  ASSERT_TRUE(prob->contact);
  auto solver = test::explicit_solver(*prob);
  solver.initialize(true);
  const double mass = rigid::block_motion(m, m.blocks[0]).mass;
  const double p_scale = mass * v;
  const double e0 = kinetic_energy(m);
  ASSERT_NEAR(e0, mass * v * v, 1e-9 * e0);
  double peak_contact = 0, worst_balance = 0, worst_momentum = 0, closest = INFINITY;
  for (long s = 1; s <= prob->steps; ++s) {
    solver.step(true);
    double p[3] = {0, 0, 0};
    for (std::size_t i = 0; i < m.num_nodes; ++i)
      for (int c = 0; c < 3; ++c) p[c] += m.density[i] * m.volume[i] * m.v[3 * i + c];
    worst_momentum = std::max(worst_momentum, std::hypot(p[0], p[1], p[2]) / p_scale);
    const double e = kinetic_energy(m) + strain_energy(m) + prob->contact->energy();
    worst_balance = std::max(worst_balance, std::abs(e - e0) / e0);
    peak_contact = std::max(peak_contact, prob->contact->energy());
    if (s % 10 == 0) closest = std::min(closest, min_cross_distance(m));
  }
  const auto left = rigid::block_motion(m, m.blocks[0]);
  const auto right = rigid::block_motion(m, m.blocks[1]);
  // Momentum: pair forces are equal and opposite.
  EXPECT_LT(worst_momentum, 1e-10);
  // The contact stores a large share of the kinetic energy and gives it back: the total stays
  // put through the collision and the contact holds nothing once the spheres have parted.
  EXPECT_GT(peak_contact, 0.3 * e0) << form;
  EXPECT_LT(worst_balance, 1e-2) << form;
  EXPECT_EQ(prob->contact->energy(), 0.0);
  // They rebound: the centres of mass move apart at nearly the approach speed (what is missing
  // stays as vibration, counted in the balance above).
  EXPECT_LT(left.velocity.x, -0.8 * v) << form;
  EXPECT_GT(right.velocity.x, 0.8 * v) << form;
  EXPECT_NEAR(left.velocity.x, -right.velocity.x, 1e-9 * v);
  // No node comes closer to a node of the other sphere than half the contact radius.
  EXPECT_GT(closest, 0.5 * Rc) << form;
  EXPECT_GT(prob->contact->stats().searches, 1);
  std::printf(
      "%s: peak contact %.3g of KE0, balance %.2g, momentum %.2g, closest %.3g Rc, "
      "rebound %.4g %.4g m/s, searches %ld\n",
      form.c_str(), peak_contact / e0, worst_balance, worst_momentum, closest / Rc, left.velocity.x,
      right.velocity.x, prob->contact->stats().searches);
}

TEST(Contact, SpheresCollideAndReboundPeridigmForm) {
  collide("peridigm", "6.0e10");
}
TEST(Contact, SpheresCollideAndReboundPmbForm) {
  collide("pmb", "1.0e9");
}

// Without contact the spheres pass through each other.
TEST(Contact, WithoutContactSpheresInterpenetrate) {
  auto prob = test::problem_from_yaml(spheres_deck(20, ""));
  EXPECT_FALSE(prob->contact);
  auto solver = test::explicit_solver(*prob);
  solver.initialize(false);
  double closest = INFINITY;
  for (long s = 1; s <= prob->steps; ++s) {
    solver.step(false);
    if (s % 10 == 0) closest = std::min(closest, min_cross_distance(prob->model));
  }
  EXPECT_LT(closest, 1e-4);
}

}  // namespace
}  // namespace peridot

namespace peridot {
namespace {

// A 3 mm PMB cube falling at 10 m/s onto the rigid plane z = 0 from 0.5 mm above it.
std::string drop_deck(const std::string& surface, const std::string& extra = "") {
  return R"(
discretization: {spacing: 5.0e-4, horizon_factor: 3.015}
materials:
  m: {model: pmb, density: 1000, bulk_modulus: 1.0e10}
blocks:
  - {name: cube, material: m, shape: {box: {min: [0, 0, 5.0e-4], max: [3.0e-3, 3.0e-3, 3.5e-3]}}}
initial_conditions:
  - {block: cube, velocity: [0, 0, -10]}
)" + surface +
         extra +
         R"(
solver: {final_time: 4.0e-4}
)";
}

double total_momentum(const Model& m, int c) {
  double p = 0;
  for (std::size_t i = 0; i < m.num_nodes; ++i) p += m.density[i] * m.volume[i] * m.v[3 * i + c];
  return p;
}

TEST(Walls, BlockDroppedOnPlaneStopsAndRebounds) {
  auto prob = test::problem_from_yaml(
      drop_deck("walls:\n  - {name: floor, point: [0, 0, 0], normal: [0, 0, 1], "
                "stiffness: 1.0e18}\n"));
  Model& m = prob->model;
  ASSERT_TRUE(prob->contact);
  ASSERT_EQ(prob->contact->surfaces().size(), 1u);
  auto solver = test::explicit_solver(*prob);
  solver.initialize(true);
  const double p0 = total_momentum(m, 2), e0 = kinetic_energy(m);
  double impulse = 0, prev = -prob->contact->surfaces()[0].force.z, lowest = INFINITY;
  double slowest = INFINITY, worst_balance = 0, peak_contact = 0;
  for (long s = 1; s <= prob->steps; ++s) {
    solver.step(true);
    // Force of the plane on the nodes (the history column is the force on the plane).
    const double on_nodes = -prob->contact->surfaces()[0].force.z;
    impulse += 0.5 * solver.dt() * (prev + on_nodes);
    prev = on_nodes;
    for (std::size_t i = 0; i < m.num_nodes; ++i)
      lowest = std::min(lowest, m.x[3 * i + 2] + m.u[3 * i + 2]);
    slowest = std::min(slowest, std::abs(total_momentum(m, 2) / (1000 * 2.7e-8)));
    const double e = kinetic_energy(m) + strain_energy(m) + prob->contact->energy();
    worst_balance = std::max(worst_balance, std::abs(e - e0) / e0);
    peak_contact = std::max(peak_contact, prob->contact->energy());
  }
  const double p1 = total_momentum(m, 2);
  const auto cube = rigid::block_motion(m, m.blocks[0]);
  // Velocity Verlet changes the momentum by exactly the trapezoid of the wall force.
  EXPECT_NEAR(p1 - p0, impulse, 1e-10 * std::abs(p0));
  EXPECT_GT(impulse, 1.5 * std::abs(p0));  // it stopped and came back up
  EXPECT_GT(cube.velocity.z, 5.0);         // rebounds upward
  EXPECT_LT(slowest, 2.0);                 // passes through rest on the way
  EXPECT_GT(lowest, -2.0e-4);              // penetration below half a spacing
  EXPECT_LT(lowest, 0.0);                  // it did touch
  EXPECT_GT(peak_contact, 0.05 * e0);
  EXPECT_LT(worst_balance, 1e-2);
  EXPECT_EQ(prob->contact->surface_work(), 0.0);  // a fixed plane does no work
}

TEST(Walls, MovingPlaneWorkClosesTheEnergyBalance) {
  // The plane starts 0.1 mm inside the cube's bottom face... moving up at 5 m/s: it pushes the
  // cube (initially at rest) and its work is what the cube gains.
  auto prob = test::problem_from_yaml(
      R"(
discretization: {spacing: 5.0e-4, horizon_factor: 3.015}
materials:
  m: {model: pmb, density: 1000, bulk_modulus: 1.0e10}
blocks:
  - {name: cube, material: m, shape: {box: {min: [0, 0, 5.0e-4], max: [3.0e-3, 3.0e-3, 3.5e-3]}}}
walls:
  - {name: piston, point: [0, 0, "4.0e-4 + 5 * t"], normal: [0, 0, 1], stiffness: 1.0e18}
solver: {final_time: 2.0e-4}
)");
  Model& m = prob->model;
  auto solver = test::explicit_solver(*prob);
  solver.initialize(true);
  double worst = 0, scale = 0;
  for (long s = 1; s <= prob->steps; ++s) {
    solver.step(true);
    const double e = kinetic_energy(m) + strain_energy(m) + prob->contact->energy();
    const double w = prob->contact->surface_work();
    worst = std::max(worst, std::abs(e - w));
    scale = std::max(scale, w);
  }
  EXPECT_GT(rigid::block_motion(m, m.blocks[0]).velocity.z, 4.0);
  EXPECT_GT(scale, 0.0);
  EXPECT_LT(worst, 1e-2 * scale);
  // The force on the piston points down (the cube pushes back).
  EXPECT_LE(prob->contact->surfaces()[0].force.z, 0.0);
}

TEST(Walls, IndenterPushesWithItsPenaltyAndDoesWork) {
  // A sphere indenter of radius 1 mm driven down at 10 m/s into the top of a cube held on a
  // fixed floor. The force on the indenter is the sum of K (R - r)^2 V over the nodes inside;
  // its work and the floor's zero work close the energy balance.
  auto prob = test::problem_from_yaml(drop_deck(
      "walls:\n  - {name: floor, point: [0, 0, 5.0e-4], normal: [0, 0, 1], stiffness: 1.0e18}\n"
      "indenters:\n  - {name: tip, center: [1.5e-3, 1.5e-3, \"4.6e-3 - 10 * t\"], radius: 1.0e-3, "
      "stiffness: 1.0e18}\n"));
  Model& m = prob->model;
  // Start at rest on the floor (override the deck's fall).
  std::fill(m.v.begin(), m.v.end(), 0.0);
  auto solver = test::explicit_solver(*prob);
  solver.initialize(true);
  double worst = 0, scale = 0, peak = 0;
  const long steps = prob->steps / 2;
  for (long s = 1; s <= steps; ++s) {
    solver.step(true);
    const double e = kinetic_energy(m) + strain_energy(m) + prob->contact->energy();
    worst = std::max(worst, std::abs(e - prob->contact->surface_work()));
    scale = std::max(scale, prob->contact->surface_work());
    // The indenter's force from the nodes' positions, independently.
    const auto& tip = prob->contact->surfaces()[1];
    double fz = 0;
    for (std::size_t i = 0; i < m.num_nodes; ++i) {
      const double d[3] = {m.x[3 * i] + m.u[3 * i] - tip.at.x,
                           m.x[3 * i + 1] + m.u[3 * i + 1] - tip.at.y,
                           m.x[3 * i + 2] + m.u[3 * i + 2] - tip.at.z};
      const double r = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
      if (r < 1.0e-3) fz -= 1.0e18 * (1.0e-3 - r) * (1.0e-3 - r) * d[2] / r * m.volume[i];
    }
    EXPECT_NEAR(tip.force.z, fz, 1e-9 * std::abs(fz) + 1e-300);
    peak = std::max(peak, tip.force.z);
  }
  EXPECT_GT(peak, 0.0);  // the cube pushes the indenter up
  EXPECT_GT(scale, 0.0);
  EXPECT_LT(worst, 2e-2 * scale);
}

}  // namespace
}  // namespace peridot

namespace peridot {
namespace {

// Self-contact: a PMB bar cut through by a pre-crack at x = 0 (no bond crosses it); its two
// halves move towards each other. With [bar, bar] in the contact pairs the faces of the crack
// push each other apart (nodes at rest at the crack, 1 spacing apart, feel no force: their
// reach is min(R_c, 0.9 |xi|)); without, they pass through each other.
double closest_across_crack(bool self_contact, double* balance) {
  const std::string contact =
      self_contact ? "contact: {radius: 4.0e-4, spring_constant: 2.0e10, search_radius: 6.0e-4, "
                     "pairs: [[bar, bar]]}\n"
                   : "";
  auto prob = test::problem_from_yaml(R"(
discretization: {spacing: 5.0e-4, horizon_factor: 3.015}
materials:
  m: {model: pmb, density: 1000, bulk_modulus: 1.0e10}
blocks:
  - {name: bar, material: m, shape: {box: {min: [-2.0e-3, 0, 0], max: [2.0e-3, 1.5e-3, 1.5e-3]}}}
node_sets:
  left: {block: bar, box: {min: [-3, -1, -1], max: [0, 1, 1]}}
  right: {block: bar, box: {min: [0, -1, -1], max: [3, 1, 1]}}
precracks:
  - rectangle: {corner: [0, -1, -1], edge1: [0, 3, 0], edge2: [0, 0, 3]}
initial_conditions:
  - {node_set: left, velocity: [10, 0, 0]}
  - {node_set: right, velocity: [-10, 0, 0]}
)" + contact + "solver: {final_time: 6.0e-5}\n");
  Model& m = prob->model;
  auto solver = test::explicit_solver(*prob);
  solver.initialize(true);
  const double e0 = kinetic_energy(m);
  double closest = INFINITY, worst = 0;
  for (long s = 1; s <= prob->steps; ++s) {
    solver.step(true);
    const double e =
        kinetic_energy(m) + strain_energy(m) + (prob->contact ? prob->contact->energy() : 0.0);
    worst = std::max(worst, std::abs(e - e0) / e0);
    for (std::size_t i = 0; i < m.num_nodes; ++i) {
      if (m.x[3 * i] > 0) continue;
      for (std::size_t j = 0; j < m.num_nodes; ++j) {
        if (m.x[3 * j] < 0) continue;
        double r2 = 0;
        for (int c = 0; c < 3; ++c) {
          const double d = m.x[3 * j + c] + m.u[3 * j + c] - m.x[3 * i + c] - m.u[3 * i + c];
          r2 += d * d;
        }
        closest = std::min(closest, std::sqrt(r2));
      }
    }
  }
  *balance = worst;
  return closest;
}

TEST(Contact, SelfContactAcrossABrokenPlane) {
  double balance = 0;
  const double with = closest_across_crack(true, &balance);
  EXPECT_GT(with, 0.25e-3);  // half a spacing
  EXPECT_LT(balance, 1e-2);
  const double without = closest_across_crack(false, &balance);
  EXPECT_LT(without, 0.1e-3);
}

}  // namespace
}  // namespace peridot

namespace peridot {
namespace {

// A row of 5 PMB nodes 1 mm apart (horizon 1.5 mm: each bonded to its nearest neighbours),
// compressed uniformly to 0.8 of its length.
std::string row_deck(const std::string& bonded) {
  return "discretization: {spacing: 1.0e-3, horizon: 1.5e-3}\n"
         "materials: {m: {model: pmb, density: 1000, bulk_modulus: 1.0e10}}\n"
         "blocks: [{name: row, material: m, shape: {box: {min: [0, 0, 0], max: [0.005, 0.001, "
         "0.001]}}}]\n"
         "initial_conditions: [{block: row, displacement: [\"-0.2 * (x - 0.0025)\", 0, 0]}]\n"
         "contact: {form: pmb, radius: 1.35e-3, spring_constant: 1.0e10, search_radius: 2.0e-3, "
         "pairs: [[row, row]]" +
         bonded + "}\nsolver: {final_time: 1.0e-6}\n";
}

}  // namespace

TEST(Contact, BondedPairsRepelBelowNinetyPercentOfTheirLengthWhenAsked) {
  // LAMMPS PERI's short-range force acts on every pair, bonded or not, closer than
  // min(R_c, 0.9 |xi|): here the nearest neighbours at 0.8 mm (0.9 |xi| = 0.9 mm). Without
  // `bonded` the intact bonds feel no contact.
  auto off = test::problem_from_yaml(row_deck(""));
  auto on = test::problem_from_yaml(row_deck(", bonded: true"));
  off->compute_forces(true, nullptr);
  on->compute_forces(true, nullptr);
  const Model& m = on->model;
  const std::size_t end = test::nearest_node(m, 0.5e-3, 0.5e-3, 0.5e-3);
  // The end node has one neighbour at 0.8 mm: extra force density A V (R - r) pushing it out,
  // A = 15 * 18 k / (pi delta^5) (delta the block's horizon), R = 0.9 mm, r = 0.8 mm.
  const double A = 15 * 18 * 1.0e10 / (M_PI * std::pow(1.5e-3, 5));
  const double want = -A * 1e-9 * (0.9e-3 - 0.8e-3);
  const double got = on->model.f[3 * end] - off->model.f[3 * end];
  EXPECT_NEAR(got, want, 1e-9 * std::abs(want));
  EXPECT_EQ(off->contact->energy(), 0.0);
  EXPECT_GT(on->contact->energy(), 0.0);
}

}  // namespace peridot
