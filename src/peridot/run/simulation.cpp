#include "peridot/run/simulation.hpp"

#include <fmt/format.h>
#include <omp.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>

#include "peridot/core/timer.hpp"
#include "peridot/model/energy.hpp"
#include "peridot/output/file.hpp"
#include "peridot/output/history.hpp"
#include "peridot/output/record.hpp"
#include "peridot/output/vtu.hpp"
#include "peridot/parallel/comm.hpp"
#include "peridot/problem/distribute.hpp"
#include "peridot/problem/limits.hpp"
#include "peridot/run/checkpoint.hpp"
#include "peridot/run/divergence.hpp"
#include "peridot/run/fragment_output.hpp"
#include "peridot/run/frame.hpp"
#include "peridot/run/node_set_history.hpp"
#include "peridot/run/quasi_static_run.hpp"
#include "peridot/run/run_record.hpp"
#include "peridot/solver/explicit.hpp"
#include "peridot/version.hpp"

namespace peridot {

std::atomic<bool> g_stop_requested{false};

namespace {

namespace fs = std::filesystem;

// Messages go to stderr and to the log file (rank 0's only in a distributed run). The log is
// written as the run goes: every line is flushed, and a write that fails is an error like any
// output's (a run whose log.txt could not be written does not end "complete").
class Reporter {
 public:
  explicit Reporter(bool quiet, std::FILE* stream = stderr)
      : quiet_(quiet || !par::is_root()), stream_(stream), tty_(isatty(fileno(stream)) != 0) {}
  // append: a continued run adds to the log of the run it continues.
  void open_log(const fs::path& p, bool append) {
    if (!par::is_root()) return;
    output::record(p);
    log_ = std::make_unique<output::OutFile>(
        p, append ? output::OutFile::Mode::Append : output::OutFile::Mode::Truncate);
    log_text(pending_);
    pending_.clear();
  }
  void line(const std::string& s) {
    end_progress();
    if (!quiet_) std::fprintf(stream_, "%s\n", s.c_str());
    if (log_)
      log_text(s + '\n');
    else
      pending_ += s + '\n';
  }
  // Progress: refreshed in place on a terminal; otherwise only lines marked `milestone`.
  void progress(const std::string& s, bool milestone) {
    if (milestone && log_) log_text(s + '\n');
    if (quiet_) return;
    if (tty_) {
      std::fprintf(stream_, "\r%s\033[K", s.c_str());
      std::fflush(stream_);
      open_progress_ = true;
    } else if (milestone) {
      std::fprintf(stream_, "%s\n", s.c_str());
    }
  }
  void end_progress() {
    if (open_progress_ && !quiet_) std::fprintf(stream_, "\n");
    open_progress_ = false;
  }
  // Text for the log only (rank 0; nothing before the log is open).
  void log_text(const std::string& s) {
    if (!log_) return;
    try {
      log_->write(s);  // unbuffered: each line is on disk when written
    } catch (...) {
      log_failed_ = true;
      throw;
    }
  }
  // The error that ends the run, for the log too (the log may be what failed: no throw).
  void log_failure(const std::string& s) {
    if (!log_ || log_failed_) return;
    try {
      log_->write(s + '\n');
    } catch (const std::exception&) {
    }
  }

