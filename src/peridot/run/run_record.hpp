#pragma once
// Parts of run.json that the explicit and the quasi-static runs write alike.
#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>
#include <vector>

#include "peridot/config/config.hpp"
#include "peridot/parallel/comm.hpp"
#include "peridot/problem/problem.hpp"

namespace peridot {

// The periodic cell, when the model has one: its axes, box and strain rate, and the images
// of nodes the ranks hold (a collective; null when no axis is periodic).
inline nlohmann::ordered_json periodic_record(const Problem& p) {
  if (!p.periodic.any()) return nullptr;
  nlohmann::ordered_json j;
  nlohmann::ordered_json axes = nlohmann::ordered_json::array();
  for (std::size_t d = 0; d < 3; ++d)
    if (p.periodic.axis[d]) axes.push_back(std::string(1, static_cast<char>('x' + d)));
  j["axes"] = axes;
  j["box_min"] = {p.periodic.lo[0], p.periodic.lo[1], p.periodic.lo[2]};
  j["box_length"] = {p.periodic.length[0], p.periodic.length[1], p.periodic.length[2]};
  j["strain_rate"] = p.cell.strain_rate;
  std::uint64_t images = 0;
  for (std::size_t g = 0; 3 * g < p.cell.ghost_shift.size(); ++g)
    if (p.cell.ghost_shift[3 * g] != 0 || p.cell.ghost_shift[3 * g + 1] != 0 ||
        p.cell.ghost_shift[3 * g + 2] != 0)
      ++images;
  j["images"] = par::sum(images);
  return j;
}

// What post-processing needs of the model, so that `peridot post` reads run.json and the
// frames, never the deck: per block its name, material, model, spacing, horizon and node ids
// [first, end) (blocks are generated in deck order, so each holds a range of ids); the
// pre-cracks, resolved (parallelograms corner, edge1, edge2: a 2D segment is the rectangle
// through it, normal to the plane, spanning z in [-1, 1]); the node sets with their blocks
// (empty: every block) and node counts. A collective (the counts are over every rank).
inline void add_model_record(nlohmann::ordered_json& j, const config::Config& cfg,
                             const Problem& p) {
  const Model& m = p.model;
  std::vector<std::uint64_t> sizes;
  for (const auto& b : m.blocks) sizes.push_back(b.size());
  sizes = par::sum(std::move(sizes));
  auto vec = [](const Vec3& v) { return nlohmann::ordered_json::array({v.x, v.y, v.z}); };
  nlohmann::ordered_json blocks = nlohmann::ordered_json::array();
  std::uint64_t first = 0;
  for (std::size_t k = 0; k < m.blocks.size(); ++k) {
    const BlockInfo& b = m.blocks[k];
    nlohmann::ordered_json e;
    e["name"] = b.name;
    e["material"] = cfg.blocks[b.material].material;
    e["model"] = p.materials[b.material]->model_name();
    e["spacing"] = b.spacing;
    e["horizon"] = b.horizon;
    e["nodes"] = nlohmann::ordered_json::array({first, first + sizes[k]});
    first += sizes[k];
    blocks.push_back(std::move(e));
  }
  j["blocks"] = std::move(blocks);
  nlohmann::ordered_json precracks = nlohmann::ordered_json::array();
  for (const auto& c : cfg.precracks)
    precracks.push_back(
        {{"corner", vec(c.corner)}, {"edge1", vec(c.edge1)}, {"edge2", vec(c.edge2)}});
  j["precracks"] = std::move(precracks);
  nlohmann::ordered_json sets = nlohmann::ordered_json::array();
  for (std::size_t k = 0; k < p.node_sets.size(); ++k) {
    nlohmann::ordered_json e;
    e["name"] = p.node_sets[k].name;
    e["blocks"] = k < cfg.node_sets.size() ? cfg.node_sets[k].blocks : std::vector<std::string>{};
    e["nodes"] = p.node_sets[k].global_size;
    sets.push_back(std::move(e));
  }
  j["node_sets"] = std::move(sets);
  // The materials' elastic constants and failure as the deck gave them (post jintegral's Hooke
  // stresses and open-pair stretch), and a 2D model's plane and thickness.
  nlohmann::ordered_json mats = nlohmann::ordered_json::object();
  for (const auto& mp : cfg.materials) {
    nlohmann::ordered_json e;
    e["model"] = mp.model;
    for (const auto& [key, v] : {std::pair{"bulk_modulus", mp.bulk_modulus},
                                 {"shear_modulus", mp.shear_modulus},
                                 {"youngs_modulus", mp.youngs_modulus},
                                 {"poissons_ratio", mp.poissons_ratio}})
      if (v) e[key] = *v;
    if (mp.failure.kind == FailureParams::Kind::CriticalStretch)
      e["critical_stretch"] = mp.failure.value;
    if (mp.failure.kind == FailureParams::Kind::FractureEnergy)
      e["fracture_energy"] = mp.failure.value;
    mats[mp.name] = std::move(e);
  }
  j["materials"] = std::move(mats);
  if (cfg.discretization.dimension == 2) {
    j["plane"] = cfg.discretization.plane_strain ? "strain" : "stress";
    j["thickness"] = cfg.discretization.thickness;
  }
}

}  // namespace peridot
