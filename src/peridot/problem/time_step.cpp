// The stable time step of a built problem (problem/limits.hpp: contact_time_step,
// bond_stiffness, time_step_and_steps): each node's bond stiffness once, rigid blocks left out,
// lowered by each block's model, with the contact's bound; the step count from the deck.
#include "peridot/problem/limits.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <limits>
#include <numbers>

#include "peridot/core/timer.hpp"
#include "peridot/parallel/comm.hpp"
#include "peridot/problem/problem.hpp"

namespace peridot {

double contact_time_step(const Problem& p, const config::Config& cfg) {
  if (!p.contact || !p.contact->node_contact()) return std::numeric_limits<double>::infinity();
  const Model& m = p.model;
  const double R = cfg.contact.radius;
  const int dim = m.dimension;
  const std::size_t nb = m.blocks.size();
  double dt = std::numeric_limits<double>::infinity();
  for (const auto& pair : cfg.contact.pairs) {
    std::size_t ab[2] = {0, 0};
    for (std::size_t b = 0; b < nb; ++b) {
      if (m.blocks[b].name == pair[0]) ab[0] = b;
      if (m.blocks[b].name == pair[1]) ab[1] = b;
    }
    for (int side = 0; side < 2; ++side) {
      const std::size_t a = ab[side], b = ab[1 - side];
      if (p.is_rigid(a)) continue;  // moves as one body of the block's mass
      // The volume of b's nodes within R of a node: a ball of radius R (a disk times the
      // thickness in 2D), and at least one node of b.
      double vmax = 0;
      for (std::size_t j = m.blocks[b].begin; j < m.blocks[b].end; ++j)
        vmax = std::max(vmax, m.volume[j]);
      vmax = par::max(vmax);
      const double w =
          std::max(vmax, dim == 3 ? 4.0 / 3.0 * std::numbers::pi * R * R * R
                                  : std::numbers::pi * R * R * cfg.discretization.thickness);
      const double A = p.contact->coefficient(a, b);
      double rho = std::numeric_limits<double>::infinity();
      for (std::size_t i = m.blocks[a].begin; i < m.blocks[a].end; ++i)
        rho = std::min(rho, m.density[i]);
      rho = par::min(rho);
      if (A > 0 && std::isfinite(rho)) dt = std::min(dt, std::sqrt(2.0 * rho / (A * w)));
    }
  }
  return dt;
}

double bond_stiffness(const Model& m, const BondPairs& pairs, std::size_t i) {
  const auto& off = m.families.offset;
  const auto& nb = m.families.neighbor;
  double sum = 0;
  for (std::uint64_t k = off[i]; k < off[i + 1]; ++k) {
    const std::size_t j = nb[k];
    const double dx = m.x[3 * j] - m.x[3 * i], dy = m.x[3 * j + 1] - m.x[3 * i + 1],
                 dz = m.x[3 * j + 2] - m.x[3 * i + 2];
    const double w = m.bond_scale.empty() ? 1.0 : m.bond_scale[k];
    sum += w * m.volume[j] * pairs.c_of(m.block[i], m.block[j]) /
           std::sqrt(dx * dx + dy * dy + dz * dz);
  }
  return sum;
}

namespace {

// The node that sets the bonds' stable time step, over every rank: its time step, global id,
// block, volume and density (every rank gets the same).
struct Limiting {
  double dt = std::numeric_limits<double>::infinity();
  double id = -1, block = 0, volume = 0, density = 0, stiffness = 0;
  double stiffest_id = -1, stiffest_volume = 0;  // the neighbour of its largest bond term
  bool lowered_by_model = false;                 // the block's model lowered its bound
};

Limiting bond_time_step(const Problem& p) {
  const Model& m = p.model;
  const BondPairs& pairs = p.pairs;
  const auto& materials = p.materials;
  std::vector<double> node_dt(m.num_nodes), node_k(m.num_nodes);
  const auto& off = m.families.offset;
  const auto& nb = m.families.neighbor;
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < m.num_nodes; ++i) {
    const double sum = bond_stiffness(m, pairs, i);
    node_k[i] = sum;
    node_dt[i] =
        sum > 0 ? std::sqrt(2.0 * m.density[i] / sum) : std::numeric_limits<double>::infinity();
  }
  // Per block: the Silling-Askari bound of its nodes (NaN, an overflow of inf over inf, counts
  // as 0), which the block's model may lower (viscous bonds); the run's is the smallest. A
  // rigid block moves as one body under the resultant of its nodes' forces: its own bonds
  // carry no force and do not bound the step (its bonds to deformable blocks count at their
  // deformable ends). When every block is rigid their bound is kept, as a scale for the step.
  const double inf = std::numeric_limits<double>::infinity();
  bool all_rigid = true;
  for (std::size_t b = 0; b < m.blocks.size(); ++b) all_rigid = all_rigid && p.is_rigid(b);
  Limiting lim;
  std::size_t at = m.num_nodes;
  for (std::size_t b = 0; b < m.blocks.size(); ++b) {
    if (p.is_rigid(b) && !all_rigid) continue;
    double local = inf;
    std::size_t where = m.num_nodes;
    for (std::size_t i = m.blocks[b].begin; i < m.blocks[b].end; ++i) {
      const double dt = std::isnan(node_dt[i]) ? 0.0 : node_dt[i];
      if (dt < local) {
        local = dt;
        where = i;
      }
    }
    const double bound = par::min(local);
    const double lowered =
        std::isfinite(bound) && bound > 0 ? materials[b]->stable_time_step(bound) : bound;
    if (lowered < lim.dt) {
      lim.dt = lowered;
      lim.lowered_by_model = lowered < bound;
      at = local == bound ? where : m.num_nodes;
    }
  }
  const bool owner = at < m.num_nodes;
  lim.id = par::min(owner ? static_cast<double>(m.id[at]) : inf);
  const bool chosen = owner && static_cast<double>(m.id[at]) == lim.id;
  lim.block = par::min(chosen ? static_cast<double>(m.block[at]) : inf);
  lim.volume = par::min(chosen ? m.volume[at] : inf);
  lim.density = par::min(chosen ? m.density[at] : inf);
  lim.stiffness = par::min(chosen ? node_k[at] : inf);
  double sid = inf, svol = inf;
  if (chosen) {
    double most = -1;
    for (std::uint64_t k = off[at]; k < off[at + 1]; ++k) {
      const std::size_t j = nb[k];
      double xi[3];
      for (int e = 0; e < 3; ++e) xi[e] = m.x[3 * j + e] - m.x[3 * at + e];
      const double term = m.volume[j] * pairs.c_of(m.block[at], m.block[j]) /
                          std::sqrt(xi[0] * xi[0] + xi[1] * xi[1] + xi[2] * xi[2]);
      if (!(term <= most)) {
        most = term;
        sid = static_cast<double>(m.id[j]);
        svol = m.volume[j];
      }
    }
  }
  lim.stiffest_id = par::min(sid);
  lim.stiffest_volume = par::min(svol);
  return lim;
}

std::string limiting_text(const Limiting& lim, const Model& m) {
  if (!(lim.id >= 0) || !std::isfinite(lim.id) || !std::isfinite(lim.block)) return "";
  const BlockInfo& b = m.blocks[static_cast<std::size_t>(lim.block)];
  std::string stiffest;
  if (lim.stiffest_id >= 0 && std::isfinite(lim.stiffest_id))
    stiffest = fmt::format("; its stiffest bond is to node {}, of volume {:.4g} m^3",
                           static_cast<long long>(lim.stiffest_id), lim.stiffest_volume);
  return fmt::format(
      "node {} of block '{}' (density {:.4g} kg/m^3, volume {:.4g} m^3, bond "
      "stiffness {:.4g} N/m^6{}){}",
      static_cast<long long>(lim.id), b.name, lim.density, lim.volume, lim.stiffness, stiffest,
      lim.lowered_by_model ? ", lowered by the block's material model" : "");
}

}  // namespace

