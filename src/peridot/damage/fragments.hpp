#pragma once
// Fragments: the connected sets of nodes that intact bonds join, counting only nodes whose
// damage is below max_damage; the others are dust (a node whose bonds have all broken has
// damage 1). Each fragment is labelled by the smallest serial index among its nodes, and each
// dust node by -1, so that the labels, and everything computed from them, are the same on any
// number of threads and ranks.
//
// Labelling: every owned node starts with its serial index, or -1 when it is dust, and the
// ghosts take their owners' labels (the halo exchange). A union-find over this rank's nodes
// (owned and ghosts) then joins the two ends of each owned node's intact bonds when neither is
// dust. Each local set takes the smallest label among its nodes, the ghosts take their owners'
// labels again, and so on until no label changes on any rank: a fragment that spans k ranks
// settles within about k rounds, since bonds are listed at both ends and a label crosses a rank
// boundary in both directions.
//
// Statistics per fragment, at the current positions y = x + u (rank 0 sums in serial index
// order, deterministic):
//   nodes; volume V = sum V_i; mass M = sum rho_i V_i; equivalent diameter (6 V / pi)^(1/3);
//   centre sum m_i y_i / M; velocity sum m_i v_i / M (momentum over mass); kinetic energy
//   relative to its own centre of mass, sum 1/2 m_i |v_i - v|^2; largest extent, the longest
//   side of the box around its nodes.
#include <cstdint>
#include <vector>

#include "peridot/core/vec3.hpp"
#include "peridot/model/model.hpp"

namespace peridot {

struct Fragment {
  std::int64_t label = 0;  // smallest serial index of its nodes
  std::size_t nodes = 0;
  double volume = 0, mass = 0, diameter = 0, kinetic_energy = 0, extent = 0;
  Vec3 centre, velocity;
};

struct FragmentSummary {
  std::vector<Fragment> fragments;  // the heaviest first (equal masses: the smaller label)
  double dust_mass = 0, total_mass = 0;
  double largest_mass() const { return fragments.empty() ? 0.0 : fragments.front().mass; }
  double mean_mass() const;
};

// Collective. label: one per local node (owned, then ghosts), as doubles (exact below 2^53);
// damage: the owned nodes' damage (compute_damage).
void label_fragments(const Model& m, const std::vector<double>& damage, double max_damage,
                     std::vector<double>& label);

// Collective. Rank 0 gets the fragments and the masses; the other ranks an empty summary.
FragmentSummary fragment_statistics(const Model& m, const std::vector<double>& label);

}  // namespace peridot
