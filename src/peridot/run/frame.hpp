#pragma once
// The point data of a frame, shared by the explicit and the quasi-static runs.
#include <cstdint>
#include <vector>

#include "peridot/model/model.hpp"
#include "peridot/output/vtu.hpp"

namespace peridot {

// The model's fields as .vtu point arrays (pointers into m, damage and block32, which must
// outlive the write). block32: the block index as Int32 (VTK has no UInt16 reader in every
// version). Velocity only for dynamic runs; the fields that only some models have only there.
inline std::vector<output::PointArray> frame_arrays(const Model& m,
                                                    const std::vector<double>& damage,
                                                    const std::vector<std::int32_t>& block32,
                                                    bool with_velocity) {
  std::vector<output::PointArray> arrays = {{"displacement", 3, m.u.data()}};
  if (with_velocity) arrays.push_back({"velocity", 3, m.v.data()});
  for (output::PointArray a :
       std::vector<output::PointArray>{{"force_density", 3, m.f.data()},
                                       {"damage", 1, damage.data()},
                                       {"strain_energy_density", 1, m.strain_energy_density.data()},
                                       {"volume", 1, m.volume.data()},
                                       {"block", 1, block32.data()},
                                       {"id", 1, m.id.data()}})
    arrays.push_back(a);
  if (!m.dilatation.empty()) {
    arrays.push_back({"dilatation", 1, m.dilatation.data()});
    arrays.push_back({"weighted_volume", 1, m.weighted_volume.data()});
  }
  if (!m.temperature_change.empty())
    arrays.push_back({"temperature_change", 1, m.temperature_change.data()});
  return arrays;
}

}  // namespace peridot
