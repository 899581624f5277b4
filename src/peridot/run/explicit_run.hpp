#pragma once
// The explicit run (solver type explicit): velocity Verlet steps, with a history row per
// history.every steps (energies, broken bonds, node sets, contact and body motion), frames,
// fragment tables, checkpoints, progress, run.json. Called by run_deck once the problem is built
// and the output folder is ready.
#include <filesystem>
#include <memory>
#include <string>

#include "peridot/config/config.hpp"
#include "peridot/core/timer.hpp"
#include "peridot/problem/problem.hpp"
#include "peridot/run/checkpoint.hpp"
#include "peridot/run/run_messages.hpp"

namespace peridot {

// Returns the exit status: 0; 130 when interrupted (a checkpoint is written). Throws RunFailure
// when the state turns non-finite (run.json says "diverged"). wall: since the run began (its
// setup included); threads: per rank; ck: continue from this checkpoint (null: from the start).
int run_explicit(const config::Config& cfg, Problem& prob, const std::filesystem::path& dir,
                 const RunMessages& msg, const Stopwatch& wall, int threads,
                 std::unique_ptr<CheckpointIn> ck = nullptr);

// A wall time as the runs print it: "12.3 s", "4m05s", "2h03m", "120 days".
std::string human_seconds(double s);

}  // namespace peridot
