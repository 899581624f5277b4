#pragma once
// The model's energies at its current state, summed over every node of every rank (each a
// collective, reproducible for any number of threads and ranks: parallel/reduce.hpp). Both
// solvers' energy balances and the runs' history rows take them from here.
#include "peridot/model/model.hpp"

namespace peridot {

// Kinetic energy, sum of 1/2 rho V |v|^2 (J).
double kinetic_energy(const Model& m);
// Strain energy, sum of W V, with W the strain energy density of the last energy evaluation (J).
double strain_energy(const Model& m);
// Energy dissipated so far (J): broken bonds, plus what the materials' state counts as
// dissipated (plastic work, viscous dissipation: model/state.hpp), times V.
double dissipated_energy(const Model& m);

}  // namespace peridot
