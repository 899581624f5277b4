#pragma once
// Horizon search and bond families in compressed-row form.
//
// Node i's family is every other node j with |X_j - X_i| <= max(delta_i, delta_j) (a
// symmetric criterion, so that bond i->j exists iff j->i does). Families are full lists:
// each bond is stored at both ends, in ascending neighbour index.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace peridot::neighbor {

struct Families {
  std::vector<std::uint64_t> offset;    // n + 1 entries
  std::vector<std::uint32_t> neighbor;  // offset[n] entries
  std::size_t num_nodes() const { return offset.empty() ? 0 : offset.size() - 1; }
  std::size_t num_bonds() const { return neighbor.size(); }
};

// x: interleaved reference positions (3 n); horizon: per-node horizon (n).
// Cell lists with cell size max(horizon): O(n) for bounded density. Threads over nodes;
// the result does not depend on the thread count.
Families find_families(std::span<const double> x, std::span<const double> horizon);
// The families of the query nodes only (row r is node query[r]), over every point: what a rank
// needs for the nodes it owns. Neighbour indices index x, ascending. points, when given: the
// only points searched (ascending indices into x; the cell grid covers only them), which must
// include every partner of the query nodes: then the rows are those of a search over every
// point.
Families find_families(std::span<const double> x, std::span<const double> horizon,
                       std::span<const std::uint32_t> query,
                       const std::vector<std::uint32_t>* points = nullptr);
// Family sizes of nodes [begin, end) over every point, or over `points` as above (balancing a
// decomposition by bonds).
std::vector<std::uint32_t> count_neighbors(std::span<const double> x,
                                           std::span<const double> horizon, std::size_t begin,
                                           std::size_t end,
                                           const std::vector<std::uint32_t>* points = nullptr);

// Morton (Z-order) permutation of points: order[k] is the old index of the node placed at k.
// Ties (same cell) keep their input order. cell is the quantisation length.
std::vector<std::uint32_t> morton_order(std::span<const double> x, double cell);
// The key morton_order sorts by: point p (3 values) quantised by cell from the origin lo (the
// points' minimum on each axis), 21 bits per axis interleaved. A point's key needs only lo, so
// ranks holding shares of the points compute the keys of the whole.
std::uint64_t morton_key(const double* p, const double* lo, double cell);

}  // namespace peridot::neighbor
