#pragma once
// Runs that diverge. The solvers flag a non-finite displacement, velocity or force density
// (explicit: in the last kick of each step; quasi-static: after each load step); the run then
// looks for the first bad node and stops there with status "diverged" (exit status 1), naming
// the node and the likely causes.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "peridot/core/vec3.hpp"
#include "peridot/model/model.hpp"

namespace peridot {

struct Problem;
namespace config {
struct Config;
}

struct NonFiniteNode {
  std::int64_t id = 0;    // global id (generation order)
  std::size_t block = 0;  // index into Model::blocks
  Vec3 position;          // reference position
  std::string quantity;   // "displacement", "velocity" or "force_density"
};

// Collective (every rank calls it): the node of smallest global id, over every rank, whose
// displacement, velocity (with_velocity) or force density has a component that is not finite;
// nullopt when there is none. The same answer on every rank, for any threads or ranks.
std::optional<NonFiniteNode> first_non_finite(const Model& m, bool with_velocity);

// What may have made the run diverge, one sentence each: a time step above the stable bound
// (allowed by solver.allow_unstable_time_step), a stiff contact; never empty.
std::vector<std::string> likely_causes(const Problem& p, const config::Config& cfg);

// "the run diverged at step S (t = T s): node ID of block 'B' at (x, y, z) m has a non-finite
// QUANTITY; likely causes: ..."
std::string divergence_message(const NonFiniteNode& n, const Problem& p, const config::Config& cfg,
                               long step, double time, const char* time_unit);

// run.json's "diverged" entry: the step, the time, the node (id, block, position, quantity),
// the last finite frame (its step and file; null when none was written) and likely_causes.
nlohmann::ordered_json divergence_record(const std::optional<NonFiniteNode>& n, const Problem& p,
                                         const config::Config& cfg, long step, double time,
                                         long last_finite_frame);

}  // namespace peridot
