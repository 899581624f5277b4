#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "peridot/material/correspondence.hpp"
#include "peridot/material/correspondence_sums.hpp"
#include "peridot/material/pmb.hpp"
#include "peridot/parallel/comm.hpp"

namespace peridot {

using namespace correspondence;

void CorrespondenceMaterial::setup(const Model& m, const BondPairs& pairs, std::size_t block) {
  const BlockInfo& blk = m.blocks[block];
  const auto& off = m.families.offset;
  const auto& nb = m.families.neighbor;
  const double* X = m.x.data();
  const double zeros[3] = {0, 0, 0};
  // The shape tensor over every bond of the node within its block (pre-cracks aside: a node
  // that a pre-crack leaves singular fails at the first evaluation, as at run time).
  std::uint64_t singular = 0;
  double first = std::numeric_limits<double>::infinity(), dt = first;
#pragma omp parallel for schedule(static) reduction(+ : singular) reduction(min : first, dt)
  for (std::size_t i = blk.begin; i < blk.end; ++i) {
    Sums s;
    double springs = 0;
    for (std::uint64_t k = off[i]; k < off[i + 1]; ++k) {
      const std::size_t j = nb[k];
      const double w = m.bond_scale.empty() ? 1.0 : m.bond_scale[k];
      double xi[3];
      for (int d = 0; d < 3; ++d) xi[d] = X[3 * j + d] - X[3 * i + d];
      if (m.block[j] != block) {
        springs += pairs.c_of(block, m.block[j]) * w * m.volume[j] / std::sqrt(dot3(xi, xi));
        continue;
      }
      s.add(w * m.volume[j], xi, zeros);
    }
    Mat3 Kinv, H;
    if (!shape_of(s, m.dimension, Kinv, H)) {
      ++singular;
      first = std::min(first, static_cast<double>(m.id[i]));
      continue;
    }
    // rho omega^2 <= p_modulus Q / lambda_min(K): the plane-wave bound of the correspondence
    // operator (|s(k)|^2 <= Q / lambda_min(K)); + 4 k Q: the control, whose energy is at most
    // that of springs k between the nodes; + 2 sum c w V/|xi|: the springs to other blocks, as
    // the Silling-Askari bound counts them.
    dt = std::min(dt, 2.0 / std::sqrt(rho_omega2(s, springs) / m.density[i]));
  }
  singular = par::sum(singular);
  if (singular > 0) {
    first = par::min(first);
    double at[3];
    for (int d = 0; d < 3; ++d) {
      double v = std::numeric_limits<double>::infinity();
      for (std::size_t i = blk.begin; i < blk.end; ++i)
        if (static_cast<double>(m.id[i]) == first) v = X[3 * i + d];
      at[d] = par::min(v);
    }
    throw std::invalid_argument(fmt::format(
        "the block is too thin for model correspondence: the shape tensor K = sum w xi (x) xi V "
        "of {} of its nodes is singular (the first at ({:g}, {:g}, {:g})); every node needs "
        "bonds in {} independent directions within its block",
        singular, at[0], at[1], at[2], m.dimension == 3 ? "three" : "two"));
  }
  dt_ = par::min(dt);
  // The statistical strength, over the block's nodes (or every local node in a distributed run,
  // so that the ghosts have theirs), from each node's serial index: the same on any ranks.
  strength_.clear();
  if (weibull_ > 0) {
    const bool ghosts = m.halo && !m.halo->empty();
    const std::size_t size = ghosts ? m.num_local() : blk.size();
    strength_base_ = ghosts ? 0 : blk.begin;
    strength_.resize(size);
    for (std::size_t k = 0; k < size; ++k) {
      const std::size_t i = strength_base_ + k;
      const std::uint64_t serial = m.global_index.empty() ? i : m.global_index[i];
      strength_[k] = weibull_strength(strength_seed_, serial, weibull_);
    }
  }
}

double CorrespondenceMaterial::stable_time_step(double elastic_bound) const {
  // The bound of setup (which counts the bonds to other blocks); the Silling-Askari bound of the
  // PMB micromodulus says nothing of this model. A rigid block has no setup.
  return dt_ > 0 ? dt_ : elastic_bound;
}

// The state arrays of this block (material/correspondence.cpp's evaluations: the per-node scratch
// `shape` holds K^-1 (9), H = F - I (9) and 1 where K is invertible; `force` holds B (9)).
void CorrespondenceMaterial::bind(MaterialState& state, std::size_t block) {
  failure_ = &state.at("node_failure", block);
  shape_ = &state.at("shape_inverse", block);
  force_ = &state.at("force_tensor", block);
  stress_ = &state.at("stress", block);
  von_mises_ = &state.at("von_mises_stress", block);
  // What only some variants declare (per-node arrays are shared by name across blocks, so bind
  // only what this block declared).
  defgrad_ = control_ == Control::Peridigm ? &state.at("displacement_gradient", block) : nullptr;
  cp_ = plastic_ ? &state.at("plastic_deformation", block) : nullptr;
  eqps_ = plastic_ ? &state.at("plastic_strain", block) : nullptr;
  work_ = plastic_ ? &state.at("plastic_work", block) : nullptr;
  stretch_z_ = plastic_ && plane_ == classical::Plane::Stress
                   ? &state.at("thickness_stretch", block)
                   : nullptr;
  jh2_damage_ = jh2_ ? &state.at("jh2_damage", block) : nullptr;
}

}  // namespace peridot
