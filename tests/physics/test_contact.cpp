// Contact between bodies: two elastic spheres colliding head-on; walls and indenters; Coulomb
// friction on a wall and between blocks.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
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

// A contact a thousand times stiffer than the bonds allow for: the contact's stable time step
// (problem/limits.hpp) sets the run's, and two cubes that collide and rebound keep their energy
// (within the oscillation of velocity Verlet near its stability limit). At the bonds' time step
// alone the same collision multiplies the energy.
std::string stiff_cubes_deck() {
  return R"(
discretization: {spacing: 5.0e-4, horizon_factor: 3.015}
materials:
  m: {model: pmb, density: 1000, bulk_modulus: 1.0e10}
blocks:
  - {name: left, material: m, shape: {box: {min: [-2.1e-3, 0, 0], max: [-1.0e-4, 2.0e-3, 2.0e-3]}}}
  - {name: right, material: m, shape: {box: {min: [1.0e-4, 0, 0], max: [2.1e-3, 2.0e-3, 2.0e-3]}}}
interfaces:
  - {blocks: [left, right], bonded: false}
initial_conditions:
  - {block: left, velocity: [20, 0, 0]}
  - {block: right, velocity: [-20, 0, 0]}
contact: {radius: 4.0e-4, spring_constant: 6.0e13, search_radius: 6.0e-4, search_every: 5}
solver: {final_time: 2.0e-5}
)";
}

// The largest relative change of the total energy over a run of `final_time` at `dt`.
double energy_drift(Problem& prob, double dt, double final_time) {
  Model& m = prob.model;
  ExplicitSolver solver(
      m, prob.loads, [&prob](bool e, const std::vector<double>* b) { prob.compute_forces(e, b); },
      dt);
  solver.initialize(true);
  const double e0 = kinetic_energy(m);
  double worst = 0;
  while (solver.time() < final_time) {
    solver.step(true);
    const double e = kinetic_energy(m) + strain_energy(m) + prob.contact->energy();
    worst = std::max(worst, std::isfinite(e) ? std::abs(e - e0) / e0 : INFINITY);
  }
  return worst;
}

