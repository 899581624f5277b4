#pragma once
// The blocks read from finite-element meshes (`nodes: {mesh: FILE, group: NAME}`) and the node
// sets given as the meshes' sets (`node_sets: {NAME: {mesh_set: SET}}`): build_problem reads
// each mesh block through this class, which keeps, per node set, the global ids (generation
// order) of the nodes its mesh set selects, and later keeps those of a node set's selection.
// geometry/mesh.hpp says what a mesh set selects.
#include <cstdint>
#include <string>
#include <vector>

#include "peridot/config/config.hpp"
#include "peridot/geometry/mesh.hpp"
#include "peridot/model/model.hpp"

namespace peridot {

class MeshSets {
 public:
  explicit MeshSets(const config::Config& cfg);

  // Reads mesh block b, whose first node has the global id first, with the mesh sets of the
  // node sets that take the block.
  geometry::NodeCloud read(std::size_t b, std::size_t first);

  // Refuses a mesh set that none of its node set's meshes has (after every block is read).
  void check_found() const;

  // Keeps those of nodes (local indices into m) that node set s's mesh set selects.
  void keep(std::vector<std::uint32_t>& nodes, const Model& m, std::size_t s);

 private:
  const config::Config& cfg_;
  std::vector<std::vector<std::int64_t>> ids_;  // per node set, sorted when kept
  std::vector<bool> found_;                     // per node set: some mesh has its set
  std::vector<std::string> names_;              // every set of the meshes read
};

}  // namespace peridot
