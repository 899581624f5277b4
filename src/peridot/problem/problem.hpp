#pragma once
// Builds the Model and everything that acts on it from a typed Config: nodes (lattices or node
// files, jitter, Morton order), families, materials, pre-cracks, node sets, initial and
// boundary conditions.
#include <memory>
#include <string>
#include <vector>

#include "peridot/config/config.hpp"
#include "peridot/contact/contact.hpp"
#include "peridot/loading/loads.hpp"
#include "peridot/material/material.hpp"
#include "peridot/model/model.hpp"
#include "peridot/neighbor/periodic.hpp"
#include "peridot/parallel/decomposition.hpp"
#include "peridot/rigid/rigid.hpp"

namespace peridot {

struct Problem {
  Model model;
  std::vector<std::unique_ptr<Material>> materials;  // one per block, in block order
  BondPairs pairs;
  std::vector<NodeSetData> node_sets;
  Loads loads;
  double stable_time_step = 0;   // the smaller of the two below, without safety factor
  double bond_time_step = 0;     // Silling-Askari bound of the bonds
  double contact_time_step = 0;  // bound of the node-node contact (infinite without)
  double time_step = 0;          // what the run uses
  long steps = 0;
  std::vector<std::string> warnings;
  // Contact and rigid surfaces (null when the deck has none); rigid blocks (null when none).
  std::unique_ptr<contact::Contact> contact;
  std::unique_ptr<rigid::RigidBodies> rigid;
  // Distributed runs: the ghost exchange (empty on one process). compute_forces exchanges the
  // displacements, velocities and temperatures before the force pass and the state between
  // passes; setup exchanges the fixed per-node data (weighted volumes).
  par::Halo halo;
  // A periodic cell (neighbor/periodic.hpp): its box (no axis periodic otherwise) and the motion
  // of its images, which compute_forces applies after the exchange of u and v.
  neighbor::PeriodicBox periodic;
  neighbor::CellMotion cell;
  // Global figures, summed over the ranks (the model's own counts are this rank's).
  std::size_t global_nodes = 0, global_bonds = 0, global_precracked_bonds = 0;
  // The most node records this rank's setup held at once: distributed lattice blocks, its
  // region (problem/region.hpp); otherwise every node (and image).
  std::size_t setup_nodes_held = 0;

  // Internal force density of every node (materials), plus body forces at time t when given
  // a body-force array b (added into m.f), plus contact and surface forces. Rigid blocks take no
  // material force. call.energy: also fill strain_energy_density (and the contact energy);
  // call.hold_bonds (quasi-static solves): no bond fails, the materials' and the pairs' critical
  // stretches read as +infinity; bonds break in an evaluation without it.
  void compute_forces(const ForceCall& call, const std::vector<double>* body_force);
  void compute_forces(bool energy, const std::vector<double>* body_force) {
    compute_forces(ForceCall{energy, false}, body_force);
  }
  std::vector<std::uint8_t> rigid_block;  // per block
  bool is_rigid(std::size_t b) const;
  std::vector<std::size_t> rigid_block_indices() const {
    std::vector<std::size_t> out;
    for (std::size_t b = 0; b < rigid_block.size(); ++b)
      if (rigid_block[b]) out.push_back(b);
    return out;
  }
};

// Throws InputError for inputs that only show once the geometry exists (an empty block, a node
// set that selects nothing).
// options.whole_cloud: every rank generates every node even where its region would do (the
// reference that the region setup, problem/region.hpp, must equal bitwise).
struct BuildOptions {
  bool whole_cloud = false;
};
std::unique_ptr<Problem> build_problem(const config::Config& cfg, const BuildOptions& options = {});

// Silling-Askari stable time step: min over nodes of sqrt(2 rho_i / sum_j w_ij V_j c_ij / |xi_ij|)
// (w the bond weight: influence function, partial volume, surface correction).
double stable_time_step(const Model& m, const BondPairs& pairs);
// The same over the owned nodes [begin, end) (one block's).
double stable_time_step(const Model& m, const BondPairs& pairs, std::size_t begin, std::size_t end);

}  // namespace peridot
