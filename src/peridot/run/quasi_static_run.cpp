#include "peridot/run/quasi_static_run.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <nlohmann/json.hpp>

#include "peridot/core/timer.hpp"
#include "peridot/model/energy.hpp"
#include "peridot/output/history.hpp"
#include "peridot/output/vtu.hpp"
#include "peridot/parallel/comm.hpp"
#include "peridot/run/divergence.hpp"
#include "peridot/run/fragment_output.hpp"
#include "peridot/run/frame.hpp"
#include "peridot/run/node_set_history.hpp"
#include "peridot/run/run_record.hpp"
#include "peridot/run/simulation.hpp"
#include "peridot/solver/quasi_static.hpp"
#include "peridot/version.hpp"

namespace peridot {

QuasiStaticOptions quasi_static_options(const config::Solver& sc, long steps) {
  QuasiStaticOptions opts;
  using Method = QuasiStaticOptions::Method;
  // Under mpirun, newton is the distributed newton_krylov (Eigen's solvers are serial).
  opts.method = sc.method == "newton_krylov" || (sc.method == "newton" && par::distributed())
                    ? Method::NewtonKrylov
                : sc.method == "newton" ? Method::Newton
                                        : Method::Relaxation;
  opts.krylov.preconditioner = sc.preconditioner == "bjacobi"
                                   ? KrylovOptions::Preconditioner::BlockJacobi
                                   : KrylovOptions::Preconditioner::Gamg;
  opts.krylov.radius_spacings = sc.preconditioner_radius;
  opts.linear =
      sc.linear_solver == "cg" ? QuasiStaticOptions::Linear::Cg : QuasiStaticOptions::Linear::Ldlt;
  opts.steps = steps;
  opts.final_time = sc.final_time.value_or(1.0);
  opts.tolerance = sc.tolerance;
  opts.max_iterations = sc.max_iterations;
  opts.max_break_passes = sc.max_break_passes;
  opts.break_during_relaxation = sc.break_during_relaxation;
  opts.break_during_newton = sc.break_during_newton;
  opts.density_factor = sc.density_factor;
  return opts;
}

QuasiStaticSolver quasi_static_solver(Problem& prob, const QuasiStaticOptions& opts) {
  return QuasiStaticSolver(
      prob.model, prob.loads, prob.pairs,
      [&prob](const ForceCall& call, const std::vector<double>* b) {
        prob.compute_forces(call, b);
      },
      opts);
}

int run_quasi_static(const config::Config& cfg, Problem& prob, const std::filesystem::path& dir,
                     const RunMessages& msg, double setup_seconds,
                     std::unique_ptr<CheckpointIn> ck) {
  Stopwatch wall;
  Model& m = prob.model;
  const auto& sc = cfg.solver;
  QuasiStaticSolver solver = quasi_static_solver(prob, quasi_static_options(sc, prob.steps));
  const QuasiStaticOptions& opts = solver.options();
  // What runs (run.json's method): under mpirun, newton is newton_krylov.
  const bool krylov = opts.method == QuasiStaticOptions::Method::NewtonKrylov;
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
  if (cfg.output.fragments_every > 0) FragmentOutput::append_columns(cols);
  // A continued run: history.csv and the frames trimmed to the checkpoint's step first.
  Continuation cont;
  if (ck) cont = begin_continuation(*ck, dir, prob.steps, cols, "load step", "");
  output::HistoryWriter history(dir / "history.csv", cols, ck != nullptr);
  FrameWriter frames(m, dir, false);
  frames.set_formats(cfg.output.vtu, cfg.output.exodus, cols);
  // Fragments (output.fragments): the frames' field, the tables, the history columns.
  const std::unique_ptr<FragmentOutput> frag = FragmentOutput::for_run(m, dir, cfg.output, frames);
  if (ck) frames.resume(cont.frames, cont.position.exodus_steps);
  const std::size_t broken_at_start = prob.global_precracked_bonds;

  long last_frame = -1;   // the step of the last frame written
  long history_rows = 0;  // rows written
  // The history columns' values after load step s (collective).
  auto history_values = [&](long s, const LoadStepReport& rep) {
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
    if (frag) frag->append_values(s, row);
    return row;
  };
  auto write_frame = [&](long s, const LoadStepReport& rep) {
    if (frag) frag->compute(s);
    frames.write(s, solver.time(), [&] { return history_values(s, rep); });
    last_frame = s;
  };
  auto write_history = [&](long s, const LoadStepReport& rep) {
    ++history_rows;
    history.row(history_values(s, rep));
  };
  auto describe = [&](long s, const LoadStepReport& rep) {
    return fmt::format(
        "load step {}/{}  t = {:.6g}  iterations {}  residual {:.3g}{}  break passes {}{}{}  "
        "broken bonds {}",
        s, opts.steps, solver.time(), rep.iterations, rep.residual,
        rep.converged ? "" : " (NOT CONVERGED)", rep.break_passes,
        rep.break_capped ? " (capped)" : "",
        rep.newton_breaks > 0 ? fmt::format(" (+{} in Newton)", rep.newton_breaks) : "",
        count_broken(m) - broken_at_start);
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
      msg.line(fmt::format(
          "warning: load step {}: bonds were still breaking after max_break_passes = {} "
          "passes ({} re-solves{}); any bonds still past their critical stretch are left to the "
          "next step",
          s, opts.max_break_passes, rep.break_passes,
          rep.newton_breaks > 0
              ? fmt::format(", {} Newton iterates that broke bonds", rep.newton_breaks)
              : ""));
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
    write_frame(s, r);
    write_history(s, r);
    const std::string message = divergence_message(*node, prob, cfg, s, solver.time(), "");
    nlohmann::ordered_json j;
    j["status"] = "diverged";
    j["version"] = kVersion;
    j["deck"] = cfg.file;
    j["solver"] = "quasi_static";
    j["method"] = krylov ? "newton_krylov" : sc.method;
    j["dimension"] = cfg.discretization.dimension;
    j["nodes"] = prob.global_nodes;
    j["bonds"] = prob.global_bonds;
    j["steps"] = s;
    j["final_time"] = solver.time();
    j["diverged"] = divergence_record(node, prob, cfg, s, solver.time(), last_finite);
    j["error"] = message;
    j["threads"] = omp_get_max_threads();
    j["ranks"] = par::size();
    add_model_record(j, cfg, prob);
    if (par::is_root()) output::write_atomically(dir / "run.json", j.dump(2) + "\n");
    throw RunFailure(message, true);
  };
  // Checkpoints (run/checkpoint.hpp): the state after load step s, with the outputs so far.
  const double checkpoint_seconds = 60.0 * cfg.output.checkpoint_wall_minutes;
  Stopwatch since_checkpoint;
  std::string last_checkpoint;
  auto write_checkpoint = [&](long s) {
    Stopwatch sw;
    CheckpointOut out(cfg, prob, "quasi_static", s, solver.time());
    save_problem(out, prob);
    const QuasiStaticSolver::Saved sv = solver.saved();
    out.number("solver/time", sv.time);
    out.integer("solver/step", sv.step);
    out.number("solver/external_work", sv.external_work);
    out.number("solver/peak_reaction", sv.peak_reaction);
    out.nodes("solver/u_last", sv.u_last.data(), 3);
    out.integer("solver/has_lambda", sv.lambda.empty() ? 0 : 1);
    if (!sv.lambda.empty()) out.nodes("solver/lambda", sv.lambda.data(), 1);
    out.dofs("solver/reaction", sv.reaction);
    // Newton's kept factorisation (one process only): the state it was computed at.
    out.integer("solver/has_factor", sv.factor_u.empty() ? 0 : 1);
    if (!sv.factor_u.empty()) {
      out.nodes("solver/factor_u", sv.factor_u.data(), 3);
      out.bonds("solver/factor_intact", sv.factor_intact);
    }
    out.integer("run/total_iterations", total_iterations);
    out.integer("run/fallbacks", fallbacks);
    std::vector<double> failed_steps(failed.begin(), failed.end());
    out.values("run/unconverged_steps", failed_steps);
    save_position(out, {last_frame, history_rows, frames.frames(), frames.exodus_steps()});
    last_checkpoint = out.save(dir, cfg.output.checkpoint_keep).string();
    since_checkpoint.reset();
    msg.log(
        fmt::format("checkpoint at load step {}: {} ({:.2f} s)", s, last_checkpoint, sw.seconds()));
  };

  long first = 1;
  if (ck) {
    restore_problem(*ck, prob);
    QuasiStaticSolver::Saved sv;
    sv.time = ck->number("solver/time");
    sv.step = static_cast<long>(ck->integer("solver/step"));
    sv.external_work = ck->number("solver/external_work");
    sv.peak_reaction = ck->number("solver/peak_reaction");
    sv.u_last.resize(3 * m.num_local());
    ck->nodes("solver/u_last", sv.u_last.data(), 3);
    sv.u_last.resize(3 * m.num_nodes);
    if (ck->integer("solver/has_lambda")) {
      sv.lambda.resize(m.num_local());
      ck->nodes("solver/lambda", sv.lambda.data(), 1);
      sv.lambda.resize(m.num_nodes);
    }
    sv.reaction = ck->dofs("solver/reaction");
    if (ck->integer("solver/has_factor")) {
      sv.factor_u.resize(3 * m.num_local());
      ck->nodes("solver/factor_u", sv.factor_u.data(), 3);
      sv.factor_intact = ck->bond_bytes("solver/factor_intact");
    }
    solver.restore(sv);
    total_iterations = ck->integer("run/total_iterations");
    fallbacks = ck->integer("run/fallbacks");
    for (double f : ck->values("run/unconverged_steps")) failed.push_back(static_cast<long>(f));
    last_frame = cont.position.last_frame;
    history_rows = cont.position.history_rows;
    first = ck->step() + 1;
    for (const auto& note : cont.notes) msg.line(note);
    ck.reset();
  } else {
    report(0, rep);
    check_finite(0, rep);
    write_frame(0, rep);
    write_history(0, rep);
    if (frag) frag->write_table(0);
  }
  const long restarted_at = first - 1;

  Stopwatch loop;
  long done = restarted_at;
  bool interrupted = false, stopped = !rep.converged && sc.stop_on_failure && !restarted_at;
  long next_milestone = std::max(1L, steps / 10);
  while (next_milestone < first) next_milestone += std::max(1L, steps / 10);
  for (long s = first; s <= steps && !stopped; ++s) {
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
    if (fields_due || stopped) write_frame(s, rep);
    if (history_due || !rep.converged) write_history(s, rep);
    if (frag && frag->due(s, steps)) frag->write_table(s);
    const bool milestone = s >= next_milestone || s == steps;
    if (milestone) next_milestone += std::max(1L, steps / 10);
    msg.progress(describe(s, rep) + fmt::format("  wall {:.1f} s", loop.seconds()), milestone);
    const bool stop = par::any(g_stop_requested.load()) && !stopped;
    bool wall_due = checkpoint_seconds > 0 && since_checkpoint.seconds() >= checkpoint_seconds;
    if (par::distributed()) wall_due = par::any(par::is_root() && wall_due);  // rank 0's clock
    if (!stopped && (stop || wall_due ||
                     (cfg.output.checkpoint_every > 0 && s % cfg.output.checkpoint_every == 0) ||
                     (s == steps && cfg.output.checkpoints())))
      write_checkpoint(s);
    if (stop) {
      interrupted = s != steps;
      if (interrupted) {
        if (!fields_due) write_frame(s, rep);
        if (!history_due) write_history(s, rep);
      }
      break;
    }
  }
  frames.finish();  // the Exodus file closed, checked
  const double loop_seconds = par::max(loop.seconds());
  const std::size_t broken_now = count_broken(m) - broken_at_start;
  const double peak = par::max(static_cast<double>(peak_memory_bytes()));
  msg.line(
      fmt::format("{} {} load steps in {:.1f} s ({} solver iterations{}{})",
                  interrupted ? "interrupted after"
                  : stopped   ? "stopped after"
                              : "done:",
                  done - restarted_at, loop_seconds, total_iterations,
                  krylov ? fmt::format(", {} Krylov iterations", solver.linear_iterations()) : "",
                  fallbacks ? fmt::format(", {} Newton fallbacks", fallbacks) : ""));
  if (interrupted)
    msg.line(fmt::format("checkpoint: {}; continue with: peridot run {} --resume {}",
                         last_checkpoint, cfg.file, dir.string()));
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
  // What ran: under mpirun, newton is newton_krylov.
  j["method"] = krylov ? "newton_krylov" : sc.method;
  j["dimension"] = cfg.discretization.dimension;
  if (auto per = periodic_record(prob); !per.is_null()) j["periodic"] = per;
  j["nodes"] = prob.global_nodes;
  j["bonds"] = prob.global_bonds;
  j["precracked_bonds"] = prob.global_precracked_bonds;
  j["broken_bonds"] = broken_now;
  j["steps"] = done;
  j["final_time"] = solver.time();
  j["solver_iterations"] = total_iterations;
  j["newton_fallbacks"] = fallbacks;
  if (krylov) j["krylov_iterations"] = solver.linear_iterations();
  j["unconverged_steps"] = failed;
  j["setup_seconds"] = setup_seconds;
  j["loop_seconds"] = loop_seconds;
  j["wall_seconds"] = setup_seconds + wall.seconds();
  j["peak_memory_bytes"] = peak;  // the largest rank's
  j["threads"] = omp_get_max_threads();
  j["ranks"] = par::size();
  if (restarted_at > 0) j["restarted_at_step"] = restarted_at;
  if (!last_checkpoint.empty()) j["checkpoint"] = last_checkpoint;
  add_model_record(j, cfg, prob);
  if (par::is_root()) output::write_atomically(dir / "run.json", j.dump(2) + "\n");
  return interrupted ? 130 : stopped ? 3 : 0;
}

}  // namespace peridot
