#pragma once
// Field frames of a run, shared by the explicit and the quasi-static runs: the model's point
// data written to OUT_DIR/fields/step_NNNNNNNN.vtu, each frame added to OUT_DIR/fields.pvd.
// A distributed run (par::distributed()) writes each rank's owned nodes to the piece
// fields/step_NNNNNNNN_pRRRR.vtu, and rank 0 the index fields/step_NNNNNNNN.pvtu of the pieces,
// which fields.pvd lists. The constructor and write are then collective (every rank, in order).
// With output.format's exodus (output/exodus.hpp), each frame is also a time step of
// OUT_DIR/fields.e (a distributed run: each rank's fields.e.NP.RANK) with the same arrays, and
// the history columns' values at the frame's step as its global variables; without vtu, the
// .vtu frames and fields.pvd are not written.
#include <fmt/format.h>

#include <algorithm>
#include <cstdint>
#include <exception>
#include <filesystem>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "peridot/model/model.hpp"
#include "peridot/output/vtu.hpp"
#ifdef PERIDOT_HAVE_EXODUS
#include "peridot/output/exodus.hpp"
#endif
#include "peridot/parallel/comm.hpp"

namespace peridot {

class FrameWriter {
 public:
  // with_velocity: dynamic runs (a quasi-static state has no velocity).
  FrameWriter(const Model& m, const std::filesystem::path& dir, bool with_velocity)
      : m_(m),
        dir_(dir),
        with_velocity_(with_velocity),
        pvd_(dir / "fields.pvd"),
        block32_(m.block.begin(), m.block.end()),
        // Every piece has the same arrays, also a rank without nodes (its arrays are empty).
        with_state_(par::any(!m.dilatation.empty())),
        with_temperature_(par::any(!m.temperature_change.empty())) {}

  // Every frame also holds this per-owned-node field as `fragment` (run/fragment_output.hpp),
  // which its owner refreshes before each write (on every rank, or on none).
  void set_fragment_field(const std::vector<std::int64_t>* labels) { fragment_ = labels; }
  // The frames fields.pvd lists (rank 0's; empty on the others).
  const std::vector<std::pair<double, std::string>>& frames() const { return pvd_.frames(); }
  // A continued run: fields.pvd lists these again (rank 0), and the Exodus file keeps its first
  // exodus_steps time steps (those the checkpoint's run had written: not the frame a stopped
  // run adds after its checkpoint).
  void resume(std::vector<std::pair<double, std::string>> frames, long exodus_steps) {
    if (par::is_root()) pvd_.resume(std::move(frames));
    exodus_resume_ = true;
    exodus_keep_ = static_cast<std::size_t>(std::max(0L, exodus_steps));
    exodus_steps_ = exodus_keep_;
  }
  // The end of a run: the Exodus file closed, checked (a failing close fails the run on every
  // rank, as a failing write does). Collective.
  void finish() {
#ifdef PERIDOT_HAVE_EXODUS
    if (exodus_)
      collective([&] {
        if (exodus_file_) exodus_file_->close();
      });
#endif
  }
  // The Exodus time steps written (this rank's file), kept ones included.
  long exodus_steps() const {
    return static_cast<long>(exodus_steps_);
  }
  // output.format: whether to write .vtu frames, and Exodus time steps whose global variables
  // are named globals (the history columns).
  void set_formats(bool vtu, bool exodus, std::vector<std::string> globals) {
    vtu_ = vtu;
    exodus_ = exodus;
    globals_ = std::move(globals);
  }
  // Writes the frame of step s at time (or load parameter) t; history gives the history
  // columns' values at s (called, on every rank, only for the Exodus output).
  void write(long s, double t, const std::function<std::vector<double>()>& history = {}) {
    compute_damage(m_, damage_);
    if (exodus_) write_exodus(t, history ? history() : std::vector<double>{});
    if (!vtu_) return;
    if (!par::distributed()) {
      const std::string name = fmt::format("fields/step_{:08}.vtu", s);
      output::write_vtu(dir_ / name, m_.num_nodes, m_.x.data(), arrays());
      pvd_.add(t, name);
      return;
    }
    // Each rank its piece; once all are written (the collective waits for every rank), rank 0
    // the index and fields.pvd. An error on any rank is thrown on every rank.
    const std::string stem = fmt::format("step_{:08}", s);
    const auto a = arrays();
    collective([&] {
      output::write_vtu(dir_ / "fields" / fmt::format("{}_p{:04}.vtu", stem, par::rank()),
                        m_.num_nodes, m_.x.data(), a);
    });
    collective([&] {
      if (!par::is_root()) return;
      std::vector<std::string> pieces;
      for (int r = 0; r < par::size(); ++r) pieces.push_back(fmt::format("{}_p{:04}.vtu", stem, r));
      output::write_pvtu(dir_ / "fields" / (stem + ".pvtu"), a, pieces);
      pvd_.add(t, "fields/" + stem + ".pvtu");
    });
  }

