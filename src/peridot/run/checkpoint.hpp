#pragma once
// Checkpoints and restart: the whole state of a run at the end of a step, in one HDF5 file
// (output/hdf5.hpp), so that `peridot run DECK --restart OUT/checkpoints/step_N.h5` (or
// `--resume OUT`, the newest readable one) continues the run and writes, byte for byte, the
// frames and history rows the uninterrupted run writes. Results do not depend on threads or
// ranks, and a checkpoint is laid out in the one-process order of the nodes (serial index) and
// their bonds, so the continued run may use other thread and rank counts.
//
// What a file holds (h5dump shows it):
//   attributes  format "peridot-checkpoint", format_version, peridot_version, deck, solver,
//               step, time, nodes, bonds, physics_hash (FNV-1a of Config::physics_yaml and the
//               node files' bytes), time_step (explicit)
//   physics     the physics text itself (to name what differs when a deck does not match)
//   model/      u, v, f (3 per node), dissipated, strain_energy_density, and where present
//               dilatation and temperature_change, per node; intact per bond; bond_counts
//   state/      the materials' declared arrays (model/state.hpp), `now` only: per node by
//               name, per bond by name and block ("state/NAME/block_B")
//   kept/       what models keep themselves (Material::kept_values), per block
//   contact, rigid, solver/...  the integrator's and the bodies' own state
//   output/     the frames listed in fields.pvd (times, files) and the history rows so far
//
// Writing is collective: each rank gives its owned nodes' values, rank 0 gathers them into
// serial order and writes the file through a temporary, fsync and a rename, so that a run
// killed while writing leaves the previous checkpoint valid. Reading: every rank reads the
// file, checks it against the deck, and takes its local nodes' values.
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "peridot/config/config.hpp"
#include "peridot/output/hdf5.hpp"
#include "peridot/problem/problem.hpp"

namespace peridot {

inline constexpr std::int64_t kCheckpointFormat = 1;

// A checkpoint that cannot be read (not HDF5, truncated, a checksum that fails): --resume then
// tries the next older one. Other refusals (another deck) are plain InputErrors.
class CheckpointDamaged : public InputError {
 public:
  using InputError::InputError;
};

// The deck's identity for restarts: FNV-1a over the physics text and the node files' bytes.
std::uint64_t physics_hash(const config::Config& cfg);

// Where a run stands with its outputs, kept with its state.
struct OutputPosition {
  long last_frame = -1;                                // the step of the last frame the run wrote
  long history_rows = 0;                               // rows of history.csv after the header
  std::vector<std::pair<double, std::string>> frames;  // fields.pvd's entries
  long exodus_steps = 0;  // time steps of the Exodus file (this rank's) the run had written
};

class CheckpointOut {
 public:
  // Collective. solver: "explicit" or "quasi_static"; step and time: where the run stands.
  CheckpointOut(const config::Config& cfg, const Problem& p, const std::string& solver, long step,
                double time);
  // Values every rank holds alike (rank 0's are written).
  void number(const std::string& name, double v);
  void integer(const std::string& name, std::int64_t v);
  void values(const std::string& name, const std::vector<double>& v);
  void text(const std::string& name, const std::string& v);
  // Per owned node, `width` values each (collective).
  void nodes(const std::string& name, const double* local, int width);
  // Per bond of the owned nodes, in family order (collective).
  void bonds(const std::string& name, const std::vector<double>& local);
  void bonds(const std::string& name, const std::vector<std::uint8_t>& local);
  // Per prescribed dof (Loads::dofs order), keyed by 3 x serial index + component (collective).
  void dofs(const std::string& name, const std::vector<double>& per_dof);
  // Collective: rank 0 writes DIR/checkpoints/step_N.h5 and removes the oldest beyond keep.
  // Returns the file's path.
  std::filesystem::path save(const std::filesystem::path& dir, long keep);

