// The loads of a built Problem: node sets' nodes, initial and boundary conditions (pressures on
// the lattice's exposed facets).
#include "peridot/problem/conditions.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <numeric>
#include <stdexcept>

#include "peridot/loading/surface.hpp"
#include "peridot/parallel/comm.hpp"

namespace peridot {

namespace {

// A pressure condition on the given nodes: the nodes with exposed facets (facets: per owned
// node) that face `facing`, each with w = (A / V) sum_f n_f. Throws InputError for a node of a
// node-file block (it has no lattice facets) and when no facet is kept on any rank.
PressureTerm pressure_term(const Model& m, const config::Config& cfg,
                           const config::BoundaryCondition& bc,
                           const std::vector<std::uint32_t>& nodes,
                           const std::vector<std::uint8_t>& facets) {
  const auto& disc = cfg.discretization;
  PressureTerm term{{}, {}, Expression(*bc.expr[0], bc.expr_loc[0]), {}, 0.0};
  std::vector<std::uint64_t> from_file(cfg.blocks.size(), 0);  // per block, nodes of the set
  std::uint64_t kept = 0;
  for (std::uint32_t i : nodes) {
    const config::Block& blk = cfg.blocks[m.block[i]];
    if (blk.node_file) {
      ++from_file[m.block[i]];
      continue;
    }
    const std::uint8_t bits = facets[i];
    Vec3 normal;
    int count = 0;
    for (int k = 0; k < disc.dimension; ++k)
      for (int s : {1, -1}) {
        if (!(bits & facet_bit(k, s))) continue;
        if (bc.facing && !(s * (*bc.facing)[k] > 0)) continue;
        normal[k] += s;
        ++count;
      }
    if (count == 0) continue;
    kept += static_cast<std::uint64_t>(count);
    const double area =
        disc.dimension == 2 ? blk.spacing * disc.thickness : blk.spacing * blk.spacing;
    term.nodes.push_back(i);
    term.area += area * count;
    for (int c = 0; c < 3; ++c) term.w.push_back(area / m.volume[i] * normal[c]);
  }
  const std::string what = bc.target.node_set.empty()
                               ? fmt::format("block '{}'", bc.target.block)
                               : fmt::format("node set '{}'", bc.target.node_set);
  term.target = what;
  from_file = par::sum(std::move(from_file));
  for (std::size_t b = 0; b < from_file.size(); ++b)
    if (from_file[b])
      throw InputError(
          bc.loc,
          fmt::format(
              "a pressure needs the surface of a lattice, and {} comes from a node file "
              "(its nodes carry no facets): give the load as a body_force on the surface "
              "nodes",
              bc.target.node_set.empty()
                  ? what
                  : fmt::format("{} holds nodes of block '{}', which", what, cfg.blocks[b].name)));
  if (par::sum(kept) == 0)
    throw InputError(
        bc.loc,
        fmt::format("{} has no surface facet{}: a pressure pushes on the exposed faces of the "
                    "lattice cells of its nodes (docs/theory.md, \"Pressure loads\")",
                    what,
                    bc.facing ? fmt::format(" facing ({}, {}, {}) (key 'facing')", bc.facing->x,
                                            bc.facing->y, bc.facing->z)
                              : std::string(" (none of its nodes is on the body's surface)")));
  return term;
}

}  // namespace

// Selects the nodes of the given blocks (all when empty) inside region (all when null).
std::vector<std::uint32_t> select_nodes(const Model& m, const std::vector<std::size_t>& blocks,
                                        const geometry::Shape* region, double tol) {
  std::vector<std::uint32_t> out;
  for (std::size_t b = 0; b < m.blocks.size(); ++b) {
    if (!blocks.empty() && std::find(blocks.begin(), blocks.end(), b) == blocks.end()) continue;
    for (std::size_t i = m.blocks[b].begin; i < m.blocks[b].end; ++i)
      if (!region || region->contains({m.x[3 * i], m.x[3 * i + 1], m.x[3 * i + 2]}, tol))
        out.push_back(static_cast<std::uint32_t>(i));
  }
  return out;
}

std::size_t block_index(const config::Config& cfg, const std::string& name) {
  for (std::size_t b = 0; b < cfg.blocks.size(); ++b)
    if (cfg.blocks[b].name == name) return b;
  throw std::out_of_range("no block " + name);
}

std::vector<std::uint32_t> target_nodes(const Problem& p, const config::Config& cfg,
                                        const config::Target& t) {
  if (!t.node_set.empty()) {
    for (const auto& ns : p.node_sets)
      if (ns.name == t.node_set) return ns.nodes;
    throw std::out_of_range("no node set " + t.node_set);
  }
  const BlockInfo& b = p.model.blocks[block_index(cfg, t.block)];
  std::vector<std::uint32_t> out(b.size());
  std::iota(out.begin(), out.end(), static_cast<std::uint32_t>(b.begin));
  return out;
}

void apply_initial_conditions(Problem& p, const config::Config& cfg) {
  Model& m = p.model;
  for (const auto& ic : cfg.initial_conditions) {
    std::vector<double>& field = ic.kind == config::InitialCondition::Kind::Velocity ? m.v : m.u;
    for (int d = 0; d < 3; ++d) {
      const Expression e(ic.expr[d], ic.expr_loc[d]);
      for (std::uint32_t i : target_nodes(p, cfg, ic.target))
        field[3 * i + d] = e.checked(m.x[3 * i], m.x[3 * i + 1], m.x[3 * i + 2], 0.0, m.id[i]);
    }
  }
}

void build_loads(Problem& p, const config::Config& cfg, std::size_t total,
                 const std::vector<std::uint8_t>& facets) {
  Model& m = p.model;
  Loads& L = p.loads;
  std::vector<std::int64_t> owner(3 * total, -1);  // dof -> rule (last one wins)
  for (const auto& bc : cfg.boundary_conditions) {
    const auto nodes = target_nodes(p, cfg, bc.target);
    if (bc.kind == config::BoundaryCondition::Kind::Pressure) {
      L.pressures.push_back(pressure_term(m, cfg, bc, nodes, facets));
      continue;
    }
    for (int d = 0; d < 3; ++d) {
      if (!bc.expr[d]) continue;
      Expression e(*bc.expr[d], bc.expr_loc[d]);
      if (bc.kind == config::BoundaryCondition::Kind::Temperature) {
        L.temperature.push_back({nodes, std::move(e)});
        continue;
      }
      if (bc.kind == config::BoundaryCondition::Kind::BodyForce) {
        L.body_forces.push_back({d, nodes, std::move(e)});
        continue;
      }
      const auto kind = bc.kind == config::BoundaryCondition::Kind::Velocity
                            ? Prescription::Kind::Velocity
                            : Prescription::Kind::Displacement;
      L.rules.push_back({kind, d, std::move(e)});
      for (std::uint32_t i : nodes)
        owner[3 * i + d] = static_cast<std::int64_t>(L.rules.size() - 1);
    }
  }
  for (std::size_t k = 0; k < owner.size(); ++k)
    if (owner[k] >= 0)
      L.dofs.push_back({static_cast<std::uint32_t>(k / 3), static_cast<std::uint8_t>(k % 3),
                        static_cast<std::uint32_t>(owner[k])});
  L.finalize(m);
  if (!L.temperature.empty()) L.temperature_change(m, 0.0, m.temperature_change);
  // Every condition's value at t = 0, where the run starts: one that is NaN or infinite there
  // is an input error now rather than a NaN in the first frame.
  for (std::size_t k = 0; k < L.dofs.size(); ++k) L.prescribed_value(m, k, 0.0);
  std::vector<double> b;
  L.body_force(m, 0.0, b);
}

}  // namespace peridot
