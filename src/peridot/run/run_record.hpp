#pragma once
// Parts of run.json that the explicit and the quasi-static runs write alike.
#include <nlohmann/json.hpp>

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

}  // namespace peridot