 private:
  const Problem& p_;
  long step_;
  std::unique_ptr<output::H5Out> out_;   // rank 0's
  std::vector<std::int64_t> serial_;     // rank 0: the serial index of each gathered node
  std::vector<std::int64_t> bond_at_;    // rank 0: per serial index, its first bond's place
  std::vector<std::int64_t> bond_from_;  // rank 0: per gathered node, its first gathered bond
  std::vector<std::int64_t> dof_keys_;   // rank 0: sorted keys of every dof
  std::size_t global_bonds_ = 0;
  bool dof_keys_written_ = false;
};

class CheckpointIn {
 public:
  // Reads the whole file (every rank) and checks it against the deck and the problem: format,
  // physics hash, node and bond counts, solver type. Throws InputError naming the file and
  // what does not match; a file that cannot be read throws InputError too.
  CheckpointIn(const std::filesystem::path& path, const config::Config& cfg, const Problem& p,
               const std::string& solver);
  const std::filesystem::path& path() const { return path_; }
  long step() const { return step_; }
  double time() const { return time_; }
  std::string peridot_version() const { return version_; }
  bool has(const std::string& name) const;
  double number(const std::string& name) const;
  std::int64_t integer(const std::string& name) const;
  std::vector<double> values(const std::string& name) const;
  std::string text(const std::string& name) const;
  // Fills every local node's (owned and ghost) `width` values.
  void nodes(const std::string& name, double* local, int width) const;
  std::vector<double> bonds(const std::string& name) const;  // owned nodes' bonds
  std::vector<std::uint8_t> bond_bytes(const std::string& name) const;
  std::vector<double> dofs(const std::string& name) const;

 private:
  [[noreturn]] void fail(const std::string& what) const;
  const std::vector<double>& doubles(const std::string& name, std::size_t size) const;
  std::filesystem::path path_;
  const Problem& p_;
  long step_ = 0;
  double time_ = 0;
  std::string version_;
  std::map<std::string, std::vector<double>> doubles_;
  std::map<std::string, std::vector<std::uint8_t>> bytes_;
  std::map<std::string, std::vector<std::int64_t>> integers_;
  std::map<std::string, std::string> texts_;
  std::map<std::string, double> numbers_;
  std::vector<std::uint64_t> bond_offset_;  // serial order, from model/bond_counts
};

// The problem's own state (model arrays, material state, kept values, contact, rigid bodies).
void save_problem(CheckpointOut& ck, const Problem& p);
// After the solver's initialize(): overwrites that state with the checkpoint's.
void restore_problem(const CheckpointIn& ck, Problem& p);
// The output position, kept with the state (run/continuation.cpp).
void save_position(CheckpointOut& ck, const OutputPosition& pos);
OutputPosition read_position(const CheckpointIn& ck);

// The lines of a text, without their line ends (the checkpoint's texts, history.csv).
std::vector<std::string> split_lines(const std::string& s);

// DIR/checkpoints/step_N.h5.
std::filesystem::path checkpoint_path(const std::filesystem::path& dir, long step);
// The checkpoints in DIR/checkpoints, newest (highest step) first.
std::vector<std::filesystem::path> list_checkpoints(const std::filesystem::path& dir);
// --restart accepts the file with or without .h5.
std::filesystem::path resolve_checkpoint(const std::string& given);

// Where a continued run starts, and what it says.
struct Continuation {
  OutputPosition position;                             // the checkpoint's
  std::vector<std::pair<double, std::string>> frames;  // rank 0: for fields.pvd again
  std::vector<std::string> notes;                      // "continuing from ...", warnings
};

// Before a continued run writes (collective; rank 0 trims): refuses (InputError) a checkpoint
// past the deck's last step; then history.csv keeps its header and the first
// position.history_rows rows (an InputError on every rank when the file is not this run's:
// other columns, fewer rows); frame files of later steps (and of the checkpoint's step when
// fields.pvd did not list them) and fragment tables of later steps are removed. The frames to
// list again are those whose files exist. step_word: "step" or "load step"; time_unit: " s" or
// "".
Continuation begin_continuation(const CheckpointIn& ck, const std::filesystem::path& dir,
                                long last_step, const std::vector<std::string>& history_columns,
                                const std::string& step_word, const std::string& time_unit);

}  // namespace peridot
