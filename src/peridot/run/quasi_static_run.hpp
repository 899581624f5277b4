#pragma once
// The quasi-static run (solver type quasi_static): load steps, with a history row per
// history.every steps (convergence, reactions), frames, run.json. Called by run_deck once the
// problem is built and the output folder is ready.
#include <filesystem>
#include <functional>
#include <memory>
#include <string>

#include "peridot/config/config.hpp"
#include "peridot/problem/problem.hpp"
#include "peridot/run/checkpoint.hpp"
#include "peridot/run/run_messages.hpp"
#include "peridot/solver/quasi_static.hpp"

namespace peridot {

// The solver's options from the deck's solver section (type quasi_static).
QuasiStaticOptions quasi_static_options(const config::Solver& s, long steps);

// The quasi-static solver of a problem (forces and bond holding through the problem).
QuasiStaticSolver quasi_static_solver(Problem& prob, const QuasiStaticOptions& opts);

// Returns the exit status: 0; 3 when a load step did not converge and on_failure is stop;
// 130 when interrupted. ck: continue from this checkpoint (null: from the start).
int run_quasi_static(const config::Config& cfg, Problem& prob, const std::filesystem::path& dir,
                     const RunMessages& msg, double setup_seconds,
                     std::unique_ptr<CheckpointIn> ck = nullptr);

}  // namespace peridot
