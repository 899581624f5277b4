#pragma once
// Node generation: a simple-cubic lattice of spacing dx centred on a shape's bounding box
// (n = round(extent/dx) cells per direction, node at each cell centre), keeping the nodes the
// shape contains. Each node carries the full cell volume dx^3 (dx^2 h in 2D). Optional jitter moves
// every node by a uniform random offset in [-j dx, j dx] per component from a seeded generator.
#include <cstdint>
#include <istream>
#include <string>
#include <vector>

#include "peridot/core/vec3.hpp"
#include "peridot/geometry/shape.hpp"

namespace peridot::geometry {

struct NodeCloud {
  std::vector<Vec3> position;
  std::vector<double> volume;
  std::vector<std::int64_t> line;  // node files: the line of each node (empty for lattices)
};

// thickness > 0 makes a plane (2D) lattice: plane shapes give one layer at z = 0, and each node
// carries dx^2 thickness.
NodeCloud fill_lattice(const Shape& shape, double dx, double thickness = 0);

// The same lattice by rows, for a rank that generates only a share of it: the grid before the
// shape's test (n points per axis from `first`), whose rows (j, k) are numbered j + n[1] k in
// the order fill_lattice visits them. fill_lattice is fill_lattice_rows over every row.
struct LatticeGrid {
  long n[3] = {1, 1, 1};
  Vec3 first;
  double dx = 0;
  double volume = 0;  // of each node
  long rows() const { return n[1] * n[2]; }
};
LatticeGrid lattice_grid(const Shape& shape, double dx, double thickness = 0);
// Appends the points of rows [row_begin, row_end) that the shape contains, in lattice order.
void fill_lattice_rows(const Shape& shape, const LatticeGrid& grid, long row_begin, long row_end,
                       NodeCloud& cloud);

// Deterministic jitter (splitmix64 stream from the seed; the same on every platform). In 2D
// (dimension 2) only x and y move. first_node: the index in the whole lattice of the cloud's
// first node, when the cloud is a share of it (the stream is counter-based, so a share gets
// the offsets the whole would give its nodes).
void apply_jitter(NodeCloud& cloud, double dx, double fraction, std::uint64_t seed,
                  int dimension = 3, std::uint64_t first_node = 0);

// Reads a Peridigm-style text node file: one node a line, "x y z block volume", '#' starts a
// comment. When block_id >= 0 only lines with that block number are kept. Each column must
// parse as a whole token (x, y, z and volume finite numbers, block an integer, volume > 0).
// Errors name the file, the line and the column, and say why.
NodeCloud read_node_file(const std::string& path, long block_id);
// read_node_file's reading of the lines of in, the first of them line first_line of path
// (read_node_file: 1), appending their nodes to cloud.
void read_node_lines(std::istream& in, const std::string& path, std::int64_t first_line,
                     long block_id, NodeCloud& cloud);

// The same file read in parts, for a rank that holds only its share of the nodes: part p of P
// holds the lines that start in bytes [S p / P, S (p + 1) / P) of the file's S bytes (a line
// starts at byte 0 and after each '\n'), and reads only those bytes and the rest of its last
// line. Its first line's number is 1 + the lines of the parts before it. An InputError where
// the file cannot be opened or has no size to split (a pipe).
struct NodeFilePart {
  std::string text;         // the part's lines, each ending in '\n' but perhaps the file's last
  std::uint64_t lines = 0;  // how many
};
NodeFilePart read_node_file_part(const std::string& path, int part, int parts);
// The nodes of a part whose first line is first_line, as read_node_file reads those lines
// (the same errors, at the same file, line and column).
void parse_node_file_part(const std::string& path, const NodeFilePart& part,
                          std::int64_t first_line, long block_id, NodeCloud& cloud);

}  // namespace peridot::geometry
