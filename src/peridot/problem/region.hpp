#pragma once
// Distributed runs whose blocks are lattices, node files and meshes: each rank generates a share
// of every lattice (a slice of its rows, jittered by the counter-based stream), reads the lines
// of each node file that start in its 1/P of the file's bytes, and keeps 1/P of each mesh's
// elements (the mesh readers read the whole mesh on every rank: Gmsh's API, the .inp and Exodus
// readers read whole files); the serial order (the per-block Morton order), the bond counts, the
// partition, the owned nodes and the ghosts come from exchanges between the ranks, so that no
// rank holds every node after its reading. The result is what the whole cloud and distribute()
// (problem/distribute.hpp) give, bitwise: the same nodes in the same order with the same ids,
// families, ghosts and exchange plan.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "peridot/config/config.hpp"
#include "peridot/model/model.hpp"
#include "peridot/parallel/decomposition.hpp"
#include "peridot/problem/limits.hpp"
#include "peridot/problem/mesh_sets.hpp"

namespace peridot {

// Whether the deck loads a surface by a pressure (its exposed facets come from the lattice
// points before jitter).
bool has_pressure(const config::Config& cfg);
// The smallest of the blocks' spacings (the facet search's bucket in both setups).
double smallest_spacing(const config::Config& cfg);

// Whether build_problem builds the deck's nodes so: a distributed run whose blocks are
// lattices (shapes), node files or meshes, with no periodic axis (its images are made from the
// whole cloud). With a pressure load, only where the largest horizon reaches (kFacetReach +
// 2 jitter) of the largest spacing, so that the nodes near a rank's (inside its box grown by
// the reach, per axis) hold every point that decides its nodes' exposed facets.
bool region_setup_applies(const config::Config& cfg);

struct RegionSetup {
  std::vector<std::int64_t> first_id;  // per block, its first node's global id
  std::size_t held = 0;                // the most node records this rank held at once
  std::vector<NodeLines> lines;        // per block, the lines of the node file this rank read
  std::vector<std::uint8_t> facets;    // pressures: each owned node's exposed facets
};

// Builds m's nodes (owned, then ghosts), families and global_index, and the halo, as
// build_problem's nodes, order and distribute() do; mesh_sets reads the meshes (and keeps the
// global ids of their sets' nodes, as the whole cloud's reading does). Returns false, m
// untouched, where the whole cloud must decide (with mesh_sets made again): the model or the
// neighbour search's grid over the model's box would not fit in memory (check_nodes names the
// farthest node), or a node file or mesh is not what the whole cloud reads without an error
// (a malformed line, an empty block, a volume out of range): the whole cloud then throws the
// error one process throws, naming the file and the line. Throws InputError for an empty
// lattice block or a lattice node volume out of range, as the whole-cloud path does.
bool build_region(Model& m, par::Halo& halo, const config::Config& cfg, MeshSets& mesh_sets,
                  RegionSetup& out);

}  // namespace peridot
