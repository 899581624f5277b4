#pragma once
// What `peridot post` knows of a run's model: the record its run.json holds (written by
// run/run_record.hpp's model_record), never the deck. Old output folders whose run.json lacks a
// key are refused with an InputError that names the file and the key.
#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "peridot/core/vec3.hpp"

namespace peridot::post {

struct RunBlock {
  std::string name, material, model;
  double spacing = 0, horizon = 0;
  std::uint64_t first = 0, end = 0;  // its nodes: [first, end) in the frames' point order
};

// A material's elastic constants and failure as the deck gave them (unset: not given).
struct RunMaterial {
  std::string name, model;
  std::optional<double> bulk_modulus, shear_modulus, youngs_modulus, poissons_ratio;
  std::optional<double> critical_stretch, fracture_energy;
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
  // The materials (by name) and a 2D model's plane and thickness, where run.json has them
  // (has_materials; post jintegral needs them, the other post commands do not).
  bool has_materials = false;
  std::vector<RunMaterial> materials;
  bool plane_strain = false;  // 2D
  double thickness = 0;       // 2D

  // The material of that name; InputError naming run.json and the materials it has.
  const RunMaterial& material(const std::string& name) const;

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
