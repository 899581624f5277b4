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
#include "peridot/run/explicit_run.hpp"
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
  std::size_t scratch = 0;  // the kernels' (materials hold it)
  for (const auto& mat : p.materials) scratch += mat->scratch_bytes();
  sizes.push_back(m.memory_bytes() + scratch);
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
  const RunMessages msg{[&](const std::string& s) { rep.line(s); },
                        [&](const std::string& s, bool milestone) { rep.progress(s, milestone); },
                        [&](const std::string& s) { rep.log_text(s + "\n"); }};
  if (cfg.solver.type == "quasi_static") {
    const int status = run_quasi_static(cfg, problem, dir, msg, wall.seconds(), std::move(ck));
    rep.end_progress();
    return status;
  }
  return run_explicit(cfg, problem, dir, msg, wall, threads, std::move(ck));
}

}  // namespace

}  // namespace peridot
