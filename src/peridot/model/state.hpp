#pragma once
// Internal state that material models declare: named per-node or per-bond arrays (plastic
// extensions, back extensions, plastic strain, stress) that the Problem allocates for the
// model's blocks. Because every such array is declared with its name, kind and width, the
// generic parts of Peridot handle them without knowing the model: the halo exchanges the
// per-node ones that neighbours read, the frame writer writes the ones marked as output, the
// energy sums count the ones marked as dissipation, and a checkpoint can save the history.
//
// History arrays follow the deformation path. A force evaluation reads `now` (the state the
// last committed step left) and writes every entry of `next` in its block; commit() then takes
// `next` as `now`. The solvers commit once per time step (explicit) or once per converged load
// step (quasi-static), so that re-evaluating the forces at the same configuration (relaxation
// iterations, an energy step) computes the same state again instead of advancing it.
// Scratch arrays hold what one force evaluation computes for a later pass or for output.
#include <cstddef>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace peridot {

struct StateField {
  enum class Where { Node, Bond };
  enum class Kind { History, Scratch };
  // Per-node arrays whose ghost entries a neighbour reads: when the exchange refreshes them.
  static constexpr int kNoExchange = -2;
  static constexpr int kBeforeForces = -1;  // History: `now`, before pass 0
  std::string name;
  Where where = Where::Node;
  Kind kind = Kind::History;
  int components = 1;
  // kNoExchange, kBeforeForces, or p >= 0: after pass p wrote it (History: `next`).
  int exchange = kNoExchange;
  bool output = false;       // per-node: written in every field frame under `name`
  bool dissipation = false;  // per-node, 1 component: energy density (J/m^3) counted as dissipated
  std::string unit = "–";
  std::string meaning;
};

// A per-node field of the given kind and width; a per-bond history field.
inline StateField node_state(std::string name, StateField::Kind kind, std::string unit,
                             std::string meaning, int components = 1) {
  StateField f;
  f.name = std::move(name);
  f.kind = kind;
  f.components = components;
  f.unit = std::move(unit);
  f.meaning = std::move(meaning);
  return f;
}
inline StateField bond_state(std::string name, std::string unit, std::string meaning) {
  StateField f =
      node_state(std::move(name), StateField::Kind::History, std::move(unit), std::move(meaning));
  f.where = StateField::Where::Bond;
  return f;
}

struct StateArray {
  StateField field;
  // Per-bond arrays cover the bonds of one block's nodes, [bond_begin, bond_end) of the
  // families, entry k - bond_begin; per-node arrays cover every local node (owned and ghosts),
  // width `components` each, and are shared by the blocks that declare the same name.
  std::size_t block = 0;
  std::size_t bond_begin = 0, bond_end = 0;
  std::vector<double> now, next;  // next: History only

  double* write() { return field.kind == StateField::Kind::History ? next.data() : now.data(); }
  const double* read() const { return now.data(); }
  // The buffer the exchange after a pass refreshes (History: next; Scratch: now).
  std::vector<double>& written() { return field.kind == StateField::Kind::History ? next : now; }
};

class MaterialState {
 public:
  MaterialState() = default;
  // A copy holds copies of the arrays (materials stay bound to the original's).
  MaterialState(const MaterialState& o) { *this = o; }
  MaterialState& operator=(const MaterialState& o);
  MaterialState(MaterialState&&) = default;
  MaterialState& operator=(MaterialState&&) = default;
  // Allocates (or, for a per-node name already declared, shares) the array of field for block
  // b: per-node over n_local nodes, per-bond over [bond_begin, bond_end). Throws
  // std::invalid_argument when a per-node name is declared twice with different widths or kinds.
  StateArray& declare(const StateField& field, std::size_t block, std::size_t n_local,
                      std::size_t bond_begin, std::size_t bond_end);
  // The array of that name (per-bond: of block b), or null.
  StateArray* find(const std::string& name, std::size_t block);
  const StateArray* find(const std::string& name, std::size_t block) const;
  // The same, which must exist (std::logic_error otherwise: a model binds what it declared).
  StateArray& at(const std::string& name, std::size_t block);
  // Every History array: next becomes now.
  void commit();
  bool empty() const { return arrays_.empty(); }
  std::size_t size() const { return arrays_.size(); }
  StateArray& operator[](std::size_t i) { return *arrays_[i]; }
  const StateArray& operator[](std::size_t i) const { return *arrays_[i]; }
  std::size_t memory_bytes() const;

 private:
  std::vector<std::unique_ptr<StateArray>> arrays_;
};

}  // namespace peridot
