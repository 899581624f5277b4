#pragma once
// Distributed runs: from the global node arrays (every rank builds the same ones), keep the
// nodes this rank owns and the ghosts its families reach, build the owned nodes' families and
// the ghost exchange.
#include <cstdint>
#include <span>
#include <vector>

#include "peridot/model/model.hpp"
#include "peridot/parallel/decomposition.hpp"

namespace peridot {

// m: every node (x, volume, density, block, id, blocks) in the one-process order, no families
// yet; in a periodic cell its num_nodes nodes are followed by their images (neighbor/
// periodic.hpp), image k a copy of node image_source[k]. On return m holds the owned nodes (in
// that order) then the ghosts (grouped by owner, an image's being its source's, in that
// order), the owned nodes' families in local indices listed in ascending serial index (images
// after the nodes, in their order), the owned ranges of the blocks, num_ghosts and
// global_index (an image's is its source's). horizon: per point (nodes, then images), the
// search radius of the families. ghost_points, when given: each ghost's index among the
// points (num_nodes + k for image k). On one process only the images are ghosts.
void distribute(Model& m, std::span<const double> horizon, par::Halo& halo,
                std::span<const std::uint32_t> image_source = {},
                std::vector<std::uint32_t>* ghost_points = nullptr);

// What a decomposition into `parts` ranks would give, from a one-process model (families
// built): the figures of a weak-scaling estimate, computed without running on that many ranks.
struct PartitionStats {
  int parts = 0;
  std::size_t nodes = 0, bonds = 0;
  std::size_t ghosts = 0;          // over all ranks
  std::size_t max_ghosts = 0;      // the largest rank's
  double max_bond_share = 0;       // the largest rank's bonds / (bonds / parts)
  std::size_t max_neighbours = 0;  // ranks one rank exchanges with, at most
  double ghost_fraction = 0;       // ghosts / nodes
};
PartitionStats partition_stats(const Model& m, int parts);

}  // namespace peridot
