#pragma once
// Field frames of a run, shared by the explicit and the quasi-static runs: the model's point
// data written to OUT_DIR/fields/step_NNNNNNNN.vtu, each frame added to OUT_DIR/fields.pvd.
#include <fmt/format.h>

#include <cstdint>
#include <filesystem>
#include <vector>

#include "peridot/model/model.hpp"
#include "peridot/output/vtu.hpp"

namespace peridot {

class FrameWriter {
 public:
  // with_velocity: dynamic runs (a quasi-static state has no velocity).
  FrameWriter(const Model& m, const std::filesystem::path& dir, bool with_velocity)
      : m_(m),
        dir_(dir),
        with_velocity_(with_velocity),
        pvd_(dir / "fields.pvd"),
        block32_(m.block.begin(), m.block.end()) {}

  // Writes the frame of step s at time (or load parameter) t.
  void write(long s, double t) {
    compute_damage(m_, damage_);
    const std::string name = fmt::format("fields/step_{:08}.vtu", s);
    output::write_vtu(dir_ / name, m_.num_nodes, m_.x.data(), arrays());
    pvd_.add(t, name);
  }

 private:
  // Pointers into the model and this writer's buffers.
  std::vector<output::PointArray> arrays() const {
    std::vector<output::PointArray> a = {{"displacement", 3, m_.u.data()}};
    if (with_velocity_) a.push_back({"velocity", 3, m_.v.data()});
    a.push_back({"force_density", 3, m_.f.data()});
    a.push_back({"damage", 1, damage_.data()});
    a.push_back({"strain_energy_density", 1, m_.strain_energy_density.data()});
    a.push_back({"volume", 1, m_.volume.data()});
    a.push_back({"block", 1, block32_.data()});
    a.push_back({"id", 1, m_.id.data()});
    // Fields that only some models have.
    if (!m_.dilatation.empty()) {
      a.push_back({"dilatation", 1, m_.dilatation.data()});
      a.push_back({"weighted_volume", 1, m_.weighted_volume.data()});
    }
    if (!m_.temperature_change.empty())
      a.push_back({"temperature_change", 1, m_.temperature_change.data()});
    return a;
  }

  const Model& m_;
  std::filesystem::path dir_;
  bool with_velocity_;
  output::PvdWriter pvd_;
  std::vector<double> damage_;
  // VTK has no UInt16 reader in every version: blocks are written as Int32.
  std::vector<std::int32_t> block32_;
};

}  // namespace peridot
