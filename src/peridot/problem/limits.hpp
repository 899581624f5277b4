#pragma once
// The limits of a model, checked while it is built: a deck whose size or derived quantities
// are out of range is refused with an input error that names the key (or the node file's
// line) that made it so, before the memory is allocated or a step is taken.
//
//  - check_lattices, before any node is generated: a lattice block's horizon must reach its
//    nearest neighbour (horizon >= spacing), its lattice must have fewer than 2^32 points, and
//    the model's estimated memory (nodes x kBytesPerNode + bonds x kBytesPerBond, bonds from
//    the horizon over the spacing) must fit in this machine's memory.
//  - check_nodes, once the nodes exist: node volumes must be normal doubles (a 2D thickness of
//    1e-308 underflows them), node-file blocks must fit in memory, and the neighbour search's
//    cell grid (cells of the horizon over the model's bounding box) must fit in memory, which
//    a node far from the rest (1e12 m) breaks: the error names that node.
//  - check_materials, once calibrated: micromodulus and critical stretch in range.
//  - time_step_and_steps, at the end: the stable time step (bonds and contact) must be a
//    positive normal double, the step count at most 2^53 (steps and times stay exact in the
//    history), and one step at most ten times final_time.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "peridot/config/config.hpp"
#include "peridot/geometry/lattice.hpp"
#include "peridot/material/material.hpp"
#include "peridot/model/model.hpp"

namespace peridot {

struct Problem;

inline constexpr double kBytesPerNode = 320;  // the model's arrays and setup's scratch
inline constexpr double kBytesPerBond = 9;    // neighbour index, state byte, bond weight

// "1.2 GiB"
std::string format_bytes(double bytes);

void check_lattices(const config::Config& cfg);
void check_nodes(const config::Config& cfg, const std::vector<geometry::NodeCloud>& clouds);
// check_nodes' tests of the memory and the search grid from the figures of blocks whose nodes
// no rank holds all of (lattices, node files read in parts): nodes per block and the nodes'
// bounding box [lo, hi]. True where check_nodes would refuse the model (it then names the key,
// or the node farthest from the rest).
bool nodes_beyond_memory(const config::Config& cfg, std::span<const std::uint64_t> nodes,
                         const double lo[3], const double hi[3]);
// Each block's material, as calibrated for its horizon: a micromodulus that is a positive normal
// double, a critical stretch that is positive (infinite: no failure).
void check_materials(const config::Config& cfg,
                     const std::vector<std::unique_ptr<Material>>& materials);

// Node i's bond stiffness in the Silling-Askari bound sqrt(2 rho_i / k_i): k_i = sum over its
// bonds of w V_j c_ij / |xi| (w the bond weight, c_ij the pair's micromodulus).
double bond_stiffness(const Model& m, const BondPairs& pairs, std::size_t i);

// Warnings for blocks that overlap: nodes of a later block within half a spacing of a node of
// an earlier one (from the families, before unbonded interfaces drop bonds).
std::vector<std::string> overlap_warnings(const Model& m, const config::Config& cfg);

// Nodes closer than 1e-6 of the spacing (the smaller of their blocks') are an input error
// naming both (node files: their file and line; lattices: block, index and position), found
// from the families. first_id: per block, its first node's global id; lines: per block, the
// node file's line of each node this rank read (empty for lattices and meshes).
struct NodeLines {
  std::uint64_t first = 0;  // the block's node (generation order) whose line is line[0]
  std::vector<std::int64_t> line;
};
void check_coincident(const Model& m, const config::Config& cfg,
                      const std::vector<std::int64_t>& first_id,
                      const std::vector<NodeLines>& lines);

// The stable time step of the contact: for each node of a deformable block in a contact pair,
// sqrt(2 rho / (A W)), A the pair's contact coefficient and W the volume of the other block's
// nodes within the contact radius, taken as a ball of radius R_c (a disk times the thickness
// in 2D), at least one node's volume. Infinite without node contact.
double contact_time_step(const Problem& p, const config::Config& cfg);

// Sets p.stable_time_step (bonds and contact), p.time_step and p.steps from the deck's solver
// settings, or throws InputError naming the key.
void time_step_and_steps(Problem& p, const config::Config& cfg);

}  // namespace peridot
