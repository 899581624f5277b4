// peridot: the command line. run, check, post; --help, --version.
#include <CLI/CLI.hpp>
#include <csignal>
#include <cstdio>
#include <exception>

#include "peridot/core/error.hpp"
#include "peridot/loading/expression.hpp"
#include "peridot/parallel/comm.hpp"
#include "peridot/run/simulation.hpp"
#include "peridot/version.hpp"
#include "post_commands.hpp"

namespace {
void on_signal(int) {
  peridot::g_stop_requested.store(true);
}
}  // namespace

namespace {
int run_cli(int argc, char** argv);
}  // namespace

int main(int argc, char** argv) {
  peridot::par::init(&argc, &argv);
  const int code = run_cli(argc, argv);
  peridot::par::finalize();
  return code;
}

namespace {
int run_cli(int argc, char** argv) {
  CLI::App app{"Peridot: peridynamics for fracture, fragmentation and impact"};
  app.set_version_flag("--version", std::string("peridot ") + peridot::kVersion);
  app.require_subcommand(1);

  std::string deck;
  peridot::RunOptions opts;
  std::string out_dir;
  auto* run = app.add_subcommand("run", "Run a simulation deck");
  run->add_option("deck", deck, "Input deck (YAML)")->required();
  run->add_option("-o,--output", out_dir, "Output folder (overrides output.directory)");
  run->add_option("-t,--threads", opts.threads, "OpenMP threads (default: all cores)")
      ->check(CLI::PositiveNumber);
  run->add_flag("-q,--quiet", opts.quiet, "No progress or messages on stderr");
  std::string restart, resume;
  auto* restart_opt = run->add_option(
      "--restart", restart, "Continue from this checkpoint (OUT/checkpoints/step_N[.h5])");
  run->add_option("--resume", resume,
                  "Continue from the newest readable checkpoint of this output folder")
      ->excludes(restart_opt);

  auto* check = app.add_subcommand("check", "Validate a deck and print the model's size");
  check->add_option("deck", deck, "Input deck (YAML)")->required();
  check->add_option("-t,--threads", opts.threads, "OpenMP threads")->check(CLI::PositiveNumber);
  check
      ->add_option("--partition", opts.partitions,
                   "Describe the decomposition into this many ranks (repeatable): ghosts and "
                   "bytes exchanged per step")
      ->check(CLI::PositiveNumber);

  // post: measurements of a run's output, one subcommand each (post_*.cpp).
  auto* post = app.add_subcommand("post", "Measure a run's output");
  post->require_subcommand(1);
  std::function<int()> post_action;
  peridot::cli::add_post_cracks(*post, post_action);
  peridot::cli::add_post_impact(*post, post_action);
  peridot::cli::add_post_compare(*post, post_action);
  peridot::cli::add_post_fragments(*post, post_action);
  peridot::cli::add_post_plot(*post, post_action);
  peridot::cli::add_post_jintegral(*post, post_action);
  std::function<int()> import_action;
  peridot::cli::add_import(app, import_action);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  if (!out_dir.empty()) opts.output_dir = out_dir;
  if (!restart.empty()) opts.restart = restart;
  if (!resume.empty()) {
    opts.resume = true;
    if (!opts.output_dir) opts.output_dir = resume;  // the folder it resumes is where it writes
  }

  try {
    if (*check) return peridot::check_deck(deck, opts);
    // post reads files and needs no ranks: under mpirun, rank 0 alone runs it.
    if (*post) return peridot::par::is_root() ? post_action() : 0;
    if (import_action) return peridot::par::is_root() ? import_action() : 0;
    // SIGHUP (the terminal or ssh session went away) stops the run like SIGTERM.
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    std::signal(SIGHUP, on_signal);
    return peridot::run_deck(deck, opts);
  } catch (const peridot::RunFailure& e) {
    // Met by every rank together (a collective decided it): rank 0 reports it, no abort.
    if (peridot::par::is_root()) std::fprintf(stderr, "peridot: error: %s\n", e.what());
    return 1;
  } catch (const peridot::NonFiniteValue& e) {
    // Met during the run, by the rank that owns the node: the others would wait for it.
    std::fprintf(stderr, "%s\n", e.what());
    if (peridot::par::distributed()) peridot::par::abort(2);
    return 2;
  } catch (const peridot::InputError& e) {
    // Every rank reads the same deck and meets the same error: rank 0 reports it.
    if (peridot::par::is_root()) std::fprintf(stderr, "%s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    if (peridot::par::distributed()) {
      // One rank's failure (a file it cannot write): the others would wait for it forever.
      std::fprintf(stderr, "peridot: error on rank %d: %s\n", peridot::par::rank(), e.what());
      peridot::par::abort(1);
    }
    std::fprintf(stderr, "peridot: error: %s\n", e.what());
    return 1;
  }
}
}  // namespace