TEST(Contact, StiffContactSetsTheStableTimeStep) {
  auto prob = test::problem_from_yaml(stiff_cubes_deck());
  ASSERT_TRUE(prob->contact);
  EXPECT_LT(prob->contact_time_step, 0.2 * prob->bond_time_step);
  EXPECT_EQ(prob->stable_time_step, prob->contact_time_step);
  EXPECT_EQ(prob->time_step, 0.8 * prob->contact_time_step);
  const double drift = energy_drift(*prob, prob->time_step, 2.0e-5);
  EXPECT_LT(drift, 0.15);
  const Model& m = prob->model;
  EXPECT_LT(rigid::block_motion(m, m.blocks[0]).velocity.x, -10.0) << "no rebound";
  auto again = test::problem_from_yaml(stiff_cubes_deck());
  const double unstable = energy_drift(*again, 0.8 * again->bond_time_step, 2.0e-5);
  EXPECT_GT(unstable, 1.0) << "at the bonds' time step the collision should be unstable";
  std::printf("energy drift %.3g at the contact's time step, %.3g at the bonds'\n", drift,
              unstable);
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

namespace peridot {
namespace {

// Coulomb friction on a rigid plane: a 3 mm PMB cube resting on the wall z = 0 under gravity
// (body force -rho g) slides along x. While it slides, the wall's friction is mu times its
// normal force, whose impulse averages the weight, so the cube decelerates at mu g.
struct Slide {
  double deceleration = 0;   // least-squares slope of -v_x(t) of the centre of mass
  double speed_change = 0;   // v_x(end) - v_x(0)
  double worst_balance = 0;  // |KE + SE + contact + friction - E0 - external|, relative
  double friction_work = 0;  // J
  double slid_work = 0;      // mu M g times the distance slid, J
  double initial_kinetic = 0;
  double stop_distance = 0;  // x(end) - x(0)
  double wander = 0;         // after stop_after: the largest |x - x(stop_after)|
};
constexpr double kGravity = 9.81;

Slide slide(double mu, double v0, double final_time, double stop_after = INFINITY) {
  // 216 nodes for tens of thousands of steps: one thread, since a thread team's barriers at
  // every step cost more than the work, and far more when the suite's jobs share the cores.
  const int threads_before = omp_get_max_threads();
  omp_set_num_threads(1);
  struct Restore {
    int n;
    ~Restore() { omp_set_num_threads(n); }
  } restore{threads_before};
  auto prob = test::problem_from_yaml(fmt::format(R"(
discretization: {{spacing: 5.0e-4, horizon_factor: 3.015}}
materials:
  m: {{model: pmb, density: 1000, bulk_modulus: 1.0e10}}
blocks:
  - {{name: cube, material: m, shape: {{box: {{min: [0, 0, -2.5e-4], max: [3.0e-3, 3.0e-3, 2.75e-3]}}}}}}
initial_conditions:
  - {{block: cube, velocity: [{}, 0, 0]}}
boundary_conditions:
  - {{block: cube, body_force: [0, 0, "-{} * 1000"]}}
walls:
  - {{name: floor, point: [0, 0, 0], normal: [0, 0, 1], stiffness: 1.0e20, friction: {}}}
solver: {{final_time: {}}}
)",
                                                  v0, kGravity, mu, final_time));
  Model& m = prob->model;
  EXPECT_EQ(prob->contact->friction(), mu > 0);
  auto solver = test::explicit_solver(*prob);
  solver.initialize(true);
  Slide out;
  const double e0 = kinetic_energy(m) + strain_energy(m) + prob->contact->energy();
  out.initial_kinetic = kinetic_energy(m);
  const auto start = rigid::block_motion(m, m.blocks[0]);
  double st = 0, sv = 0, stt = 0, stv = 0, count = 0, scale = 0, x_stop = NAN;
  for (long s = 1; s <= prob->steps; ++s) {
    solver.step(s % 20 == 0);
    if (s % 20 != 0) continue;
    const double t = solver.time();
    const auto now = rigid::block_motion(m, m.blocks[0]);
    st += t;
    sv += now.velocity.x;
    stt += t * t;
    stv += t * now.velocity.x;
    ++count;
    const double e = kinetic_energy(m) + strain_energy(m) + prob->contact->energy() +
                     prob->contact->friction_work();
    const double w = solver.external_work() + prob->contact->surface_work();
    out.worst_balance = std::max(out.worst_balance, std::abs(e - e0 - w));
    scale = std::max({scale, e0, prob->contact->friction_work()});
    if (t >= stop_after) {
      if (std::isnan(x_stop)) x_stop = now.position.x;
      out.wander = std::max(out.wander, std::abs(now.position.x - x_stop));
    }
  }
  out.worst_balance /= scale;
  out.deceleration = -(count * stv - st * sv) / (count * stt - st * st);
  const auto end = rigid::block_motion(m, m.blocks[0]);
  out.speed_change = end.velocity.x - start.velocity.x;
  out.stop_distance = end.position.x - start.position.x;
  out.friction_work = prob->contact->friction_work();
  out.slid_work = mu * end.mass * kGravity * out.stop_distance;
  return out;
}

TEST(Friction, BlockSlidingOnAPlaneDeceleratesAtMuG) {
  const double mu = 0.3;
  const Slide s = slide(mu, 1.0, 3.0e-3);
  const double want = mu * kGravity;
  std::printf(
      "sliding on a wall, mu %.2g: deceleration %.6g m/s^2 against mu g %.6g (%+.3f%%), "
      "energy balance %.2g, friction work %.4g J against mu M g d %.4g J\n",
      mu, s.deceleration, want, 100 * (s.deceleration / want - 1), s.worst_balance, s.friction_work,
      s.slid_work);
  EXPECT_NEAR(s.deceleration, want, 0.02 * want);
  EXPECT_NEAR(-s.speed_change / 3.0e-3, want, 0.02 * want);
  // The dissipation closes the energy balance, and is the friction force times the distance.
  EXPECT_LT(s.worst_balance, 1e-2);
  EXPECT_NEAR(s.friction_work, s.slid_work, 0.02 * s.slid_work);
}

TEST(Friction, WithoutFrictionTheBlockKeepsItsSpeed) {
  const Slide s = slide(0.0, 1.0, 1.0e-3);
  EXPECT_LT(std::abs(s.speed_change), 1e-12);
  EXPECT_LT(std::abs(s.deceleration), 1e-9);
  EXPECT_EQ(s.friction_work, 0.0);
}

TEST(Friction, ABlockComingToRestStaysThere) {
  // At 2 mm/s, mu g = 2.94 m/s^2 stops the cube after v0^2 / (2 mu g) = 0.68 um, in 0.68 ms;
  // then the one-step stick limit holds it: its centre only rocks (by tens of nm: the cube
  // rocks and bounces on the penalty wall, which has no damping), it does not slide on, and
  // friction has taken the kinetic energy.
  const double mu = 0.3, v0 = 2.0e-3;
  const Slide s = slide(mu, v0, 1.4e-3, 0.8e-3);
  const double want = v0 * v0 / (2 * mu * kGravity);
  std::printf(
      "stopping from %.3g m/s: slid %.4g um against %.4g um, then stays within %.3g um; "
      "friction work %.4g of the kinetic energy\n",
      v0, 1e6 * s.stop_distance, 1e6 * want, 1e6 * s.wander, s.friction_work / s.initial_kinetic);
  EXPECT_NEAR(s.stop_distance, want, 0.1 * want);  // +5.6%: it slides on while it settles
  EXPECT_LT(s.wander, 0.1 * want);
  EXPECT_NEAR(s.friction_work, s.initial_kinetic, 0.1 * s.initial_kinetic);
}

}  // namespace
}  // namespace peridot

