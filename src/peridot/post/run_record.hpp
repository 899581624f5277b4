#pragma once
// What `peridot post` knows of a run's model: the record its run.json holds (written by
// run/run_record.hpp's model_record), never the deck. Old output folders whose run.json lacks a
// key are refused with an InputError that names the file and the key.
#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "peridot/core/vec3.hpp"

namespace peridot::post {

struct RunBlock {
  std::string name, material, model;
  double spacing = 0, horizon = 0;
  std::uint64_t first = 0, end = 0;  // its nodes: [first, end) in the frames' point order
};

struct RunNodeSet {
  std::string name;
  std::vector<std::string> blocks;  // empty: every block
  std::uint64_t nodes = 0;          // over every rank
};

struct RunRecord {
  std::filesystem::path file;  // OUT_DIR/run.json
  int dimension = 3;
  std::vector<RunBlock> blocks;  // in block order (the frames' "block" values index it)
  // Pre-cracks as parallelograms (corner, edge1, edge2); a 2D segment as the rectangle through
  // it, normal to the plane, spanning z in [-1, 1].
  std::vector<std::array<Vec3, 3>> precracks;
  std::vector<RunNodeSet> node_sets;

  double min_spacing() const;  // over the blocks
  double max_horizon() const;  // over the blocks
  // The index of the block of that name; InputError naming run.json and the blocks it has.
  int block_index(const std::string& name) const;
};

// Reads OUT_DIR/run.json: InputError when it is missing, is not JSON, or lacks a key of the
// record (naming the key: a run.json of a Peridot before the record, whose run is to be run
// again).
RunRecord read_run_record(const std::filesystem::path& out_dir);

}  // namespace peridot::post
