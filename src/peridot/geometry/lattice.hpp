#pragma once
// Node generation: a simple-cubic lattice of spacing dx centred on a shape's bounding box
// (n = round(extent/dx) cells per direction, node at each cell centre), keeping the nodes the
// shape contains. Each node carries the full cell volume dx^3 (dx^2 h in 2D). Optional jitter moves
// every node by a uniform random offset in [-j dx, j dx] per component from a seeded generator.
#include <cstdint>
#include <string>
#include <vector>

#include "peridot/core/vec3.hpp"
#include "peridot/geometry/shape.hpp"

namespace peridot::geometry {

struct NodeCloud {
  std::vector<Vec3> position;
  std::vector<double> volume;
  std::vector<int> line;  // node files: the line of each node (empty for lattices)
};

// thickness > 0 makes a plane (2D) lattice: plane shapes give one layer at z = 0, and each node
// carries dx^2 thickness.
NodeCloud fill_lattice(const Shape& shape, double dx, double thickness = 0);

// Deterministic jitter (splitmix64 stream from the seed; the same on every platform). In 2D
// (dimension 2) only x and y move.
void apply_jitter(NodeCloud& cloud, double dx, double fraction, std::uint64_t seed,
                  int dimension = 3);

// Reads a Peridigm-style text node file: one node a line, "x y z block volume", '#' starts a
// comment. When block_id >= 0 only lines with that block number are kept. Each column must
// parse as a whole token (x, y, z and volume finite numbers, block an integer, volume > 0).
// Errors name the file, the line and the column, and say why.
NodeCloud read_node_file(const std::string& path, long block_id);

}  // namespace peridot::geometry
