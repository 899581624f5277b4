// The per-step evaluation of a built Problem (Peridigm's model evaluator): the force density
// of every node, the bonds held during quasi-static solves, the stable time step.
#include <algorithm>
#include <cmath>
#include <limits>

#include "peridot/problem/limits.hpp"
#include "peridot/problem/problem.hpp"

namespace peridot {

void Problem::compute_forces(const ForceCall& call, const std::vector<double>* body_force) {
  // Held bonds: the pairs' critical stretches (bonds between blocks) read as +infinity too.
  BondPairs held;
  if (call.hold_bonds) {
    held = pairs;
    std::fill(held.s0.begin(), held.s0.end(), kNoFailure);
  }
  const BondPairs& bond_pairs = call.hold_bonds ? held : pairs;
  int passes = 1;
  for (const auto& mat : materials) passes = std::max(passes, mat->passes());
  // The materials' per-node state that neighbours read, by when it is complete (model/state.hpp).
  auto exchange_state = [&](int after_pass) {
    for (std::size_t k = 0; k < model.state.size(); ++k) {
      StateArray& a = model.state[k];
      if (a.field.exchange != after_pass) continue;
      halo.exchange(after_pass == StateField::kBeforeForces ? a.now : a.written(),
                    a.field.components);
    }
  };
  if (!halo.empty()) {
    halo.exchange(model.u, 3);
    halo.exchange(model.v, 3);
    cell.move_images(model.u.data(), model.v.data(), model.num_nodes, model.time);
    if (!model.temperature_change.empty()) halo.exchange(model.temperature_change, 1);
    exchange_state(StateField::kBeforeForces);
  }
  // Between passes every owned node's state (dilatation) is complete: the ghosts' comes by the
  // exchange.
  for (int pass = 0; pass < passes; ++pass) {
    if (pass > 0 && !halo.empty()) {
      if (!model.dilatation.empty()) halo.exchange(model.dilatation, 1);
      for (const auto& mat : materials) mat->exchange_scratch(halo, pass - 1);
      exchange_state(pass - 1);
    }
    for (std::size_t b = 0; b < model.blocks.size(); ++b)
      if (pass < materials[b]->passes() && !is_rigid(b))
        materials[b]->compute_forces(model, model.blocks[b], bond_pairs, call, pass);
  }
  for (std::size_t b = 0; b < model.blocks.size(); ++b)
    if (is_rigid(b)) {
      const BlockInfo& blk = model.blocks[b];
      std::fill(model.f.begin() + static_cast<std::ptrdiff_t>(3 * blk.begin),
                model.f.begin() + static_cast<std::ptrdiff_t>(3 * blk.end), 0.0);
      std::fill(model.strain_energy_density.begin() + static_cast<std::ptrdiff_t>(blk.begin),
                model.strain_energy_density.begin() + static_cast<std::ptrdiff_t>(blk.end), 0.0);
    }
  if (contact) contact->add_forces(model, call.energy);
  if (body_force && !body_force->empty()) {
    const double* bf = body_force->data();
    double* f = model.f.data();
    const std::size_t n3 = 3 * model.num_nodes;
#pragma omp parallel for schedule(static)
    for (std::size_t k = 0; k < n3; ++k) f[k] += bf[k];
  }
}

double stable_time_step(const Model& m, const BondPairs& pairs) {
  double dt = std::numeric_limits<double>::infinity();
  for (const auto& b : m.blocks) dt = std::min(dt, stable_time_step(m, pairs, b.begin, b.end));
  return dt;
}

double stable_time_step(const Model& m, const BondPairs& pairs, std::size_t begin,
                        std::size_t end) {
  double dt = std::numeric_limits<double>::infinity();
#pragma omp parallel for reduction(min : dt) schedule(static)
  for (std::size_t i = begin; i < end; ++i) {
    const double sum = bond_stiffness(m, pairs, i);
    if (sum > 0) dt = std::min(dt, std::sqrt(2.0 * m.density[i] / sum));
  }
  return dt;
}

}  // namespace peridot
