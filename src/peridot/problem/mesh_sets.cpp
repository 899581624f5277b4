#include "peridot/problem/mesh_sets.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "peridot/config/reader.hpp"
#include "peridot/geometry/exodus_mesh.hpp"

namespace peridot {

MeshSets::MeshSets(const config::Config& cfg)
    : cfg_(cfg), ids_(cfg.node_sets.size()), found_(cfg.node_sets.size(), false) {}

geometry::NodeCloud MeshSets::read(std::size_t b, std::size_t first) {
  const config::Block& bc = cfg_.blocks[b];
  std::vector<std::string> names;
  std::vector<std::size_t> sets;
  for (std::size_t s = 0; s < cfg_.node_sets.size(); ++s) {
    const config::NodeSet& ns = cfg_.node_sets[s];
    if (!ns.mesh_set.empty() && (ns.blocks.empty() || std::find(ns.blocks.begin(), ns.blocks.end(),
                                                                bc.name) != ns.blocks.end())) {
      names.push_back(ns.mesh_set);
      sets.push_back(s);
    }
  }
  geometry::MeshNodes mesh = bc.exodus
                                 ? geometry::read_exodus_mesh(*bc.node_file, bc.exodus_block_id,
                                                              names, bc.mesh_loc, bc.mesh_group_loc)
                                 : geometry::read_mesh(*bc.node_file, bc.mesh_group, names,
                                                       bc.mesh_loc, bc.mesh_group_loc);
  for (std::size_t k = 0; k < sets.size(); ++k) {
    found_[sets[k]] = found_[sets[k]] || mesh.set_found[k];
    for (std::uint32_t i : mesh.set_nodes[k])
      ids_[sets[k]].push_back(static_cast<std::int64_t>(first + i));
  }
  for (const auto& n : mesh.set_names)
    if (std::find(names_.begin(), names_.end(), n) == names_.end()) names_.push_back(n);
  return std::move(mesh.cloud);
}

void MeshSets::check_found() const {
  for (std::size_t s = 0; s < cfg_.node_sets.size(); ++s) {
    const config::NodeSet& ns = cfg_.node_sets[s];
    if (ns.mesh_set.empty() || found_[s]) continue;
    std::string list;
    for (const auto& n : names_) list += (list.empty() ? "" : ", ") + n;
    throw InputError(ns.mesh_set_loc,
                     fmt::format("no set named '{}' in the meshes of the node set's blocks{}; "
                                 "their sets: {}",
                                 ns.mesh_set, config::did_you_mean(ns.mesh_set, names_),
                                 list.empty() ? std::string("(none)") : list));
  }
}

void MeshSets::keep(std::vector<std::uint32_t>& nodes, const Model& m, std::size_t s) {
  std::vector<std::int64_t>& ids = ids_[s];
  std::sort(ids.begin(), ids.end());
  std::erase_if(
      nodes, [&](std::uint32_t i) { return !std::binary_search(ids.begin(), ids.end(), m.id[i]); });
}

}  // namespace peridot
