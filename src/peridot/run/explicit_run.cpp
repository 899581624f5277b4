// The explicit run (solver type explicit): velocity Verlet steps, with frames, history rows,
// fragment tables and checkpoints when due, progress, run.json.
#include "peridot/run/explicit_run.hpp"

#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "peridot/model/energy.hpp"
#include "peridot/output/file.hpp"
#include "peridot/output/history.hpp"
#include "peridot/output/vtu.hpp"
#include "peridot/parallel/comm.hpp"
#include "peridot/run/divergence.hpp"
#include "peridot/run/fragment_output.hpp"
#include "peridot/run/frame.hpp"
#include "peridot/run/node_set_history.hpp"
#include "peridot/run/run_record.hpp"
#include "peridot/run/simulation.hpp"
#include "peridot/solver/explicit.hpp"
#include "peridot/version.hpp"

namespace peridot {

namespace fs = std::filesystem;

namespace {

// History columns of contact and bodies: contact_energy (with contact or surfaces),
// friction_work (with a friction coefficient above 0), per surface the force the nodes exert on
// it, per block its centre-of-mass motion, per rigid block its angular velocity and the
// resultant force on it.
const char* const kXyz[] = {"x", "y", "z"};
void append_motion_columns(std::vector<std::string>& cols, const Problem& p) {
  if (p.contact) {
    cols.push_back("contact_energy");
    if (p.contact->friction()) cols.push_back("friction_work");
    for (const auto& s : p.contact->surfaces())
      for (const char* c : kXyz) cols.push_back(fmt::format("{}_force_{}", s.name, c));
  }
  for (const auto& b : p.model.blocks)
    for (const char* q : {"position", "velocity", "acceleration"})
      for (const char* c : kXyz) cols.push_back(fmt::format("{}_com_{}_{}", b.name, q, c));
  if (p.rigid)
    for (std::size_t b : p.rigid_block_indices())
      for (const char* q : {"angular_velocity", "force"})
        for (const char* c : kXyz)
          cols.push_back(fmt::format("{}_{}_{}", p.model.blocks[b].name, q, c));
}
void append_motion_values(std::vector<double>& row, const Problem& p) {
  if (p.contact) {
    row.push_back(p.contact->energy());
    if (p.contact->friction()) row.push_back(p.contact->friction_work());
    for (const auto& s : p.contact->surfaces())
      for (int c = 0; c < 3; ++c) row.push_back(s.force[c]);
  }
  for (const auto& b : p.model.blocks) {
    const rigid::BlockMotion bm = rigid::block_motion(p.model, b);
    for (const Vec3& q : {bm.position, bm.velocity, bm.acceleration})
      for (int c = 0; c < 3; ++c) row.push_back(q[c]);
  }
  if (p.rigid)
    for (const auto& body : p.rigid->bodies()) {
      const Vec3 w = body.angular_velocity();
      for (int c = 0; c < 3; ++c) row.push_back(w[c]);
      for (int c = 0; c < 3; ++c) row.push_back(body.force[c]);
    }
}

}  // namespace

std::string human_seconds(double s) {
  if (!(s < 1e3 * 365.25 * 86400)) return fmt::format("{:.3g} years", s / (365.25 * 86400));
  if (s >= 100 * 86400) return fmt::format("{:.0f} days", s / 86400);
  if (s < 60) return fmt::format("{:.1f} s", s);
  if (s < 3600) return fmt::format("{}m{:02}s", static_cast<int>(s / 60), static_cast<int>(s) % 60);
  return fmt::format("{}h{:02}m", static_cast<int>(s / 3600), static_cast<int>(s / 60) % 60);
}

int run_explicit(const config::Config& cfg, Problem& problem, const fs::path& dir,
                 const RunMessages& msg, const Stopwatch& wall, int threads,
                 std::unique_ptr<CheckpointIn> ck) {
  Problem* prob = &problem;
  Model& m = prob->model;
  // History columns.
  std::vector<std::string> cols = {
      "step",          "time",        "kinetic_energy", "strain_energy", "dissipated_energy",
      "external_work", "broken_bonds"};
  if (m.blocks.size() > 1)
    for (const auto& b : m.blocks) cols.push_back(b.name + "_broken_bonds");
  for (const auto& ns : prob->node_sets)
    for (const char* q : {"force", "disp"})
      for (const char* c : {"x", "y", "z"}) cols.push_back(fmt::format("{}_{}_{}", ns.name, q, c));
  append_motion_columns(cols, *prob);
  if (cfg.output.fragments_every > 0) FragmentOutput::append_columns(cols);
  // A continued run: history.csv and the frames trimmed to the checkpoint's step first.
  Continuation cont;
  if (ck) cont = begin_continuation(*ck, dir, prob->steps, cols, "step", " s");
  output::HistoryWriter history(dir / "history.csv", cols, ck != nullptr);
  FrameWriter frames(m, dir, true);
  frames.set_formats(cfg.output.vtu, cfg.output.exodus, cols);
  // Fragments (output.fragments): the frames' field, the tables, the history columns.
  const std::unique_ptr<FragmentOutput> frag = FragmentOutput::for_run(m, dir, cfg.output, frames);
  if (ck) frames.resume(cont.frames, cont.position.exodus_steps);

  ExplicitSolver solver(
      m, prob->loads,
      [&](bool energy, const std::vector<double>* b) { prob->compute_forces(energy, b); },
      prob->time_step);
  solver.set_rigid(prob->rigid.get());
  const double setup_seconds = wall.seconds();
  const double setup_peak = static_cast<double>(peak_memory_bytes());  // this rank's, so far

  const long steps = prob->steps;
  const long fields_every = cfg.output.fields_every, history_every = cfg.output.history_every;
  auto due = [&](long s) { return s == steps || s % fields_every == 0 || s % history_every == 0; };
  const std::size_t broken_at_start = prob->global_precracked_bonds;
  const std::vector<std::size_t> block_broken_at_start = count_broken_per_block(m);

  long last_frame = -1;   // the step of the last frame written
  long history_rows = 0;  // rows written (those of a stopped run's last step too)
  // The history columns' values at step s (collective).
  auto history_values = [&](long s) {
    // One scan of the bonds gives the per-block counts and their total (blocks cover the nodes).
    const auto per_block = count_broken_per_block(m);
    std::size_t broken = 0;
    for (std::size_t n : per_block) broken += n;
    std::vector<double> row = {
        static_cast<double>(s),
        solver.time(),
        kinetic_energy(m),
        strain_energy(m),
        dissipated_energy(m),
        solver.external_work() + (prob->contact ? prob->contact->surface_work() : 0.0),
        static_cast<double>(broken - broken_at_start)};
    if (m.blocks.size() > 1)
      for (std::size_t b = 0; b < per_block.size(); ++b)
        row.push_back(static_cast<double>(per_block[b] - block_broken_at_start[b]));
    for (const auto& ns : prob->node_sets) append_node_set_values(row, m, ns);
    append_motion_values(row, *prob);
    if (frag) frag->append_values(s, row);
    return row;
  };
  auto write_frame = [&](long s) {
    if (frag) frag->compute(s);
    frames.write(s, solver.time(), [&] { return history_values(s); });
    last_frame = s;
  };
  auto write_history = [&](long s) {
    ++history_rows;
    history.row(history_values(s));
  };

  // A state that is not finite ends the run at that step (run/divergence.hpp): the frame and
  // history row of that step follow the last finite ones, run.json says "diverged", and every
  // rank throws the same RunFailure (exit status 1).
  auto diverge = [&](long s, bool energy_done) {
    const long last_finite = last_frame;
    const auto node = first_non_finite(m, true);
    if (!energy_done) prob->compute_forces(true, &solver.body_force());
    write_frame(s);
    write_history(s);
    const std::string message =
        node ? divergence_message(*node, *prob, cfg, s, solver.time(), "s")
             : fmt::format("the run diverged at step {} (t = {:.6g} s)", s, solver.time());
    nlohmann::ordered_json j;
    j["status"] = "diverged";
    j["version"] = kVersion;
    j["deck"] = cfg.file;
    j["dimension"] = cfg.discretization.dimension;
    j["nodes"] = prob->global_nodes;
    j["bonds"] = prob->global_bonds;
    j["stable_time_step"] = prob->stable_time_step;
    j["time_step"] = prob->time_step;
    j["steps"] = s;
    j["final_time"] = solver.time();
    j["diverged"] = divergence_record(node, *prob, cfg, s, solver.time(), last_finite);
    j["error"] = message;
    j["threads"] = threads;
    j["ranks"] = par::size();
    add_model_record(j, cfg, *prob);
    if (par::is_root()) output::write_atomically(dir / "run.json", j.dump(2) + "\n");
    throw RunFailure(message, true);
  };

  // Checkpoints (run/checkpoint.hpp): the state at the end of step s, with the outputs so far.
  const double checkpoint_seconds = 60.0 * cfg.output.checkpoint_wall_minutes;
  Stopwatch since_checkpoint;
  std::string last_checkpoint;
  auto write_checkpoint = [&](long s) {
    Stopwatch sw;
    CheckpointOut out(cfg, *prob, "explicit", s, solver.time());
    save_problem(out, *prob);
    const ExplicitSolver::Saved sv = solver.saved();
    out.number("solver/time", sv.time);
    out.integer("solver/step", sv.step);
    out.number("solver/external_work", sv.external_work);
    out.dofs("solver/dof_work", sv.dof_work);
    save_position(out, {last_frame, history_rows, frames.frames(), frames.exodus_steps()});
    last_checkpoint = out.save(dir, cfg.output.checkpoint_keep).string();
    since_checkpoint.reset();
    msg.log(fmt::format("checkpoint at step {}: {} ({:.2f} s)", s, last_checkpoint, sw.seconds()));
  };

  try {
    solver.initialize(true);
  } catch (const NonFiniteValue& e) {
    throw e.at_step(0);
  }
  long first = 1;
  if (ck) {
    // The state at t = 0 is in place (mass properties, contact, the materials' setup); the
    // checkpoint's replaces what has changed since.
    restore_problem(*ck, *prob);
    solver.restore({ck->number("solver/time"), static_cast<long>(ck->integer("solver/step")),
                    ck->number("solver/external_work"), ck->dofs("solver/dof_work")});
    if (solver.step_count() != ck->step())
      throw InputError(fmt::format("checkpoint '{}' is damaged: step {} holds the state of step {}",
                                   ck->path().string(), ck->step(), solver.step_count()));
    last_frame = cont.position.last_frame;
    history_rows = cont.position.history_rows;
    first = ck->step() + 1;
    for (const auto& note : cont.notes) msg.line(note);
    ck.reset();
  } else {
    if (par::any(!solver.finite())) diverge(0, true);
    write_frame(0);
    write_history(0);
    if (frag) frag->write_table(0);
  }
  const long restarted_at = first - 1;

  Stopwatch loop;
  double last_print = -1;
  long next_milestone = std::max(1L, steps / 10);
  while (next_milestone < first) next_milestone += std::max(1L, steps / 10);
  long done = restarted_at;
  bool interrupted = false;
  for (long s = first; s <= steps; ++s) {
    const bool need = due(s);
    try {
      solver.step(need);
    } catch (const NonFiniteValue& e) {
      throw e.at_step(s);
    }
    done = s;
    const double t = loop.seconds();
    const bool milestone = s >= next_milestone || s == steps;
    if (milestone) next_milestone += std::max(1L, steps / 10);
    bool print = milestone || t - last_print > 0.25;
    bool stop = g_stop_requested.load();
    bool bad = !solver.finite();
    bool wall_due = checkpoint_seconds > 0 && since_checkpoint.seconds() >= checkpoint_seconds;
    if (par::distributed()) {
      // Every rank takes rank 0's clock, stops at the same step when any rank is asked to, and
      // learns whether any rank's state turned non-finite: one collective per step.
      const auto flags =
          par::sum(std::vector<std::uint64_t>{stop ? 1u : 0u, par::is_root() && print ? 1u : 0u,
                                              bad ? 1u : 0u, par::is_root() && wall_due ? 1u : 0u});
      stop = flags[0] > 0;
      print = milestone || flags[1] > 0;
      bad = flags[2] > 0;
      wall_due = flags[3] > 0;
    }
    if (bad) diverge(s, need);
    if (s % fields_every == 0 || s == steps) write_frame(s);
    if (s % history_every == 0 || s == steps) write_history(s);
    if (frag && frag->due(s, steps)) frag->write_table(s);
    // A stopped run always leaves a checkpoint; before the frame of its stop (below), whose
    // extra force evaluation would advance the state.
    if (stop || wall_due ||
        (cfg.output.checkpoint_every > 0 && s % cfg.output.checkpoint_every == 0) ||
        (s == steps && cfg.output.checkpoints()))
      write_checkpoint(s);
    if (print) {
      last_print = t;
      const double eta = t / static_cast<double>(s - restarted_at) * static_cast<double>(steps - s);
      msg.progress(fmt::format("step {}/{}  t = {:.4e} s  wall {}  eta {}  broken bonds {}", s,
                               steps, solver.time(), human_seconds(t), human_seconds(eta),
                               count_broken(m) - broken_at_start),
                   milestone);
    }
    if (stop) {
      interrupted = s != steps;
      if (interrupted) {
        // Leave the state where the run stopped: a frame and a history row for this step,
        // unless the schedule has just written them.
        if (!due(s)) prob->compute_forces(true, &solver.body_force());
        if (s % fields_every != 0) write_frame(s);
        if (s % history_every != 0) write_history(s);
      }
      break;
    }
  }
  frames.finish();  // the Exodus file closed, checked
  const double loop_seconds = par::max(loop.seconds());
  const double rate = loop_seconds > 0 ? static_cast<double>(prob->global_bonds) *
                                             static_cast<double>(done - restarted_at) / loop_seconds
                                       : 0.0;
  const int workers = threads * par::size();
  msg.line(fmt::format("{} {} steps in {} ({:.3g} bond updates/s, {:.3g} per thread)",
                       interrupted ? "interrupted after" : "done:", done - restarted_at,
                       human_seconds(loop_seconds), rate, rate / workers));
  if (interrupted)
    msg.line(fmt::format("checkpoint: {}; continue with: peridot run {} --resume {}",
                         last_checkpoint, cfg.file, dir.string()));
  const std::size_t broken_now = count_broken(m) - broken_at_start;
  const double peak = static_cast<double>(peak_memory_bytes());
  const double peak_max = par::max(peak);
  const auto peak_sum = par::sum(static_cast<std::uint64_t>(peak));
  const std::size_t ghosts = par::sum(std::uint64_t{m.num_ghosts});

  nlohmann::ordered_json j;
  j["status"] = interrupted ? "interrupted" : "complete";
  j["version"] = kVersion;
  j["deck"] = cfg.file;
  j["dimension"] = cfg.discretization.dimension;
  if (auto per = periodic_record(*prob); !per.is_null()) j["periodic"] = per;
  j["nodes"] = prob->global_nodes;
  j["bonds"] = prob->global_bonds;
  j["precracked_bonds"] = prob->global_precracked_bonds;
  j["broken_bonds"] = broken_now;
  j["stable_time_step"] = prob->stable_time_step;
  j["time_step"] = prob->time_step;
  j["steps"] = done;
  j["final_time"] = solver.time();
  j["setup_seconds"] = setup_seconds;
  j["loop_seconds"] = loop_seconds;
  j["wall_seconds"] = wall.seconds();
  j["bond_updates_per_second"] = rate;
  j["peak_memory_bytes"] = peak_max;  // the largest rank's
  j["threads"] = threads;             // per rank
  j["ranks"] = par::size();
  // The largest rank's peak RSS at the end of setup.
  j["setup_peak_memory_bytes"] = par::max(setup_peak);
  if (restarted_at > 0) j["restarted_at_step"] = restarted_at;
  if (!last_checkpoint.empty()) j["checkpoint"] = last_checkpoint;
  if (par::distributed()) {
    j["peak_memory_bytes_all_ranks"] = peak_sum;
    j["ghost_nodes"] = ghosts;
    // The largest rank's setup held this many nodes at once (every node, unless its region).
    j["setup_nodes_held"] =
        static_cast<std::uint64_t>(par::max(static_cast<double>(prob->setup_nodes_held)));
  }
  if (prob->contact && prob->contact->node_contact()) {
    const auto& st = prob->contact->stats();
    j["contact_searches"] = st.searches;
    j["contact_search_seconds"] = st.search_seconds;
    j["contact_force_seconds"] = st.force_seconds;
    j["contact_candidate_pairs"] = st.candidate_pairs;
  }
  add_model_record(j, cfg, *prob);
  if (par::is_root()) output::write_atomically(dir / "run.json", j.dump(2) + "\n");
  return interrupted ? 130 : 0;
}

}  // namespace peridot
