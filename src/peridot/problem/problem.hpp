#pragma once
// Builds the Model and everything that acts on it from a typed Config: nodes (lattices or node
// files, jitter, Morton order), families, materials, pre-cracks, node sets, initial and
// boundary conditions.
#include <memory>
#include <string>
#include <vector>

#include "peridot/config/config.hpp"
#include "peridot/loading/loads.hpp"
#include "peridot/material/material.hpp"
#include "peridot/model/model.hpp"

namespace peridot {

struct Problem {
  Model model;
  std::vector<std::unique_ptr<Material>> materials;  // one per block, in block order
  BondPairs pairs;
  std::vector<NodeSetData> node_sets;
  Loads loads;
  double stable_time_step = 0;  // Silling-Askari bound, without safety factor
  double time_step = 0;         // what the run uses
  long steps = 0;
  std::vector<std::string> warnings;

  // Internal force density of every node (materials), plus body forces at time t when given
  // a body-force array b (added into m.f). energy: also fill strain_energy_density.
  void compute_forces(bool energy, const std::vector<double>* body_force);
  // Quasi-static solves: while hold is set no bond fails (the materials' and the pairs'
  // critical stretches read as +infinity); bonds break when forces are computed without it.
  void hold_bonds(bool hold);

 private:
  std::vector<double> held_s0_;  // the pairs' critical stretches while bonds are held
};

// Throws InputError for inputs that only show once the geometry exists (an empty block, a node
// set that selects nothing).
std::unique_ptr<Problem> build_problem(const config::Config& cfg);

// Silling-Askari stable time step: min over nodes of sqrt(2 rho_i / sum_j w_ij V_j c_ij / |xi_ij|)
// (w the bond weight: influence function, partial volume, surface correction).
double stable_time_step(const Model& m, const BondPairs& pairs);

}  // namespace peridot
