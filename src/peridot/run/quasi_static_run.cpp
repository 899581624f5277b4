#include "peridot/run/quasi_static_run.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <nlohmann/json.hpp>

#include "peridot/core/timer.hpp"
#include "peridot/output/history.hpp"
#include "peridot/output/vtu.hpp"
#include "peridot/parallel/comm.hpp"
#include "peridot/run/divergence.hpp"
#include "peridot/run/frame.hpp"
#include "peridot/run/node_set_history.hpp"
#include "peridot/run/simulation.hpp"
#include "peridot/solver/explicit.hpp"
#include "peridot/solver/quasi_static.hpp"
#include "peridot/version.hpp"

namespace peridot {

QuasiStaticOptions quasi_static_options(const config::Solver& sc, long steps) {
  QuasiStaticOptions opts;
  opts.method = sc.method == "newton" ? QuasiStaticOptions::Method::Newton
                                      : QuasiStaticOptions::Method::Relaxation;
  opts.linear =
      sc.linear_solver == "cg" ? QuasiStaticOptions::Linear::Cg : QuasiStaticOptions::Linear::Ldlt;
  opts.steps = steps;
  opts.final_time = sc.final_time.value_or(1.0);
  opts.tolerance = sc.tolerance;
  opts.max_iterations = sc.max_iterations;
  opts.max_break_passes = sc.max_break_passes;
  opts.break_during_relaxation = sc.break_during_relaxation;
  opts.density_factor = sc.density_factor;
  return opts;
}

QuasiStaticSolver quasi_static_solver(Problem& prob, const QuasiStaticOptions& opts) {
  return QuasiStaticSolver(
      prob.model, prob.loads, prob.pairs,
      [&prob](bool energy, const std::vector<double>* b) { prob.compute_forces(energy, b); },
      [&prob](bool hold) { prob.hold_bonds(hold); }, opts);
}

int run_quasi_static(const config::Config& cfg, Problem& prob, const std::filesystem::path& dir,
                     const RunMessages& msg, double setup_seconds) {
  Stopwatch wall;
  Model& m = prob.model;
  const auto& sc = cfg.solver;
  QuasiStaticSolver solver = quasi_static_solver(prob, quasi_static_options(sc, prob.steps));
  const QuasiStaticOptions& opts = solver.options();
  msg.line(fmt::format("quasi-static: {} load steps to t = {:.6g}, {} (tolerance {:.3g})",
                       opts.steps, opts.final_time, sc.method, opts.tolerance));

  // Per node set: the prescribed dofs among its nodes (for the reactions).
  std::vector<std::int64_t> dof_of(3 * m.num_nodes, -1);
  for (std::size_t k = 0; k < prob.loads.dofs.size(); ++k)
    dof_of[3 * prob.loads.dofs[k].node + prob.loads.dofs[k].component] =
        static_cast<std::int64_t>(k);
  std::vector<std::string> cols = {
      "step",         "time",       "strain_energy", "dissipated_energy", "external_work",
      "broken_bonds", "iterations", "residual",      "converged",         "break_passes"};
  for (const auto& ns : prob.node_sets)
    for (const char* q : {"force", "disp", "reaction"})
      for (const char* c : {"x", "y", "z"}) cols.push_back(fmt::format("{}_{}_{}", ns.name, q, c));
  output::HistoryWriter history(dir / "history.csv", cols);
  FrameWriter frames(m, dir, false);
  const std::size_t broken_at_start = prob.global_precracked_bonds;

  long last_frame = -1;  // the step of the last frame written
  auto write_frame = [&](long s) {
    frames.write(s, solver.time());
    last_frame = s;
  };

  auto write_history = [&](long s, const LoadStepReport& rep) {
    std::vector<double> row = {static_cast<double>(s),
                               solver.time(),
                               strain_energy(m),
                               dissipated_energy(m),
                               solver.external_work(),
                               static_cast<double>(count_broken(m) - broken_at_start),
                               static_cast<double>(rep.iterations),
                               rep.residual,
                               rep.converged ? 1.0 : 0.0,
                               static_cast<double>(rep.break_passes)};
    const std::vector<double>& R = solver.reaction();
    for (const auto& ns : prob.node_sets) append_node_set_values(row, m, ns, &dof_of, &R);
    history.row(row);
  };
  auto describe = [&](long s, const LoadStepReport& rep) {
    return fmt::format(
        "load step {}/{}  t = {:.6g}  iterations {}  residual {:.3g}{}  break passes {}{}  "
        "broken bonds {}",
        s, opts.steps, solver.time(), rep.iterations, rep.residual,
        rep.converged ? "" : " (NOT CONVERGED)", rep.break_passes,
        rep.break_capped ? " (capped)" : "", count_broken(m) - broken_at_start);
  };

  const long steps = prob.steps;
  const long fields_every = cfg.output.fields_every, history_every = cfg.output.history_every;
  std::vector<long> failed;
  long total_iterations = 0, fallbacks = 0;
  auto report = [&](long s, const LoadStepReport& rep) {
    msg.log(describe(s, rep));
    total_iterations += rep.iterations;
    fallbacks += rep.fallbacks;
    if (!rep.message.empty()) msg.line(fmt::format("note: load step {}: {}", s, rep.message));
    if (rep.break_capped)
      msg.line(
          fmt::format("warning: load step {}: bonds were still breaking after "
                      "max_break_passes = {} re-solves",
                      s, opts.max_break_passes));
    if (!rep.converged) {
      failed.push_back(s);
      msg.line(
          fmt::format("{}: load step {} did not converge (relative residual {:.3g}, "
                      "tolerance {:.3g}){}",
                      sc.stop_on_failure ? "error" : "warning", s, rep.residual, opts.tolerance,
                      sc.stop_on_failure ? "; the run stops here (on_failure: stop)" : ""));
    }
  };

  LoadStepReport rep;
  try {
    rep = solver.initialize(true);
  } catch (const NonFiniteValue& e) {
    throw e.at_step(0);
  }
  // A load step whose state is not finite ends the run there (run/divergence.hpp): that step's
  // frame and history row, run.json "diverged", the same RunFailure on every rank (exit 1).
  // One scan of u and f per load step (a collective), far below an equilibrium solve's cost.
  auto check_finite = [&](long s, const LoadStepReport& r) {
    const auto node = first_non_finite(m, false);
    if (!node) return;
    const long last_finite = last_frame;
    write_frame(s);
    write_history(s, r);
    const std::string message = divergence_message(*node, prob, cfg, s, solver.time(), "");
    nlohmann::ordered_json j;
    j["status"] = "diverged";
    j["version"] = kVersion;
    j["deck"] = cfg.file;
    j["solver"] = "quasi_static";
    j["method"] = sc.method;
    j["nodes"] = prob.global_nodes;
    j["bonds"] = prob.global_bonds;
    j["steps"] = s;
    j["final_time"] = solver.time();
    j["diverged"] = divergence_record(node, prob, cfg, s, solver.time(), last_finite);
    j["error"] = message;
    j["threads"] = omp_get_max_threads();
    j["ranks"] = par::size();
    if (par::is_root()) output::write_atomically(dir / "run.json", j.dump(2) + "\n");
    throw RunFailure(message, true);
  };
  report(0, rep);
  check_finite(0, rep);
  write_frame(0);
  write_history(0, rep);

  Stopwatch loop;
  long done = 0;
  bool interrupted = false, stopped = !rep.converged && sc.stop_on_failure;
  long next_milestone = std::max(1L, steps / 10);
  for (long s = 1; s <= steps && !stopped; ++s) {
    const bool fields_due = s % fields_every == 0 || s == steps;
    const bool history_due = s % history_every == 0 || s == steps;
    try {
      rep = solver.step(true);
    } catch (const NonFiniteValue& e) {
      throw e.at_step(s);
    }
    done = s;
    report(s, rep);
    check_finite(s, rep);
    stopped = !rep.converged && sc.stop_on_failure;
    if (fields_due || stopped) write_frame(s);
    if (history_due || !rep.converged) write_history(s, rep);
    const bool milestone = s >= next_milestone || s == steps;
    if (milestone) next_milestone += std::max(1L, steps / 10);
    msg.progress(describe(s, rep) + fmt::format("  wall {:.1f} s", loop.seconds()), milestone);
    if (par::any(g_stop_requested.load()) && !stopped) {
      interrupted = s != steps;
      if (interrupted) {
        if (!fields_due) write_frame(s);
        if (!history_due) write_history(s, rep);
      }
      break;
    }
  }
  const double loop_seconds = par::max(loop.seconds());
  const std::size_t broken_now = count_broken(m) - broken_at_start;
  const double peak = par::max(static_cast<double>(peak_memory_bytes()));
  msg.line(fmt::format("{} {} load steps in {:.1f} s ({} solver iterations{})",
                       interrupted ? "interrupted after"
                       : stopped   ? "stopped after"
                                   : "done:",
                       done, loop_seconds, total_iterations,
                       fallbacks ? fmt::format(", {} Newton fallbacks", fallbacks) : ""));
  if (!failed.empty() && !sc.stop_on_failure)
    msg.line(
        fmt::format("warning: {} load step(s) did not converge (history column converged = "
                    "0); first: step {}",
                    failed.size(), failed.front()));

  nlohmann::ordered_json j;
  j["status"] = interrupted ? "interrupted" : stopped ? "not_converged" : "complete";
  j["version"] = kVersion;
  j["deck"] = cfg.file;
  j["solver"] = "quasi_static";
  j["method"] = sc.method;
  j["nodes"] = prob.global_nodes;
  j["bonds"] = prob.global_bonds;
  j["precracked_bonds"] = prob.global_precracked_bonds;
  j["broken_bonds"] = broken_now;
  j["steps"] = done;
  j["final_time"] = solver.time();
  j["solver_iterations"] = total_iterations;
  j["newton_fallbacks"] = fallbacks;
  j["unconverged_steps"] = failed;
  j["setup_seconds"] = setup_seconds;
  j["loop_seconds"] = loop_seconds;
  j["wall_seconds"] = setup_seconds + wall.seconds();
  j["peak_memory_bytes"] = peak;  // the largest rank's
  j["threads"] = omp_get_max_threads();
  j["ranks"] = par::size();
  if (par::is_root()) output::write_atomically(dir / "run.json", j.dump(2) + "\n");
  return interrupted ? 130 : stopped ? 3 : 0;
}

}  // namespace peridot
