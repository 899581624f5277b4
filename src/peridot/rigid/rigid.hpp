#pragma once
// Rigid blocks and block centre-of-mass motion.
//
// A rigid block's nodes move as one body: y_i = c + R r_i, v_i = V + w x (y_i - c), with the
// mass M = sum rho V, centre of mass c, and inertia I0 = sum m_i (|r_i|^2 1 - r_i r_i^T) from its
// nodes at t = 0 (r_i = y_i(0) - c(0)). The force F = sum f_i V_i and torque T = sum (y_i - c) x
// f_i V_i of the force densities on its nodes (contact, surfaces, body forces) drive it. The
// step follows velocity Verlet:
//   V += dt/2 F/M, L += dt/2 T;  c += dt V;  R <- rot(dt w) R with w = R I0^-1 R^T L;
//   forces at the new state;  V += dt/2 F/M, L += dt/2 T.
// L is the angular momentum about c. Its initial velocity is the projection of the nodes' initial
// velocities: V = sum m v / M, L = sum m r x v.
#include <array>
#include <cstddef>
#include <vector>

#include "peridot/core/vec3.hpp"
#include "peridot/model/model.hpp"

namespace peridot::rigid {

struct Body {
  std::size_t block = 0;
  double mass = 0;
  Vec3 com, velocity, angular_momentum, force, torque;
  std::array<double, 9> rotation{1, 0, 0, 0, 1, 0, 0, 0, 1};  // row-major, body -> world
  std::array<double, 9> inertia_inv{};                        // I0^-1, body frame
  std::vector<double> offset;                                 // r_i (body frame), 3 per node
  Vec3 angular_velocity() const;
};

class RigidBodies {
 public:
  explicit RigidBodies(std::vector<std::size_t> blocks) : blocks_(std::move(blocks)) {}

  // Mass properties and initial rigid velocities; sets the nodes' velocities to the rigid field.
  void initialize(Model& m);
  // After the solver's drift: advances each body by dt (first half kick with the forces of the
  // step's start, drift, rotation) and sets its nodes' u and v.
  void drift(Model& m, double dt);
  // After the new forces: F and T from m.f, the second half kick by half_dt, nodes' v.
  void kick(Model& m, double half_dt);

  const std::vector<Body>& bodies() const { return bodies_; }
  // What a checkpoint keeps (run/checkpoint.hpp), 24 numbers per body: centre, velocity,
  // angular momentum, force, torque, rotation. restore() after initialize() (which sets the
  // mass properties), with the nodes' u and v already the checkpoint's.
  std::vector<double> saved() const;
  void restore(const std::vector<double>& s);
  bool empty() const { return blocks_.empty(); }

 private:
  void set_nodes(Model& m, const Body& b, bool positions) const;
  void sum_forces(const Model& m, Body& b) const;
  std::vector<std::size_t> blocks_;
  std::vector<Body> bodies_;
};

// Centre-of-mass motion of one block: mass, position sum m y / M, velocity sum m v / M and
// acceleration sum f V / M (the resultant force over the mass; on prescribed nodes f is the
// force, not the prescribed motion). Deterministic sums.
struct BlockMotion {
  double mass = 0;
  Vec3 position, velocity, acceleration;
};
BlockMotion block_motion(const Model& m, const BlockInfo& b);

}  // namespace peridot::rigid
