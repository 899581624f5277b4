#pragma once
// The fragments of a run (output.fragments, damage/fragments.hpp), shared by the explicit and
// the quasi-static runs: the labels and statistics of a step, computed once per step when a
// frame, a history row or a fragment table needs them;
//   - the frames' `fragment` field (FrameWriter::set_fragment_field);
//   - OUT_DIR/fragments/step_NNNNNNNN.csv every `every` steps and at the last, one row per
//     fragment, the heaviest first: fragment (its label), nodes, mass, volume,
//     equivalent_diameter, x, y, z (centre), vx, vy, vz (velocity), kinetic_energy (about its
//     own centre of mass), largest_extent; written whole (tmp + rename) by rank 0;
//   - the history columns fragments, largest_fragment_mass, mean_fragment_mass, dust_mass.
// Every call is collective.
#include <fmt/format.h>

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "peridot/config/config.hpp"
#include "peridot/damage/fragments.hpp"
#include "peridot/output/file.hpp"
#include "peridot/parallel/comm.hpp"
#include "peridot/run/frame.hpp"

namespace peridot {

class FragmentOutput {
 public:
  FragmentOutput(const Model& m, const std::filesystem::path& dir, long every, double max_damage)
      : m_(m), dir_(dir), every_(every), max_damage_(max_damage) {}
  // A run's fragments, whose labels the frames also hold; null without output.fragments.
  static std::unique_ptr<FragmentOutput> for_run(const Model& m, const std::filesystem::path& dir,
                                                 const config::Output& out, FrameWriter& frames) {
    if (out.fragments_every <= 0) return nullptr;
    auto frag =
        std::make_unique<FragmentOutput>(m, dir, out.fragments_every, out.fragments_max_damage);
    frames.set_fragment_field(frag->field());
    return frag;
  }

  // Labels and statistics at step s (again only when s changed).
  void compute(long s) {
    if (s == step_) return;
    compute_damage(m_, damage_);
    label_fragments(m_, damage_, max_damage_, label_);
    field_.assign(label_.begin(), label_.begin() + static_cast<std::ptrdiff_t>(m_.num_nodes));
    summary_ = fragment_statistics(m_, label_);
    step_ = s;
  }
  const std::vector<std::int64_t>* field() const { return &field_; }
  bool due(long s, long last) const { return s % every_ == 0 || s == last; }

  // Rank 0 writes the table of step s (computed first); an error is every rank's.
  void write_table(long s) {
    compute(s);
    std::string error;
    if (par::is_root()) {
      try {
        std::string csv =
            "fragment,nodes,mass,volume,equivalent_diameter,x,y,z,vx,vy,vz,kinetic_energy,"
            "largest_extent\n";
        for (const Fragment& f : summary_.fragments)
          csv += fmt::format(
              "{},{},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},"
              "{:.17g},{:.17g}\n",
              f.label, f.nodes, f.mass, f.volume, f.diameter, f.centre.x, f.centre.y, f.centre.z,
              f.velocity.x, f.velocity.y, f.velocity.z, f.kinetic_energy, f.extent);
        std::filesystem::create_directories(dir_ / "fragments");
        output::write_atomically(dir_ / "fragments" / fmt::format("step_{:08}.csv", s), csv);
      } catch (const std::exception& e) {
        error = e.what();
      }
    }
    par::agree(error);
  }

  static void append_columns(std::vector<std::string>& cols) {
    for (const char* c : {"fragments", "largest_fragment_mass", "mean_fragment_mass", "dust_mass"})
      cols.push_back(c);
  }
  // The history values of step s (rank 0's are written).
  void append_values(long s, std::vector<double>& row) {
    compute(s);
    row.push_back(static_cast<double>(summary_.fragments.size()));
    row.push_back(summary_.largest_mass());
    row.push_back(summary_.mean_mass());
    row.push_back(summary_.dust_mass);
  }

 private:
  const Model& m_;
  std::filesystem::path dir_;
  long every_;
  double max_damage_;
  long step_ = -1;
  std::vector<double> damage_, label_;
  std::vector<std::int64_t> field_;
  FragmentSummary summary_;
};

}  // namespace peridot