namespace peridot {
namespace {

// The pair law on two blocks of two nodes, a's 0.8 mm below b's (R_c = 0.9 mm: the diagonal
// pairs, 0.94 mm apart, do not touch), at rest in their reference state (no bond force): the
// normal force N = A V_i V_j (R - r) of each pair, the friction mu N against the relative
// tangential velocity while it slides, the stick limit m* |w_t| / dt near rest, equal and
// opposite forces, and none without a time step.
TEST(Friction, PairForceIsMuTimesTheNormalOrTheStickLimit) {
  auto prob = test::problem_from_yaml(R"(
discretization: {spacing: 5.0e-4, horizon_factor: 3.015}
materials:
  m: {model: pmb, density: 1000, bulk_modulus: 1.0e10}
  n: {model: pmb, density: 3000, bulk_modulus: 1.0e10}
blocks:
  - {name: a, material: m, shape: {box: {min: [0, 0, 0], max: [1.0e-3, 5.0e-4, 5.0e-4]}}}
  - {name: b, material: n, shape: {box: {min: [0, 0, 8.0e-4], max: [1.0e-3, 5.0e-4, 1.3e-3]}}}
interfaces:
  - {blocks: [a, b], bonded: false}
contact: {radius: 0.9e-3, spring_constant: 1.0e10, search_radius: 1.2e-3, friction: 0.35}
solver: {time_step: 1.0e-7, steps: 1}
)");
  Model& m = prob->model;
  ASSERT_EQ(m.num_nodes, 4u);
  const double mu = 0.35, V = 1.25e-10, dt = 1.0e-7;
  const double N = prob->contact->coefficient(0, 1) * V * V * (0.9e-3 - 0.8e-3);  // per pair
  EXPECT_EQ(prob->contact->friction_coefficient(0, 1), mu);
  const double mstar = (1000 * V) * (3000 * V) / (1000 * V + 3000 * V);
  // The force on each block (two pairs), with velocities va on a's nodes and vb on b's.
  auto forces = [&](const Vec3& va, const Vec3& vb, double step_dt) {
    for (std::size_t i = 0; i < m.num_nodes; ++i)
      for (int c = 0; c < 3; ++c) m.v[3 * i + c] = (m.block[i] == 0 ? va : vb)[c];
    m.step_dt = step_dt;
    prob->compute_forces(false, nullptr);
    std::array<Vec3, 2> f{};
    for (std::size_t i = 0; i < m.num_nodes; ++i)
      for (int c = 0; c < 3; ++c) f[m.block[i]][c] += m.f[3 * i + c] * V;
    return f;
  };
  // Sliding: a moves at (3, -4, 7) m/s relative to b, so w_t = (3, -4, 0).
  auto f = forces({3, -4, 9}, {0, 0, 2}, dt);
  EXPECT_NEAR(f[0].z, -2 * N, 1e-12 * N);  // the normal force pushes a down, away from b
  EXPECT_NEAR(f[0].x, -2 * mu * N * 0.6, 1e-12 * N);
  EXPECT_NEAR(f[0].y, 2 * mu * N * 0.8, 1e-12 * N);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(f[0][c], -f[1][c], 1e-15 * N) << c;
  // Near rest: the force that stops the relative sliding within a step.
  const double slow = 0.1 * mu * N * dt / mstar, stop = mstar * slow / dt;
  f = forces({slow, 0, 0}, {0, 0, 0}, dt);
  EXPECT_NEAR(f[0].x, -2 * stop, 1e-12 * stop);
  EXPECT_NEAR(f[1].x, 2 * stop, 1e-12 * stop);
  // No time step (the evaluation at t = 0): no friction.
  f = forces({3, -4, 9}, {0, 0, 2}, 0.0);
  EXPECT_NEAR(f[0].x, 0.0, 1e-15 * N);
  EXPECT_NEAR(f[0].y, 0.0, 1e-15 * N);
}

// Friction between blocks: a 2 mm PMB cube sliding at 1 m/s along x on a PMB plate that lies on
// a frictionless wall, pressed onto it by a body force of 1e5 rho (N/m^3); node contact between
// them with friction mu. The cube's tangential impulse is at most mu times the normal impulse it
// gets from the plate (the body force's impulse plus its change of vertical momentum), and the
// plate gains exactly what the cube loses. The run is short (the cube slides 10 um): node
// contact is rough on the scale of the lattice (the cube rides over the plate's nodes), and the
// roughness's own tangential force grows with the distance slid.
struct Rub {
  double ratio = 0;       // the cube's tangential impulse over its normal impulse
  double plate_gain = 0;  // the plate's x momentum over the cube's loss
  double friction_work = 0;
};
Rub rub(const std::string& friction) {
  constexpr double kPress = 1.0e5;  // m/s^2
  auto prob = test::problem_from_yaml(fmt::format(R"(
discretization: {{spacing: 5.0e-4, horizon_factor: 3.015}}
materials:
  m: {{model: pmb, density: 1000, bulk_modulus: 1.0e10}}
blocks:
  - {{name: plate, material: m, shape: {{box: {{min: [0, 0, -1.5e-3], max: [8.0e-3, 3.0e-3, 0]}}}}}}
  - {{name: cube, material: m,
     shape: {{box: {{min: [1.0e-3, 5.0e-4, 5.0e-4], max: [3.0e-3, 2.5e-3, 2.5e-3]}}}}}}
interfaces:
  - {{blocks: [plate, cube], bonded: false}}
initial_conditions:
  - {{block: cube, velocity: [1, 0, 0]}}
boundary_conditions:
  - {{block: cube, body_force: [0, 0, "-{} * 1000"]}}
walls:
  - {{name: floor, point: [0, 0, -1.25e-3], normal: [0, 0, 1], stiffness: 1.0e20, blocks: [plate]}}
contact: {{radius: 1.0e-3, spring_constant: 1.0e10, search_radius: 1.3e-3, {}}}
solver: {{final_time: 1.0e-5}}
)",
                                                  kPress, friction));
  Model& m = prob->model;
  auto solver = test::explicit_solver(*prob);
  solver.initialize(false);
  const BlockInfo &plate = m.blocks[0], &cube = m.blocks[1];
  auto momentum = [&](const BlockInfo& b, int c) {
    double p = 0;
    for (std::size_t i = b.begin; i < b.end; ++i) p += m.density[i] * m.volume[i] * m.v[3 * i + c];
    return p;
  };
  const double px0 = momentum(cube, 0), pz0 = momentum(cube, 2), plate0 = momentum(plate, 0);
  for (long s = 1; s <= prob->steps; ++s) solver.step(false);
  const double mass = rigid::block_motion(m, cube).mass;
  const double tangential = px0 - momentum(cube, 0);
  const double normal = momentum(cube, 2) - pz0 + mass * kPress * solver.time();
  Rub out;
  out.ratio = tangential / normal;
  out.plate_gain = (momentum(plate, 0) - plate0) / tangential;
  out.friction_work = prob->contact->friction_work();
  std::printf(
      "cube on plate (%s): tangential / normal impulse %.5g, plate's gain / cube's loss "
      "%.15g, friction work %.3g J\n",
      friction.c_str(), out.ratio, out.plate_gain, out.friction_work);
  return out;
}

TEST(Friction, BetweenBlocksTheImpulsesAreAtMostMuTimesTheNormalAndOpposite) {
  const double mu = 0.4;
  const Rub r = rub("friction: 0.4, pairs: [[plate, cube]]");
  const Rub smooth = rub("pairs: [[plate, cube]]");
  EXPECT_LE(r.ratio, mu);
  EXPECT_GT(r.ratio, 0.97 * mu);
  EXPECT_NEAR(r.plate_gain, 1.0, 1e-9);  // equal and opposite
  EXPECT_GT(r.friction_work, 0.0);
  // Without friction the lattice's roughness alone, and friction adds mu times the normal.
  EXPECT_LT(std::abs(smooth.ratio), 0.01);
  EXPECT_NEAR(r.ratio - smooth.ratio, mu, 0.01 * mu);
  EXPECT_EQ(smooth.friction_work, 0.0);
  // A pair's own coefficient overrides the section's: the same run, bitwise.
  const Rub own = rub("friction: 0.1, pairs: [{blocks: [plate, cube], friction: 0.4}]");
  EXPECT_EQ(own.ratio, r.ratio);
}

}  // namespace
}  // namespace peridot
