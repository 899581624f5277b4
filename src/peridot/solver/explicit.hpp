#pragma once
// Explicit dynamics by velocity Verlet (kick-drift-kick) with prescribed degrees of freedom
// and energy bookkeeping. Knows nothing of files: the caller asks for outputs between steps.
//
//   v(n+1/2) = v(n) + dt/2 a(n);  u(n+1) = u(n) + dt v(n+1/2);  forces at u(n+1) (bonds break);
//   v(n+1)   = v(n+1/2) + dt/2 a(n+1)
// A prescribed velocity h(t) sets v(n+1/2) = h(t + dt/2) and v(n+1) = h(t + dt); a prescribed
// displacement g(t) sets u(n+1) = g(t + dt) and v = (u(n+1) - u(n)) / dt.
//
// external_work accumulates, by the trapezoidal rule, the work of body forces on free degrees
// of freedom and the work of the constraints on prescribed ones (the change of their kinetic
// energy less the work of the internal force on them), so that
//   kinetic + strain + dissipated = initial kinetic + initial strain + external_work
// up to the integrator's error (the energies: model/energy.hpp).
#include <cstdint>
#include <functional>
#include <vector>

#include "peridot/loading/loads.hpp"
#include "peridot/model/model.hpp"
#include "peridot/rigid/rigid.hpp"

namespace peridot {

class ExplicitSolver {
 public:
  // forces(energy, body_force): fills m.f (internal + body force density).
  using ForceFn = std::function<void(bool energy, const std::vector<double>* body_force)>;

  ExplicitSolver(Model& m, const Loads& loads, ForceFn forces, double dt);

  // Applies the conditions at t = 0 and computes the first forces.
  void initialize(bool energy);
  // One step; energy: also compute strain energy densities at the new state.
  void step(bool energy);

  double time() const { return time_; }
  long step_count() const { return step_; }
  double dt() const { return dt_; }
  // Over every rank (a collective): the prescribed dofs' work is kept per dof and summed here,
  // so that it does not depend on how the dofs are split among ranks.
  double external_work() const;
  const std::vector<double>& body_force() const { return body_; }
  // Whether this rank's displacements, velocities and forces were all finite at the end of the
  // last step (or initialize); not a collective: the run combines the ranks' answers. A force
  // that is not finite makes the kicked velocity non-finite, so u and v are what is checked.
  bool finite() const { return finite_; }
  // Rigid blocks: their nodes follow the bodies (set before initialize).
  void set_rigid(rigid::RigidBodies* r) { rigid_ = r; }

  // What a checkpoint keeps of the integrator (run/checkpoint.hpp): the clock (accumulated,
  // not step x dt), the step count and the work so far. dof_work follows Loads::dofs.
  struct Saved {
    double time = 0;
    long step = 0;
    double external_work = 0;
    std::vector<double> dof_work;
  };
  Saved saved() const { return {time_, step_, external_work_, dof_work_}; }
  // After initialize() and once the model's arrays hold the checkpoint's state: continues from
  // s (the body forces and temperatures of its time are evaluated again, as the step did).
  void restore(const Saved& s);

 private:
  void internal_force_of_dofs(std::vector<double>& out) const;
  Model& m_;
  const Loads& loads_;
  ForceFn forces_;
  double dt_, time_ = 0;
  long step_ = 0;
  bool finite_ = true;
  double external_work_ = 0;      // body forces on free dofs (already summed over the ranks)
  std::vector<double> dof_work_;  // per prescribed dof: cumulative constraint work
  std::vector<double> body_, body_prev_, u_prev_;
  // Per prescribed dof: state at the start of the step.
  std::vector<double> dof_u_, dof_v_, dof_fint_, dof_vhalf_, scratch_;
  std::vector<std::uint8_t> fixed_;  // 1 for prescribed dofs (only with body forces)
  rigid::RigidBodies* rigid_ = nullptr;
};

}  // namespace peridot
