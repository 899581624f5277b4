#pragma once
// Fragments: the connected components of the graph whose edges are the intact bonds (a bond
// connects its two nodes while it carries force, kBondIntact or kBondNoFail). Each node's
// fragment is labelled by the smallest serial index among the fragment's nodes, so that the
// labels, and everything computed from them, are the same on any number of threads and ranks.
//
// Labelling: a union-find over this rank's nodes (owned and ghosts) joined by the owned nodes'
// intact bonds; each local component takes the smallest label among its nodes; the ghosts take
// their owners' labels (the halo exchange); repeated until no label changes on any rank. A
// fragment that spans k ranks settles within about k rounds (bonds are listed at both ends, so
// a label crosses a rank boundary in both directions).
//
// Statistics per fragment (the fragment's nodes, current positions y = x + u):
//   nodes, volume V = sum V_i, mass M = sum rho_i V_i, centre sum m_i y_i / M,
//   velocity sum m_i v_i / M (momentum / mass), kinetic energy sum 1/2 m_i |v_i|^2,
// summed on rank 0 in serial index order (deterministic).
#include <cstdint>
#include <vector>

#include "peridot/core/vec3.hpp"
#include "peridot/model/model.hpp"

namespace peridot {

struct Fragment {
  std::int64_t label = 0;  // smallest serial index of its nodes
  std::size_t nodes = 0;
  double volume = 0, mass = 0, kinetic_energy = 0;
  Vec3 centre, velocity;
};

// Collective. label: one per local node (owned, then ghosts), as doubles (exact below 2^53).
void label_fragments(const Model& m, std::vector<double>& label);

// Collective. Rank 0 gets every fragment, the heaviest first (ties: the smaller label); the
// other ranks get an empty list.
std::vector<Fragment> fragment_statistics(const Model& m, const std::vector<double>& label);

}  // namespace peridot
