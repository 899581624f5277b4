#pragma once
// The bonds' setup once the families exist (build_problem, problem.cpp): bonds dropped between
// blocks, bond weights (influence function, partial volumes, surface correction), weighted
// volumes of state-based nodes. Internal to problem/.
#include <cstddef>
#include <functional>
#include <memory>
#include <vector>

#include "peridot/config/config.hpp"
#include "peridot/material/material.hpp"
#include "peridot/model/model.hpp"
#include "peridot/parallel/decomposition.hpp"

namespace peridot {

// Radius of the sphere (3D) or disk (2D) of a lattice cell's volume (area): the cell as the
// overlap calculation sees it.
double cell_radius(double spacing, int dimension);

// Influence function x partial-volume fraction per bond (Model::bond_scale); left empty when
// every factor is 1. Both ends of a bond compute the same factor from the same numbers.
void compute_bond_scales(Model& m, const std::vector<std::unique_ptr<Material>>& mats,
                         const config::Discretization& disc);

// Energy-based surface correction (Madenci & Oterkus 2014, ch. 4), multiplied into bond_scale.
void apply_surface_correction(Model& m, const std::vector<std::unique_ptr<Material>>& mats,
                              const config::Config& cfg, const par::Halo& halo);

// Weighted volumes of state-based nodes: m_i = sum over intact bonds to state-based nodes of
// omega |xi|^2 V_j, or the continuum value where the material asks for it (context: block b's
// MaterialContext).
void compute_weighted_volumes(Model& m, const std::vector<std::unique_ptr<Material>>& mats,
                              const BondPairs& pairs, const par::Halo& halo,
                              const std::function<MaterialContext(std::size_t)>& context);

// Removes the bonds between blocks a and b (both directions) from the families; returns how
// many directed bonds it removed.
std::size_t drop_bonds_between(Model& m, std::size_t a, std::size_t b);

}  // namespace peridot