void time_step_and_steps(Problem& p, const config::Config& cfg) {
  const Model& m = p.model;
  const auto& s = cfg.solver;
  const Limiting lim = bond_time_step(p);
  p.bond_time_step = lim.dt;
  p.contact_time_step = contact_time_step(p, cfg);
  p.stable_time_step = std::min(p.bond_time_step, p.contact_time_step);
  const std::string limiting = limiting_text(lim, m);
  const bool contact_limits = p.contact_time_step < p.bond_time_step;
  if (!std::isfinite(p.bond_time_step)) {
    // No node has a bond: say why.
    std::size_t one = cfg.blocks.size();
    for (std::size_t b = 0; b < cfg.blocks.size(); ++b)
      if (par::sum(std::uint64_t{m.blocks[b].size()}) == 1 && cfg.blocks[b].shape) {
        one = b;
        break;
      }
    if (one < cfg.blocks.size()) {
      const auto& b = cfg.blocks[one];
      const geometry::Aabb box = b.shape->bounds();
      throw InputError(b.spacing_loc,
                       fmt::format("no node has a bond: block '{}' has a single node, since "
                                   "its spacing {:.4g} m is larger than its shape ({:.4g} x "
                                   "{:.4g} x {:.4g} m), and no stable time step exists",
                                   b.name, b.spacing, box.hi.x - box.lo.x, box.hi.y - box.lo.y,
                                   box.hi.z - box.lo.z));
    }
    throw InputError(cfg.blocks.front().horizon_loc,
                     fmt::format("no node has a bond: no two nodes lie within a horizon ({:.4g} "
                                 "m) of each other, so no stable time step exists",
                                 cfg.blocks.front().horizon));
  }
  if (!(p.stable_time_step >= DBL_MIN)) {
    if (contact_limits)
      throw InputError(cfg.contact.loc,
                       fmt::format("the contact's stable time step is {:.4g} s: the contact "
                                   "stiffness (spring_constant {:.4g} Pa) is out of range",
                                   p.contact_time_step, cfg.contact.spring_constant));
    const auto& b = cfg.blocks[static_cast<std::size_t>(lim.block)];
    throw InputError(b.loc, fmt::format("the stable time step is {:.4g} s, set by {}: the volumes, "
                                        "density or moduli are out of range (check the units)",
                                        p.stable_time_step, limiting));
  }
  const std::string why_dt =
      contact_limits
          ? fmt::format(
                "the stable time step {:.4g} s is the contact's (spring_constant {:.4g} "
                "Pa; the bonds' is {:.4g} s)",
                p.stable_time_step, cfg.contact.spring_constant, p.bond_time_step)
          : fmt::format("the stable time step {:.4g} s is set by {}", p.stable_time_step, limiting);
  // 2^53: the largest step count whose steps (and times) a double holds exactly.
  constexpr double kMaxSteps = 9007199254740992.0;
  // One step may overshoot final_time (the step count is rounded up), but not tenfold.
  constexpr double kOvershoot = 10;
  auto too_many = [&](const SourceLoc& at, double n, double dt) {
    throw InputError(at, fmt::format("the run would take {:.4g} steps of {:.4g} s, more than 2^53 "
                                     "(the most a run can count exactly); {}",
                                     n, dt, why_dt));
  };
  // A time step above the stable one: an error, or with allow_unstable_time_step a warning.
  auto unstable = [&](const SourceLoc& at, const std::string& what) {
    const std::string text =
        fmt::format("{} is {:.3g} times the stable time step: {}; the run would diverge", what,
                    p.time_step / p.stable_time_step, why_dt);
    if (!s.allow_unstable_time_step)
      throw InputError(at, text +
                               "; lower it, leave it out (the run then takes safety_factor x "
                               "the stable time step), or set "
                               "'solver.allow_unstable_time_step: true' to run it anyway");
    p.warnings.push_back(
        format_warning(at, text + " (allowed by solver.allow_unstable_time_step)"));
  };
  if (s.type == "quasi_static") {
    // Load steps: time_step is the increment of the load parameter t.
    if (static_cast<double>(*s.steps) > kMaxSteps)
      too_many(s.steps_loc, static_cast<double>(*s.steps), *s.final_time);
    p.steps = *s.steps;
    p.time_step = *s.final_time / static_cast<double>(p.steps);
  } else if (s.time_step) {
    p.time_step = *s.time_step;
    if (s.steps) {
      if (static_cast<double>(*s.steps) > kMaxSteps)
        too_many(s.steps_loc, static_cast<double>(*s.steps), p.time_step);
      p.steps = *s.steps;
    } else {
      const double n = std::ceil(*s.final_time / *s.time_step - 1e-9);
      if (!(n <= kMaxSteps)) too_many(s.final_time_loc, n, p.time_step);
      if (p.time_step > kOvershoot * *s.final_time)
        throw InputError(s.time_step_loc,
                         fmt::format("time_step {:.4g} s is more than {} times final_time {:.4g} "
                                     "s: the run would be one step, to {:.4g} s",
                                     p.time_step, kOvershoot, *s.final_time, p.time_step));
      p.steps = std::max(1L, static_cast<long>(n));
    }
    if (*s.time_step > p.stable_time_step)
      unstable(s.time_step_loc, fmt::format("time_step {:.4g} s", *s.time_step));
  } else if (s.steps) {
    if (static_cast<double>(*s.steps) > kMaxSteps)
      too_many(s.steps_loc, static_cast<double>(*s.steps), *s.final_time / *s.steps);
    p.steps = *s.steps;
    p.time_step = *s.final_time / static_cast<double>(*s.steps);
    if (p.time_step > p.stable_time_step)
      unstable(s.steps_loc, fmt::format("final_time / steps = {:.4g} s", p.time_step));
  } else {
    p.time_step = s.safety_factor * p.stable_time_step;
    const double n = std::ceil(*s.final_time / p.time_step - 1e-9);
    if (!(n <= kMaxSteps)) too_many(s.final_time_loc, n, p.time_step);
    if (p.time_step > kOvershoot * *s.final_time)
      throw InputError(s.final_time_loc,
                       fmt::format("final_time {:.4g} s is less than a tenth of one time step "
                                   "({:.4g} s = safety_factor x the stable time step): the run "
                                   "would be one step, to {:.4g} s; {}",
                                   *s.final_time, p.time_step, p.time_step, why_dt));
    p.steps = std::max(1L, static_cast<long>(n));
  }
}

}  // namespace peridot
