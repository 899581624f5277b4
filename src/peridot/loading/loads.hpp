#pragma once
// Node sets and the prescribed conditions of a run, resolved to node indices.
//
// Prescribed velocity and displacement act on degrees of freedom (node, component); where two
// conditions name the same one, the later in the deck wins. Body forces (force per unit
// volume) add up, and so do pressures, which enter as body forces on surface nodes:
//
//   b_i = -p(X_i, t) (A / V_i) sum_f n_f
//
// over node i's exposed facets f (outward unit normals n_f, each of area A; loading/surface.hpp),
// so that b_i V_i = -p A sum_f n_f is the force of the pressure on the node's facets.
#include <cstdint>
#include <string>
#include <vector>

#include "peridot/loading/expression.hpp"
#include "peridot/model/model.hpp"

namespace peridot {

struct NodeSetData {
  std::string name;
  std::vector<std::uint32_t> nodes;  // ascending local indices (owned nodes)
  std::size_t global_size = 0;       // nodes in the set over every rank
};

struct Prescription {
  enum class Kind { Velocity, Displacement };
  Kind kind;
  int component;  // 0, 1, 2
  Expression expr;
};

// One prescribed degree of freedom.
struct PrescribedDof {
  std::uint32_t node;
  std::uint8_t component;
  std::uint32_t rule;  // index into Loads::rules
};

struct BodyForceTerm {
  int component;
  std::vector<std::uint32_t> nodes;
  Expression expr;
};

// A pressure on surface nodes: per node, w = (A / V) sum_f n_f (1/m), and b = -p w.
struct PressureTerm {
  std::vector<std::uint32_t> nodes;  // ascending local indices (owned nodes)
  std::vector<double> w;             // 3 per node
  Expression expr;                   // pressure (Pa), expression of x, y, z, t
  std::string target;                // "node set 'top'", "block 'plate'" (for reports)
  double area = 0;                   // the total area of this rank's kept facets (m^2)
};

struct TemperatureTerm {
  std::vector<std::uint32_t> nodes;
  Expression expr;  // temperature change (K), expression of x, y, z, t
};

class Loads {
 public:
  std::vector<Prescription> rules;
  std::vector<PrescribedDof> dofs;  // sorted by (node, component), unique
  std::vector<BodyForceTerm> body_forces;
  std::vector<PressureTerm> pressures;

  // Value of a prescribed dof's expression at time t (cached when independent of t).
  double prescribed_value(const Model& m, std::size_t k, double t) const;
  // Body force density b (3 n) at time t, pressures included; zero where no term applies. No-op
  // without terms. Terms add in deck order, the body forces first.
  void body_force(const Model& m, double t, std::vector<double>& b) const;
  bool has_body_force() const { return !body_forces.empty() || !pressures.empty(); }

  // Temperature changes: later terms override earlier ones on the same node; nodes no term
  // names have dT = 0. dT is sized to the node count.
  std::vector<TemperatureTerm> temperature;
  void temperature_change(const Model& m, double t, std::vector<double>& dT) const;
  bool temperature_varies() const;

  // Called once the rules and dofs are final: caches time-independent values.
  void finalize(const Model& m);

 private:
  std::vector<double> cached_;  // per dof; NaN when the rule depends on t
};

}  // namespace peridot
