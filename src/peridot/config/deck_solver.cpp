// The deck's solver section: explicit time stepping or quasi-static load steps.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "peridot/config/deck_sections.hpp"

namespace peridot::config::deck {

namespace {

// solver type quasi_static: load steps over the load parameter t, equilibrium solves, bond
// failure between them. Needs displacement conditions (a load to follow and no rigid motion),
// takes no velocity.
void parse_quasi_static(const MapReader& s, Config& c) {
  Solver& q = c.solver;
  for (const char* k : {"time_step", "safety_factor"})
    if (s.has(k))
      s.fail(k,
             "a quasi-static run has no time step: give steps (load steps) and optionally "
             "final_time (the last value of the load parameter t)");
  if (!s.has("steps"))
    s.fail("steps", "required key is missing (expected the number of load steps, an integer >= 1)");
  q.steps = s.optional_integer("steps", 1);
  q.final_time = s.positive("final_time", 1.0);
  q.steps_loc = s.loc("steps");
  q.final_time_loc = s.loc("final_time");
  q.method = s.string("method", "relaxation");
  q.method_loc = s.loc("method");
  if (q.method != "relaxation" && q.method != "newton" && q.method != "newton_krylov")
    s.fail("method",
           fmt::format("expected 'relaxation', 'newton' or 'newton_krylov', got '{}'{}", q.method,
                       did_you_mean(q.method, {"relaxation", "newton", "newton_krylov"})));
  q.preconditioner = s.string("preconditioner", "gamg");
  if (q.preconditioner != "gamg" && q.preconditioner != "bjacobi")
    s.fail("preconditioner",
           fmt::format("expected 'gamg' or 'bjacobi', got '{}'{}", q.preconditioner,
                       did_you_mean(q.preconditioner, {"gamg", "bjacobi"})));
  if (q.method != "newton_krylov" && s.has("preconditioner"))
    s.fail("preconditioner", "applies to method newton_krylov only");
  // A jittered nearest neighbour lies up to 1 + 2 sqrt(3) jitter spacings away: the radius
  // keeps every one (the default 2 is raised to that where the jitter asks).
  const double nearest = 1.0 + 2.0 * std::sqrt(3.0) * c.discretization.jitter;
  q.preconditioner_radius = s.positive("preconditioner_radius", std::max(2.0, nearest));
  if (q.preconditioner_radius < nearest)
    s.fail(
        "preconditioner_radius",
        fmt::format("expected a number of lattice spacings >= {:.4g} (the nearest neighbours{}), "
                    "got {}",
                    nearest,
                    c.discretization.jitter > 0
                        ? fmt::format(" at discretization.jitter {}: 1 + 2 sqrt(3) jitter",
                                      c.discretization.jitter)
                        : std::string(),
                    q.preconditioner_radius));
  if (q.method != "newton_krylov" && s.has("preconditioner_radius"))
    s.fail("preconditioner_radius", "applies to method newton_krylov only");
    // After the checks of its keys, so that those read the same in every build.
#ifndef PERIDOT_HAVE_PETSC
  if (q.method == "newton_krylov")
    s.fail("method",
           "newton_krylov needs a build with PETSc, and this one has none (Debian: "
           "libpetsc-real-dev, then configure with -DPERIDOT_PETSC=ON): use newton or relaxation");
#endif
  q.linear_solver = s.string("linear_solver", "ldlt");
  if (q.linear_solver != "ldlt" && q.linear_solver != "cg")
    s.fail("linear_solver", fmt::format("expected 'ldlt' or 'cg', got '{}'{}", q.linear_solver,
                                        did_you_mean(q.linear_solver, {"ldlt", "cg"})));
  q.tolerance = s.positive("tolerance", 1e-6);
  if (q.tolerance >= 1)
    s.fail("tolerance", fmt::format("expected a value < 1, got {}", q.tolerance));
  q.max_iterations = s.integer("max_iterations", 0, 1);
  q.max_break_passes = s.integer("max_break_passes", 100, 1);
  q.density_factor = s.positive("density_factor", 1.5);
  // Keys of the other method would be ignored: refuse them.
  if (q.method != "newton" && s.has("linear_solver"))
    s.fail("linear_solver", "applies to method newton only");
  if (q.method != "relaxation" && s.has("density_factor"))
    s.fail("density_factor", "applies to method relaxation only");
  if (s.has("break_during_relaxation")) {
    q.break_during_relaxation = s.positive("break_during_relaxation", 1e-3);
    if (q.break_during_relaxation >= 1)
      s.fail("break_during_relaxation",
             fmt::format("expected a relative residual < 1, got {}", q.break_during_relaxation));
    if (q.method != "relaxation")
      s.fail("break_during_relaxation", "applies to method relaxation only");
  }
  if (s.has("break_during_newton")) {
    q.break_during_newton = s.positive("break_during_newton", 1e-3);
    if (q.break_during_newton >= 1)
      s.fail("break_during_newton",
             fmt::format("expected a relative residual < 1, got {}", q.break_during_newton));
    if (q.method == "relaxation")
      s.fail("break_during_newton",
             "applies to methods newton and newton_krylov only (relaxation has "
             "break_during_relaxation)");
  }
  const std::string on_failure = s.string("on_failure", "stop");
  if (on_failure != "stop" && on_failure != "continue")
    s.fail("on_failure", fmt::format("expected 'stop' or 'continue', got '{}'{}", on_failure,
                                     did_you_mean(on_failure, {"stop", "continue"})));
  q.stop_on_failure = on_failure == "stop";
  bool displacement = false;
  for (const auto& bc : c.boundary_conditions) {
    if (bc.kind == BoundaryCondition::Kind::Velocity)
      throw InputError(bc.loc,
                       "a quasi-static run prescribes displacements, not velocities: give "
                       "'displacement' as a function of the load parameter t");
    displacement |= bc.kind == BoundaryCondition::Kind::Displacement;
  }
  for (const auto& ic : c.initial_conditions)
    if (ic.kind == InitialCondition::Kind::Velocity)
      throw InputError(ic.loc, "a quasi-static run has no velocity: give no initial velocity");
  if (!displacement)
    throw InputError(s.loc(),
                     "a quasi-static run needs at least one prescribed displacement "
                     "(boundary_conditions with 'displacement'): without one the body is free "
                     "to move as a rigid body and no load is applied");
}

}  // namespace

void read_solver(const MapReader& top, Config& c) {
  MapReader s =
      top.map("solver", {"type", "final_time", "time_step", "steps", "safety_factor",
                         "allow_unstable_time_step", "method", "tolerance", "max_iterations",
                         "max_break_passes", "linear_solver", "density_factor", "on_failure",
                         "break_during_relaxation", "break_during_newton", "preconditioner",
                         "preconditioner_radius"});
  c.solver.loc = s.loc();
  c.solver.type = s.string("type", "explicit");
  if (c.solver.type != "explicit" && c.solver.type != "quasi_static")
    s.fail("type",
           fmt::format("unknown solver type '{}'{}; known: explicit, quasi_static", c.solver.type,
                       did_you_mean(c.solver.type, {"explicit", "quasi_static"})));
  if (c.solver.type == "quasi_static") {
    parse_quasi_static(s, c);
  } else {
    for (const char* k :
         {"method", "tolerance", "max_iterations", "max_break_passes", "linear_solver",
          "density_factor", "on_failure", "break_during_relaxation", "break_during_newton",
          "preconditioner", "preconditioner_radius"})
      if (s.has(k)) s.fail(k, "applies to solver type quasi_static only");
    c.solver.final_time = s.optional_positive("final_time");
    c.solver.time_step = s.optional_positive("time_step");
    c.solver.steps = s.optional_integer("steps", 1);
    c.solver.final_time_loc = s.loc("final_time");
    c.solver.time_step_loc = s.loc("time_step");
    c.solver.steps_loc = s.loc("steps");
    c.solver.safety_factor = s.positive("safety_factor", 0.8);
    if (s.has("allow_unstable_time_step") &&
        (!s.value("allow_unstable_time_step").IsScalar() ||
         !YAML::convert<bool>::decode(s.value("allow_unstable_time_step"),
                                      c.solver.allow_unstable_time_step)))
      s.fail("allow_unstable_time_step", "expected true or false");
    s.record("allow_unstable_time_step", YAML::Node(c.solver.allow_unstable_time_step));
    if (c.solver.safety_factor > 1.0)
      s.fail("safety_factor",
             fmt::format("expected a value in (0, 1], got {}", c.solver.safety_factor));
    const int given =
        (c.solver.final_time ? 1 : 0) + (c.solver.time_step ? 1 : 0) + (c.solver.steps ? 1 : 0);
    if (!c.solver.final_time && !(c.solver.time_step && c.solver.steps))
      throw InputError(s.loc(),
                       "give final_time (with optional time_step or steps), or "
                       "time_step and steps");
    if (given == 3)
      throw InputError(s.loc(),
                       "final_time, time_step and steps together over-determine the "
                       "run: give two of them at most");
  }
}

}  // namespace peridot::config::deck