 private:
  // Runs f on this rank, then, if it threw on any rank, throws the same RunFailure on every
  // rank: the message of the lowest rank that failed (par::agree).
  template <class F>
  static void collective(F&& f) {
    std::string error;
    try {
      f();
    } catch (const std::exception& e) {
      error = e.what();
    }
    par::agree(error);
  }

  // The frame as an Exodus time step, the file created (or, continuing, trimmed) with the first.
  void write_exodus(double t, const std::vector<double>& globals) {
#ifdef PERIDOT_HAVE_EXODUS
    const auto a = arrays();
    collective([&] {
      if (!exodus_file_) {
        const auto path = output::exodus_rank_path(dir_ / "fields.e", par::rank(), par::size());
        if (exodus_resume_ && exodus_keep_ > 0) {
          // The checkpoint's run wrote exodus_keep_ steps into this rank's file: it must be
          // there, with this rank's nodes (ExodusWriter::resume checks them).
          if (!std::filesystem::exists(path))
            throw std::runtime_error(fmt::format(
                "cannot continue the Exodus output: '{}' is missing (the checkpoint's run wrote "
                "{} time steps; a run continued on another number of ranks has other files)",
                path.string(), exodus_keep_));
          exodus_file_ = std::make_unique<output::ExodusWriter>(output::ExodusWriter::resume(
              path, exodus_keep_, a, globals_, m_.num_nodes, m_.id.data()));
        } else {
          output::ExodusLayout layout;
          layout.num_nodes = m_.num_nodes;
          layout.points = m_.x.data();
          layout.volume = m_.volume.data();
          layout.block = block32_.data();
          layout.id = m_.id.data();
          for (const auto& b : m_.blocks) layout.block_names.push_back(b.name);
          layout.title = "Peridot";
          exodus_file_ = std::make_unique<output::ExodusWriter>(path, layout, a, globals_);
        }
      }
      exodus_file_->step(t, a, globals);
    });
    ++exodus_steps_;
#else
    (void)t;
    (void)globals;
    throw std::logic_error("this Peridot was built without Exodus II");
#endif
  }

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
    if (with_state_) {
      a.push_back({"dilatation", 1, m_.dilatation.data()});
      a.push_back({"weighted_volume", 1, m_.weighted_volume.data()});
    }
    if (with_temperature_) a.push_back({"temperature_change", 1, m_.temperature_change.data()});
    if (fragment_) a.push_back({"fragment", 1, fragment_->data()});
    // The materials' declared output fields (model/state.hpp), in declaration order.
    for (std::size_t k = 0; k < m_.state.size(); ++k) {
      const StateArray& s = m_.state[k];
      if (s.field.output && s.field.where == StateField::Where::Node)
        a.push_back({s.field.name, s.field.components, s.read()});
    }
    return a;
  }

  const Model& m_;
  std::filesystem::path dir_;
  bool with_velocity_;
  output::PvdWriter pvd_;
  std::vector<double> damage_;
  // VTK has no UInt16 reader in every version: blocks are written as Int32.
  std::vector<std::int32_t> block32_;
  bool with_state_, with_temperature_;
  const std::vector<std::int64_t>* fragment_ = nullptr;
  bool vtu_ = true, exodus_ = false, exodus_resume_ = false;
  std::size_t exodus_keep_ = 0, exodus_steps_ = 0;
  std::vector<std::string> globals_;
#ifdef PERIDOT_HAVE_EXODUS
  std::unique_ptr<output::ExodusWriter> exodus_file_;
#endif
};

}  // namespace peridot