 private:
  bool quiet_;
  std::FILE* stream_;
  bool tty_, open_progress_ = false;
  std::unique_ptr<output::OutFile> log_;
  bool log_failed_ = false;
  std::string pending_;
};

std::string human_bytes(double b) {
  const char* unit[] = {"B", "KiB", "MiB", "GiB", "TiB"};
  int u = 0;
  while (b >= 1024 && u < 4) {
    b /= 1024;
    ++u;
  }
  return fmt::format("{:.1f} {}", b, unit[u]);
}

std::string human_seconds(double s) {
  if (!(s < 1e3 * 365.25 * 86400)) return fmt::format("{:.3g} years", s / (365.25 * 86400));
  if (s >= 100 * 86400) return fmt::format("{:.0f} days", s / 86400);
  if (s < 60) return fmt::format("{:.1f} s", s);
  if (s < 3600) return fmt::format("{}m{:02}s", static_cast<int>(s / 60), static_cast<int>(s) % 60);
  return fmt::format("{}h{:02}m", static_cast<int>(s / 3600), static_cast<int>(s / 60) % 60);
}

// What a run will cost: the stepping's wall time at an assumed rate, and the size of its
// output (frames, history); a warning when the output would not fit on the output folder's
// disk.
constexpr double kAssumedRate = 1e8;  // bond updates per second per thread (docs/performance.md)

double frame_bytes(const Problem& p) {
  double per_node = 148;  // the arrays every frame has, points and vertex cells
  if (!p.model.dilatation.empty()) per_node += 16;
  if (!p.model.temperature_change.empty()) per_node += 8;
  return 2048 + per_node * static_cast<double>(p.global_nodes);
}

// The free space of the disk that holds dir (or its nearest existing parent); -1 if unknown.
double free_space(fs::path dir) {
  std::error_code ec;
  dir = fs::absolute(dir, ec);
  while (!dir.empty() && !fs::exists(dir, ec)) {
    if (dir == dir.parent_path()) break;
    dir = dir.parent_path();
  }
  const fs::space_info s = fs::space(dir, ec);
  return ec ? -1.0 : static_cast<double>(s.available);
}

void describe_cost(Reporter& rep, const config::Config& cfg, const Problem& p,
                   const fs::path& out_dir) {
  const double steps = static_cast<double>(p.steps);
  auto writes = [&](long every) {
    return std::floor(steps / static_cast<double>(every)) + 1 + (p.steps % every ? 1 : 0);
  };
  const double frames = writes(cfg.output.fields_every), rows = writes(cfg.output.history_every);
  const double columns = 12 + 9 * static_cast<double>(p.node_sets.size() + p.model.blocks.size());
  const double bytes = frames * frame_bytes(p) + rows * 24 * columns;
  const int threads = omp_get_max_threads() * par::size();
  const double seconds =
      static_cast<double>(p.global_bonds) * steps / (kAssumedRate * static_cast<double>(threads));
  const std::string wall =
      cfg.solver.type == "quasi_static"
          ? std::string("unknown (equilibrium solves)")
          : fmt::format("about {} at {:.0e} bond updates/s per thread on {} thread{}",
                        human_seconds(seconds), kAssumedRate, threads, threads == 1 ? "" : "s");
  rep.line(
      fmt::format("  estimate: wall time {}; output about {} ({:.4g} frames of {}, {:.4g} "
                  "history rows)",
                  wall, format_bytes(bytes), frames, format_bytes(frame_bytes(p)), rows));
  const double room = free_space(out_dir);
  if (room >= 0 && bytes > room)
    rep.line(format_warning(
        cfg.output.fields_loc,
        fmt::format("the run would write about {} ({:.4g} frames every {} steps over {:.4g} "
                    "steps), more than the {} free on the disk of '{}'",
                    format_bytes(bytes), frames, cfg.output.fields_every, steps, format_bytes(room),
                    out_dir.string())));
}

void describe_model(Reporter& rep, const config::Config& cfg, const Problem& p,
                    const fs::path& out_dir) {
  const Model& m = p.model;
  rep.line(fmt::format("deck: {}", cfg.file));
  // Sizes over every rank (collectives: every rank describes).
  std::vector<std::uint64_t> sizes;
  for (const auto& b : m.blocks) sizes.push_back(b.size());
  sizes.push_back(m.memory_bytes());
  sizes = par::sum(std::move(sizes));
  for (std::size_t k = 0; k < m.blocks.size(); ++k) {
    const BlockInfo& b = m.blocks[k];
    rep.line(
        fmt::format("  block {}: {} nodes, material {} ({}), spacing {:.4g} m, horizon "
                    "{:.4g} m",
                    b.name, sizes[k], cfg.blocks[b.material].material,
                    p.materials[b.material]->model_name(), b.spacing, b.horizon));
  }
  const double per_node =
      p.global_nodes ? static_cast<double>(p.global_bonds) / static_cast<double>(p.global_nodes)
                     : 0.0;
  rep.line(fmt::format("  nodes {}, bonds {} (directed; {:.1f} per node), pre-cracked bonds {}",
                       p.global_nodes, p.global_bonds, per_node, p.global_precracked_bonds));
  if (const auto per = periodic_record(p); !per.is_null()) {
    std::string axes;
    for (const auto& a : per["axes"]) axes += (axes.empty() ? "" : ", ") + a.get<std::string>();
    const auto& len = p.periodic.length;
    rep.line(fmt::format(
        "  periodic along {}: box {:.6g} x {:.6g} x {:.6g} m, {} images of nodes "
        "within a horizon of its faces{}",
        axes, len[0], len[1], len[2], per["images"].get<std::uint64_t>(),
        p.cell.strain_rate != 0 ? fmt::format(", stretching at {:.6g} 1/s", p.cell.strain_rate)
                                : ""));
  }
  if (par::distributed()) {
    const double ghosts = static_cast<double>(par::sum(std::uint64_t{m.num_ghosts}));
    rep.line(fmt::format("  ranks {}: {:.1f} ghosts per owned node on average", par::size(),
                         ghosts / static_cast<double>(std::max<std::size_t>(1, p.global_nodes))));
  }
  if (m.blocks.size() > 1) {
    // Bonds between every pair of blocks (each bond once): a projectile placed within a horizon
    // of its target is bonded to it unless an unbonded interface says otherwise.
    const std::size_t nb = m.blocks.size();
    std::vector<std::uint64_t> between(nb * nb, 0);
    for (std::size_t i = 0; i < m.num_nodes; ++i)
      for (std::uint64_t k = m.families.offset[i]; k < m.families.offset[i + 1]; ++k) {
        const std::size_t a = m.block[m.families.neighbor[k]], b = m.block[i];
        if (a < b) ++between[a * nb + b];
      }
    between = par::sum(std::move(between));
    for (std::size_t b = 1; b < nb; ++b)
      for (std::size_t a = 0; a < b; ++a)
        rep.line(fmt::format("  bonds between blocks {} and {}: {}", m.blocks[a].name,
                             m.blocks[b].name, between[a * nb + b]));
  }
  for (const auto& ns : p.node_sets)
    rep.line(fmt::format("  node set {}: {} nodes", ns.name, ns.global_size));
  for (const auto& term : p.loads.pressures) {
    const double area = par::reproducible_sum(&term.area, 1);  // over the ranks
    rep.line(fmt::format("  pressure on {} (line {}): {} surface nodes, facets of {:.6g} m^2",
                         term.target, term.expr.origin().line,
                         par::sum(std::uint64_t{term.nodes.size()}), area));
  }
  rep.line(fmt::format("  memory (model arrays{}): {}", par::distributed() ? ", all ranks" : "",
                       human_bytes(double(sizes.back()))));
  if (cfg.solver.type == "quasi_static")
    rep.line(fmt::format("  quasi-static ({}): {} load steps, load parameter t to {:.6g}",
                         cfg.solver.method, p.steps, *cfg.solver.final_time));
  else
    rep.line(fmt::format(
        "  stable time step {:.6g} s, time step {:.6g} s, steps {}, final time "
        "{:.6g} s",
        p.stable_time_step, p.time_step, p.steps, p.time_step * static_cast<double>(p.steps)));
  if (std::isfinite(p.contact_time_step))
    rep.line(fmt::format("  stable time step of the bonds {:.6g} s, of the contact {:.6g} s{}",
                         p.bond_time_step, p.contact_time_step,
                         p.contact_time_step < p.bond_time_step ? " (the contact sets it)" : ""));
  describe_cost(rep, cfg, p, out_dir);
  for (const auto& w : p.warnings) rep.line(w);
}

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

int check_deck(const std::string& deck_path, const RunOptions& opts) {
  if (opts.threads > 0) omp_set_num_threads(opts.threads);
  return check_config(config::load_deck(deck_path), opts);
}

int check_config(const config::Config& cfg, const RunOptions& opts) {
  if (opts.threads > 0) omp_set_num_threads(opts.threads);
  const auto prob = build_problem(cfg);
  Reporter rep(false, stdout);  // the report is the command's output
  describe_model(rep, cfg, *prob, cfg.output.directory);
  if (!opts.partitions.empty()) {
    if (par::distributed())
      throw std::runtime_error(
          "--partition describes decompositions from a one-process run: "
          "run peridot check without mpirun");
    // Per exchange: u and v (6 doubles per ghost) before the force pass; state-based models add
    // the dilatation and the kernel's state row (5) between the passes.
    const double per_ghost = prob->model.dilatation.empty() ? 48.0 : 88.0;
    rep.line("decompositions (recursive coordinate bisection by bonds):");
    rep.line(
        "  ranks  ghosts/node  max ghosts/rank  max bonds/share  max neighbour ranks  "
        "MB exchanged/step (all ranks)");
    for (int parts : opts.partitions) {
      const PartitionStats st = partition_stats(prob->model, parts);
      rep.line(fmt::format("  {:5}  {:11.3f}  {:15}  {:15.3f}  {:19}  {:.3f}", parts,
                           st.ghost_fraction, st.max_ghosts, st.max_bond_share, st.max_neighbours,
                           static_cast<double>(st.ghosts) * per_ghost / 1e6));
    }
  }
  rep.line("deck OK");
  return 0;
}

namespace {
// The run itself, once the output folder is ready: the explicit or quasi-static steps, frames,
// history, run.json. Returns the exit status.
int run_steps(const config::Config& cfg, Problem& problem, const fs::path& dir, Reporter& rep,
              const Stopwatch& wall, int threads, std::unique_ptr<CheckpointIn> ck);

// The checkpoint a continued run starts from: --restart's file, or with --resume the newest in
// DIR/checkpoints that can be read (damaged ones are skipped, with a note). Checked against the
// deck before the output folder is touched.
std::unique_ptr<CheckpointIn> open_checkpoint(const RunOptions& opts, const config::Config& cfg,
                                              const Problem& prob, const fs::path& dir,
                                              Reporter& rep) {
  const std::string solver = cfg.solver.type == "quasi_static" ? "quasi_static" : "explicit";
  if (opts.restart)
    return std::make_unique<CheckpointIn>(resolve_checkpoint(*opts.restart), cfg, prob, solver);
  const auto found = list_checkpoints(dir);
  if (found.empty())
    throw InputError(
        fmt::format("--resume: '{}' holds no checkpoint (output.checkpoint writes "
                    "them; a run stopped by a signal writes one)",
                    (dir / "checkpoints").string()));
  for (const fs::path& path : found) {
    try {
      return std::make_unique<CheckpointIn>(path, cfg, prob, solver);
    } catch (const CheckpointDamaged& e) {
      rep.line(fmt::format("note: skipping a checkpoint that cannot be read: {}", e.what()));
    }
  }
  throw InputError(
      fmt::format("--resume: no checkpoint in '{}' can be read", (dir / "checkpoints").string()));
}
}  // namespace

int run_deck(const std::string& deck_path, const RunOptions& opts) {
  Stopwatch wall;
  const config::Config cfg = config::load_deck(deck_path);
  return run_config(cfg, opts, wall);
}

int run_config(const config::Config& cfg, const RunOptions& opts, const Stopwatch& wall) {
  if (opts.threads > 0) omp_set_num_threads(opts.threads);
  const int threads = omp_get_max_threads();
  Reporter rep(opts.quiet);
  auto prob = build_problem(cfg);
  if (par::distributed())
    rep.line(fmt::format("peridot {} ({} ranks, {} thread{} each)", kVersion, par::size(), threads,
                         threads == 1 ? "" : "s"));
  else
    rep.line(fmt::format("peridot {} ({} thread{})", kVersion, threads, threads == 1 ? "" : "s"));
  // Output folder: our own files from an earlier run are removed first.
  const fs::path dir =
      opts.output_dir ? fs::path(*opts.output_dir) : fs::path(cfg.output.directory);
  describe_model(rep, cfg, *prob, dir);
  std::unique_ptr<CheckpointIn> ck;
  if (opts.restart || opts.resume) ck = open_checkpoint(opts, cfg, *prob, dir, rep);
  const bool continued = ck != nullptr;

  // Rank 0 prepares the folder: takes its lock, removes what an earlier run recorded as its own
  // (output/record.hpp), and records what this run writes. The others wait for it (and learn
  // whether it failed).
  std::string folder_error, folder_note;
  std::unique_ptr<output::FolderLock> lock;
  struct StopRecording {
    ~StopRecording() { output::stop_recording(); }
  } stop_recording;
  if (par::is_root()) {
    try {
      std::error_code ec;
      fs::create_directories(dir, ec);
      if (ec || !fs::is_directory(dir))
        throw std::runtime_error(
            fmt::format("cannot create output folder '{}': {}", dir.string(),
                        ec ? ec.message() : std::string("a file of that name exists")));
      lock = std::make_unique<output::FolderLock>(dir);
      if (lock->stale_pid())
        folder_note = fmt::format(
            "note: the lock of process {}, which no longer runs, was taken "
            "over",
            lock->stale_pid());
      // A continued run keeps the outputs it continues (run/checkpoint.hpp trims them).
      if (!continued && output::remove_recorded(dir) < 0 && fs::exists(dir / "fields.pvd"))
        folder_note += fmt::format(
            "{}note: '{}' holds outputs of a run that left no record of "
            "its files ({}): they are left alone, and those this run "
            "writes replace the files of the same name",
            folder_note.empty() ? "" : "\n", dir.string(), output::kRecordFile);
      fs::create_directories(dir / "fields", ec);
      if (ec)
        throw std::runtime_error(fmt::format("cannot create output folder '{}': {}",
                                             (dir / "fields").string(), ec.message()));
      output::start_recording(dir, continued);
    } catch (const std::exception& e) {
      folder_error = e.what();
    }
  }
  par::broadcast(folder_error);
  if (!folder_error.empty()) throw std::runtime_error(folder_error);
  par::barrier();
  // A run that fails once its folder is ready says so in run.json, when that can be written
  // (the failure may be the disk's): "status": "failed" and the error.
  auto write_failed = [&](const std::string& error) {
    if (!par::is_root()) return;
    try {
      nlohmann::ordered_json j;
      j["status"] = "failed";
      j["version"] = kVersion;
      j["deck"] = cfg.file;
      j["error"] = error;
      output::write_atomically(dir / "run.json", j.dump(2) + "\n");
    } catch (const std::exception&) {
    }
  };
  try {
    rep.open_log(dir / "log.txt", continued);
    if (!folder_note.empty()) rep.line(folder_note);
    rep.line(fmt::format("output: {}", dir.string()));
    const int status = run_steps(cfg, *prob, dir, rep, wall, threads, std::move(ck));
    rep.log_text("\n# resolved deck (every default filled in)\n" + cfg.resolved_yaml + "\n");
    return status;
  } catch (const InputError& e) {
    rep.log_failure(e.what());
    write_failed(e.what());
    throw;
  } catch (const RunFailure& e) {
    rep.log_failure(std::string("peridot: error: ") + e.what());
    if (!e.status_written()) write_failed(e.what());
    throw;
  } catch (const std::exception& e) {
    rep.log_failure(std::string("peridot: error: ") + e.what());
    write_failed(e.what());
    throw;
  }
}

namespace {

int run_steps(const config::Config& cfg, Problem& problem, const fs::path& dir, Reporter& rep,
              const Stopwatch& wall, int threads, std::unique_ptr<CheckpointIn> ck) {
  Problem* prob = &problem;
  Model& m = prob->model;
  if (cfg.solver.type == "quasi_static") {
    const int status =
        run_quasi_static(cfg, *prob, dir,
                         {[&](const std::string& s) { rep.line(s); },
                          [&](const std::string& s, bool milestone) { rep.progress(s, milestone); },
                          [&](const std::string& s) { rep.log_text(s + "\n"); }},
                         wall.seconds(), std::move(ck));
    rep.end_progress();
    return status;
  }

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
  if (ck) frames.resume(cont.frames);

  ExplicitSolver solver(
      m, prob->loads,
      [&](bool energy, const std::vector<double>* b) { prob->compute_forces(energy, b); },
      prob->time_step);
  solver.set_rigid(prob->rigid.get());
  const double setup_seconds = wall.seconds();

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
    save_position(out, {last_frame, history_rows, frames.frames()});
    last_checkpoint = out.save(dir, cfg.output.checkpoint_keep).string();
    since_checkpoint.reset();
    rep.log_text(
        fmt::format("checkpoint at step {}: {} ({:.2f} s)\n", s, last_checkpoint, sw.seconds()));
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
    for (const auto& note : cont.notes) rep.line(note);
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
      rep.progress(fmt::format("step {}/{}  t = {:.4e} s  wall {}  eta {}  broken bonds {}", s,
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
  const double loop_seconds = par::max(loop.seconds());
  rep.end_progress();
  const double rate = loop_seconds > 0 ? static_cast<double>(prob->global_bonds) *
                                             static_cast<double>(done - restarted_at) / loop_seconds
                                       : 0.0;
  const int workers = threads * par::size();
  rep.line(fmt::format("{} {} steps in {} ({:.3g} bond updates/s, {:.3g} per thread)",
                       interrupted ? "interrupted after" : "done:", done - restarted_at,
                       human_seconds(loop_seconds), rate, rate / workers));
  if (interrupted)
    rep.line(fmt::format("checkpoint: {}; continue with: peridot run {} --resume {}",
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
  if (restarted_at > 0) j["restarted_at_step"] = restarted_at;
  if (!last_checkpoint.empty()) j["checkpoint"] = last_checkpoint;
  if (par::distributed()) {
    j["peak_memory_bytes_all_ranks"] = peak_sum;
    j["ghost_nodes"] = ghosts;
  }
  if (prob->contact && prob->contact->node_contact()) {
    const auto& st = prob->contact->stats();
    j["contact_searches"] = st.searches;
    j["contact_search_seconds"] = st.search_seconds;
    j["contact_force_seconds"] = st.force_seconds;
    j["contact_candidate_pairs"] = st.candidate_pairs;
  }
  if (par::is_root()) output::write_atomically(dir / "run.json", j.dump(2) + "\n");
  return interrupted ? 130 : 0;
}

}  // namespace

}  // namespace peridot
