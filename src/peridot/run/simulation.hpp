#pragma once
// A Simulation drives one run: deck -> problem -> explicit steps, with fields, histories,
// progress, run.json and log.txt written as the run goes.
#include <atomic>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "peridot/config/config.hpp"
#include "peridot/core/timer.hpp"
#include "peridot/problem/problem.hpp"

namespace peridot {

struct RunOptions {
  std::optional<std::string> output_dir;  // overrides the deck's output.directory
  int threads = 0;                        // 0: OpenMP's default
  bool quiet = false;
  // peridot check: decompositions to describe (ghosts, exchange per step), without running them.
  std::vector<int> partitions;
  // Continue a run (run/checkpoint.hpp): from this checkpoint file, or (resume) from the newest
  // readable one in the output folder's checkpoints/.
  std::optional<std::string> restart;
  bool resume = false;
};

// Prints the model's size and what the run would do (peridot check). Returns 0.
int check_deck(const std::string& deck_path, const RunOptions& opts);
// The same for a deck already parsed (config::parse_deck: the Python module's decks).
int check_config(const config::Config& cfg, const RunOptions& opts);

// Runs the deck. Returns the process exit status (0, or 130 when interrupted).
int run_deck(const std::string& deck_path, const RunOptions& opts);
// The same for a deck already parsed; wall: the clock the run's timings start from.
int run_config(const config::Config& cfg, const RunOptions& opts, const Stopwatch& wall = {});

// Set from a signal handler: the run stops after the current step and writes what it has.
extern std::atomic<bool> g_stop_requested;

}  // namespace peridot
