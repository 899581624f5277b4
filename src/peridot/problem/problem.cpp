#include "peridot/problem/problem.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <numeric>
#include <stdexcept>

#include "peridot/damage/precrack.hpp"
#include "peridot/geometry/lattice.hpp"
#include "peridot/loading/surface.hpp"
#include "peridot/neighbor/families.hpp"
#include "peridot/parallel/comm.hpp"
#include "peridot/problem/distribute.hpp"
#include "peridot/problem/limits.hpp"
#include "peridot/problem/mesh_sets.hpp"
#include "peridot/problem/periodic.hpp"

namespace peridot {

void Problem::compute_forces(bool energy, const std::vector<double>* body_force) {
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
      if (!model.state_rows.empty()) halo.exchange(model.state_rows, 4);
      exchange_state(pass - 1);
    }
    for (std::size_t b = 0; b < model.blocks.size(); ++b)
      if (pass < materials[b]->passes() && !is_rigid(b))
        materials[b]->compute_forces(model, model.blocks[b], pairs, energy, pass);
  }
  for (std::size_t b = 0; b < model.blocks.size(); ++b)
    if (is_rigid(b)) {
      const BlockInfo& blk = model.blocks[b];
      std::fill(model.f.begin() + static_cast<std::ptrdiff_t>(3 * blk.begin),
                model.f.begin() + static_cast<std::ptrdiff_t>(3 * blk.end), 0.0);
      std::fill(model.strain_energy_density.begin() + static_cast<std::ptrdiff_t>(blk.begin),
                model.strain_energy_density.begin() + static_cast<std::ptrdiff_t>(blk.end), 0.0);
    }
  if (contact) contact->add_forces(model, energy);
  if (body_force && !body_force->empty()) {
    const double* bf = body_force->data();
    double* f = model.f.data();
    const std::size_t n3 = 3 * model.num_nodes;
#pragma omp parallel for schedule(static)
    for (std::size_t k = 0; k < n3; ++k) f[k] += bf[k];
  }
}

void Problem::hold_bonds(bool hold) {
  if (hold == model.hold_bonds) return;
  model.hold_bonds = hold;
  if (hold) {
    held_s0_ = pairs.s0;
    std::fill(pairs.s0.begin(), pairs.s0.end(), kNoFailure);
  } else {
    pairs.s0 = held_s0_;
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

namespace {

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

// A pressure condition on the given nodes: the nodes with exposed facets (facets: per serial
// index) that face `facing`, each with w = (A / V) sum_f n_f. Throws InputError for a node of a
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
    const std::uint8_t bits = facets[m.global_index.empty() ? i : m.global_index[i]];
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

// Radius of the sphere (3D) or disk (2D) of a lattice cell's volume (area): the cell as the
// overlap calculation sees it.
double cell_radius(double spacing, int dimension) {
  return dimension == 3 ? spacing * std::cbrt(3.0 / (4.0 * std::numbers::pi))
                        : spacing / std::sqrt(std::numbers::pi);
}

// Fraction of a neighbour's cell inside the horizon, the cell taken as a sphere (disk in 2D)
// of the same volume (area) centred at the neighbour, at distance r: the lens volume of two
// spheres (area of two disks) over the cell's. Symmetric in the two ends. At delta/dx = 3.5 and
// 6.5 the bulk weighted volume errs by +4.4% and +1.1% (exact cube overlap: +3.3%, +1.0%).
double overlap_fraction(double r, double delta, double spacing, int dimension) {
  const double rc = cell_radius(spacing, dimension), R = delta;
  if (r >= R + rc) return 0.0;
  if (r <= R - rc) return 1.0;
  if (dimension == 3) {
    const double lens = std::numbers::pi * (R + rc - r) * (R + rc - r) *
                        (r * r + 2 * r * rc - 3 * rc * rc + 2 * r * R + 6 * rc * R - 3 * R * R) /
                        (12 * r);
    return lens / (4.0 / 3.0 * std::numbers::pi * rc * rc * rc);
  }
  const double a = (r * r + rc * rc - R * R) / (2 * r * rc),
               b = (r * r + R * R - rc * rc) / (2 * r * R);
  const double area =
      rc * rc * std::acos(std::clamp(a, -1.0, 1.0)) + R * R * std::acos(std::clamp(b, -1.0, 1.0)) -
      0.5 * std::sqrt(std::max(0.0, (-r + rc + R) * (r + rc - R) * (r - rc + R) * (r + rc + R)));
  return area / (std::numbers::pi * rc * rc);
}

// Reference bond j - i and its squared length.
inline double reference_bond(const Model& m, std::size_t i, std::size_t j, double xi[3]) {
  double r2 = 0;
  for (int e = 0; e < 3; ++e) {
    xi[e] = m.x[3 * j + e] - m.x[3 * i + e];
    r2 += xi[e] * xi[e];
  }
  return r2;
}

// Influence function x partial-volume fraction per bond; left empty when every factor is 1.
// Both ends of a bond compute the same factor from the same numbers.
void compute_bond_scales(Model& m, const std::vector<std::unique_ptr<Material>>& mats,
                         const config::Discretization& disc) {
  using PV = config::Discretization::PartialVolume;
  bool needed = disc.partial_volume != PV::None || disc.surface_correction;
  for (const auto& mat : mats) needed |= mat->influence_function() != Influence::Constant;
  if (!needed) return;
  m.bond_scale.assign(m.num_bonds(), 1.0f);
  const auto& off = m.families.offset;
  const auto& nbr = m.families.neighbor;
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < m.num_nodes; ++i)
    for (std::uint64_t k = off[i]; k < off[i + 1]; ++k) {
      const std::size_t j = nbr[k];
      const BlockInfo& bi = m.blocks[m.block[i]];
      const BlockInfo& bj = m.blocks[m.block[j]];
      const double dx = m.x[3 * j] - m.x[3 * i], dy = m.x[3 * j + 1] - m.x[3 * i + 1],
                   dz = m.x[3 * j + 2] - m.x[3 * i + 2];
      const double r = std::sqrt(dx * dx + dy * dy + dz * dz);
      const double delta = std::max(bi.horizon, bj.horizon);
      const Influence wi = mats[m.block[i]]->influence_function();
      const Influence w = wi == mats[m.block[j]]->influence_function() ? wi : Influence::Constant;
      double scale = influence(w, std::min(r, delta), delta);
      if (disc.partial_volume == PV::Linear) {
        // Linear ramp (LAMMPS, Madenci-Oterkus): 1 up to delta - dx/2, (delta + dx/2 - r)/dx
        // up to delta.
        const double h = 0.5 * std::max(bi.spacing, bj.spacing);
        if (r > delta - h) scale *= (delta + h - r) / (2 * h);
      } else if (disc.partial_volume == PV::Overlap) {
        scale *= overlap_fraction(r, delta, std::max(bi.spacing, bj.spacing), m.dimension);
      }
      m.bond_scale[k] = static_cast<float>(scale);
    }
}

// Energy-based surface correction (Madenci & Oterkus 2014, ch. 4): for each direction d, the
// strain energy density of a uniform stretch along d at node i, against the bulk value, gives
// g_d(i) = W_bulk / W_i; a bond takes G = [sum_d (n_d / gbar_d)^2]^(-1/2), gbar_d the mean of
// its ends' factors and n its unit direction.
void apply_surface_correction(Model& m, const std::vector<std::unique_ptr<Material>>& mats,
                              const config::Config& cfg, const par::Halo& halo) {
  for (std::size_t b = 0; b < mats.size(); ++b)
    if (mats[b]->state_based())
      throw InputError(cfg.blocks[b].loc,
                       "discretization.surface_correction applies to bond-based models (pmb); "
                       "the LPS dilatation is normalised by its numerical weighted volume");
  const int dims = m.dimension;
  const double thickness = cfg.discretization.thickness;
  const auto& off = m.families.offset;
  const auto& nbr = m.families.neighbor;
  const std::size_t nloc = m.num_local();
  std::vector<double> g(static_cast<std::size_t>(dims) * nloc, 1.0);
  for (int d = 0; d < dims; ++d) {
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < m.num_nodes; ++i) {
      const BlockInfo& blk = m.blocks[m.block[i]];
      const Material& mat = *mats[m.block[i]];
      const double c = mat.micromodulus(), delta = blk.horizon;
      // Bulk value of 1/4 c sum omega s^2 |xi| V for s = xi_d^2/|xi|^2 (unit strain): the
      // direction average of cos^4 is 4 pi/5 in 3D, 3 pi/4 in 2D.
      const double bulk = dims == 3 ? 0.25 * c * (4.0 * std::numbers::pi / 5.0) *
                                          influence_moment(mat.influence_function(), 3, delta)
                                    : 0.25 * c * thickness * (3.0 * std::numbers::pi / 4.0) *
                                          influence_moment(mat.influence_function(), 2, delta);
      double w = 0;
      for (std::uint64_t k = off[i]; k < off[i + 1]; ++k) {
        const std::size_t j = nbr[k];
        double xi[3];
        const double r2 = reference_bond(m, i, j, xi);
        const double s = xi[d] * xi[d] / r2;
        w += 0.25 * c * m.bond_scale[k] * s * s * std::sqrt(r2) * m.volume[j];
      }
      g[static_cast<std::size_t>(d) * nloc + i] = w > 0 ? bulk / w : 1.0;
    }
    halo.exchange(g.data() + static_cast<std::size_t>(d) * nloc, 1);
  }
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < m.num_nodes; ++i)
    for (std::uint64_t k = off[i]; k < off[i + 1]; ++k) {
      const std::size_t j = nbr[k];
      double xi[3];
      const double r2 = reference_bond(m, i, j, xi);
      double sum = 0;
      for (int d = 0; d < dims; ++d) {
        const double gbar = 0.5 * (g[static_cast<std::size_t>(d) * nloc + i] +
                                   g[static_cast<std::size_t>(d) * nloc + j]);
        sum += xi[d] * xi[d] / r2 / (gbar * gbar);
      }
      m.bond_scale[k] = static_cast<float>(m.bond_scale[k] / std::sqrt(sum));
    }
}

// Weighted volumes of state-based nodes: m_i = sum over intact bonds to state-based nodes of
// omega |xi|^2 V_j, or the continuum value where the material asks for it.
template <class Context>
void compute_weighted_volumes(Model& m, const std::vector<std::unique_ptr<Material>>& mats,
                              const BondPairs& pairs, const par::Halo& halo, Context&& context) {
  bool any = false, lps = false;
  for (const auto& mat : mats) {
    any |= mat->state_based() || mat->own_weighted_volume();
    lps |= mat->state_based();
  }
  if (!any) return;
  const std::size_t nloc = m.num_local();
  m.weighted_volume.assign(nloc, 0.0);
  m.dilatation.assign(nloc, 0.0);
  if (lps) m.state_rows.assign(4 * nloc, 0.0);
  const auto& off = m.families.offset;
  const auto& nbr = m.families.neighbor;
  for (std::size_t b = 0; b < m.blocks.size(); ++b) {
    const Material& mat = *mats[b];
    const bool own = mat.own_weighted_volume();
    if (!mat.state_based() && !own) continue;
    const BlockInfo& blk = m.blocks[b];
    if (mat.analytic_weighted_volume()) {
      const double value = analytic_weighted_volume(mat.influence_function(), context(b));
      std::fill(m.weighted_volume.begin() + static_cast<std::ptrdiff_t>(blk.begin),
                m.weighted_volume.begin() + static_cast<std::ptrdiff_t>(blk.end), value);
      continue;
    }
#pragma omp parallel for schedule(static)
    for (std::size_t i = blk.begin; i < blk.end; ++i) {
      double sum = 0;
      for (std::uint64_t k = off[i]; k < off[i + 1]; ++k) {
        const std::size_t j = nbr[k];
        // LPS: bonds to every LPS block; the other state-based models: bonds within the block.
        if (!m.intact[k] || (own ? m.block[j] != b : !pairs.state_based[m.block[j]])) continue;
        double xi[3];
        const double r2 = reference_bond(m, i, j, xi);
        sum += (m.bond_scale.empty() ? 1.0 : m.bond_scale[k]) * r2 * m.volume[j];
      }
      // A node with no state-based bond keeps m = 1 (its dilatation stays 0).
      m.weighted_volume[i] = sum > 0 ? sum : 1.0;
    }
  }
  halo.exchange(m.weighted_volume, 1);
  m.inverse_weighted_volume.resize(nloc);
  for (std::size_t i = 0; i < nloc; ++i)
    m.inverse_weighted_volume[i] = m.weighted_volume[i] > 0 ? 1.0 / m.weighted_volume[i] : 0.0;
}

// Removes the bonds between blocks a and b (both directions) from the families.
std::size_t drop_bonds_between(Model& m, std::size_t a, std::size_t b) {
  auto& fam = m.families;
  std::vector<std::uint64_t> off(m.num_nodes + 1, 0);
  std::size_t at = 0, dropped = 0;
  for (std::size_t i = 0; i < m.num_nodes; ++i) {
    const std::size_t bi = m.block[i];
    for (std::uint64_t k = fam.offset[i]; k < fam.offset[i + 1]; ++k) {
      const std::size_t bj = m.block[fam.neighbor[k]];
      if ((bi == a && bj == b) || (bi == b && bj == a)) {
        ++dropped;
        continue;
      }
      fam.neighbor[at++] = fam.neighbor[k];
    }
    off[i + 1] = at;
  }
  fam.neighbor.resize(at);
  fam.neighbor.shrink_to_fit();
  fam.offset = std::move(off);
  return dropped;
}

}  // namespace

bool Problem::is_rigid(std::size_t b) const {
  return b < rigid_block.size() && rigid_block[b];
}

namespace {
// Contact, surfaces and rigid blocks (after node sets and conditions).
void build_contact(Problem& prob, const config::Config& cfg) {
  Model& m = prob.model;
  std::vector<std::size_t> rigid;
  prob.rigid_block.assign(cfg.blocks.size(), 0);
  for (std::size_t b = 0; b < cfg.blocks.size(); ++b)
    if (cfg.blocks[b].rigid) {
      rigid.push_back(b);
      prob.rigid_block[b] = 1;
      const BlockInfo& blk = m.blocks[b];
      // The first other block bonded to it, over every rank (the error is everyone's).
      double other = std::numeric_limits<double>::infinity();
      for (std::size_t i = blk.begin; i < blk.end; ++i)
        for (std::uint64_t k = m.families.offset[i]; k < m.families.offset[i + 1]; ++k)
          if (m.block[m.families.neighbor[k]] != b)
            other = std::min(other, static_cast<double>(m.block[m.families.neighbor[k]]));
      other = par::min(other);
      if (std::isfinite(other))
        throw InputError(cfg.blocks[b].loc,
                         fmt::format("rigid block '{}' is bonded to block '{}': keep rigid "
                                     "blocks more than a horizon away from other blocks",
                                     blk.name, m.blocks[static_cast<std::size_t>(other)].name));
      if (par::sum(std::uint64_t{blk.size()}) < 3)
        throw InputError(cfg.blocks[b].loc, "a rigid block needs at least 3 nodes");
    }
  std::uint64_t on_rigid = prob.loads.dofs.size();  // the first prescribed dof on a rigid block
  for (std::size_t k = 0; k < prob.loads.dofs.size(); ++k)
    if (prob.rigid_block[m.block[prob.loads.dofs[k].node]]) {
      on_rigid = k;
      break;
    }
  // Which block, as every rank sees it: the lowest rigid block index any rank found.
  double rigid_hit = on_rigid < prob.loads.dofs.size()
                         ? static_cast<double>(m.block[prob.loads.dofs[on_rigid].node])
                         : std::numeric_limits<double>::infinity();
  rigid_hit = par::min(rigid_hit);
  if (std::isfinite(rigid_hit)) {
    const auto rb = static_cast<std::size_t>(rigid_hit);
    {
      const config::BoundaryCondition* where = nullptr;
      for (const auto& bc : cfg.boundary_conditions)
        if (bc.kind == config::BoundaryCondition::Kind::Velocity ||
            bc.kind == config::BoundaryCondition::Kind::Displacement)
          where = &bc;
      throw InputError(where ? where->loc : cfg.blocks[rb].loc,
                       fmt::format("a prescribed velocity or displacement acts on rigid block "
                                   "'{}': rigid blocks move only by the forces on them",
                                   m.blocks[rb].name));
    }
  }
  if (!rigid.empty()) {
    prob.rigid = std::make_unique<rigid::RigidBodies>(rigid);
    try {
      prob.rigid->initialize(m);  // checks the inertia; the solver initialises again
    } catch (const std::invalid_argument& e) {
      throw InputError(cfg.blocks[rigid.front()].loc, e.what());
    }
  }
  std::optional<contact::Settings> settings;
  if (cfg.contact.enabled) {
    contact::Settings s;
    s.form =
        cfg.contact.pmb_form ? contact::Settings::Form::Pmb : contact::Settings::Form::Peridigm;
    s.radius = cfg.contact.radius;
    s.spring_constant = cfg.contact.spring_constant;
    s.search_radius = cfg.contact.search_radius;
    s.horizon = cfg.contact.horizon;
    s.search_every = cfg.contact.search_every;
    s.bonded = cfg.contact.bonded;
    for (const auto& p : cfg.contact.pairs)
      s.pairs.push_back({block_index(cfg, p[0]), block_index(cfg, p[1])});
    s.friction = cfg.contact.pair_friction;
    settings = s;
  }
  std::vector<contact::Surface> surfaces;
  for (const auto& sc : cfg.surfaces) {
    contact::Surface sf;
    sf.kind = sc.sphere ? contact::Surface::Kind::Sphere : contact::Surface::Kind::Plane;
    sf.name = sc.name;
    for (int d = 0; d < 3; ++d) {
      sf.position.emplace_back(sc.position[d], sc.position_loc[d]);
      sf.position.back().checked(0, 0, 0, 0.0);  // where the run starts
    }
    sf.normal = sc.normal;
    sf.radius = sc.radius;
    sf.stiffness = sc.stiffness;
    sf.friction = sc.friction;
    sf.acts_on.assign(cfg.blocks.size(), sc.blocks.empty() ? 1 : 0);
    for (const auto& b : sc.blocks) sf.acts_on[block_index(cfg, b)] = 1;
    surfaces.push_back(std::move(sf));
  }
  if (settings || !surfaces.empty())
    prob.contact = std::make_unique<contact::Contact>(m, settings, std::move(surfaces));
}
}  // namespace

std::unique_ptr<Problem> build_problem(const config::Config& cfg) {
  auto prob = std::make_unique<Problem>();
  Model& m = prob->model;

  const auto& disc = cfg.discretization;
  const double thickness = disc.dimension == 2 ? disc.thickness : 0.0;
  auto context = [&](std::size_t b) {
    MaterialContext ctx;
    ctx.horizon = cfg.blocks[b].horizon;
    ctx.spacing = cfg.blocks[b].spacing;
    ctx.dimension = disc.dimension;
    ctx.thickness = thickness;
    ctx.plane_strain = disc.plane_strain;
    return ctx;
  };
  m.dimension = disc.dimension;

  // 1. Nodes, block by block (after the checks that refuse a lattice beyond the limits).
  // What periodic cells do not do yet (before any node is made).
  if (disc.is_periodic()) {
    if (cfg.contact.enabled)
      throw InputError(cfg.contact.loc,
                       "node-to-node contact does not reach across a periodic cell's faces yet: "
                       "a periodic model (discretization.periodic) runs without `contact`");
    if (cfg.solver.type == "quasi_static" && disc.periodic_strain_rate != 0)
      throw InputError(disc.periodic_loc,
                       "the periodic cell's strain_rate moves its images with time, which only "
                       "the explicit solver follows: a quasi-static periodic cell keeps its size");
  }

  check_lattices(cfg);
  std::vector<geometry::NodeCloud> clouds;
  std::size_t total = 0;
  // Pressures need the lattice points before jitter (loading/surface.hpp).
  const bool pressure = std::any_of(cfg.boundary_conditions.begin(), cfg.boundary_conditions.end(),
                                    [](const config::BoundaryCondition& bc) {
                                      return bc.kind == config::BoundaryCondition::Kind::Pressure;
                                    });
  std::vector<std::vector<Vec3>> lattice_points;
  // Node sets of mesh sets (geometry/mesh.hpp): per node set, the global ids it selects.
  MeshSets mesh_sets(cfg);
  for (std::size_t b = 0; b < cfg.blocks.size(); ++b) {
    const auto& bc = cfg.blocks[b];
    geometry::NodeCloud cloud = bc.mesh ? mesh_sets.read(b, total)
                                : bc.node_file
                                    ? geometry::read_node_file(*bc.node_file, bc.node_file_block)
                                    : geometry::fill_lattice(*bc.shape, bc.spacing, thickness);
    if (cloud.position.empty())
      throw InputError(bc.loc, bc.node_file ? "the node file gives this block no nodes"
                                            : fmt::format("the block has no nodes: its shape "
                                                          "holds no lattice point at spacing {}",
                                                          bc.spacing));
    if (pressure) lattice_points.push_back(cloud.position);
    if (!bc.node_file)
      geometry::apply_jitter(cloud, bc.spacing, disc.jitter, disc.seed + 0x9e3779b97f4a7c15ULL * b,
                             disc.dimension);
    if (disc.dimension == 2)
      for (const Vec3& p : cloud.position)
        if (p.z != 0)
          throw InputError(bc.loc, fmt::format("a 2D model's nodes lie at z = 0; the node file "
                                               "has a node at z = {}",
                                               p.z));
    total += cloud.position.size();
    clouds.push_back(std::move(cloud));
  }
  mesh_sets.check_found();
  check_nodes(cfg, clouds);
  if (total > std::numeric_limits<std::uint32_t>::max())
    throw InputError(cfg.blocks.front().loc, "more than 2^32 nodes");
  if (cfg.blocks.size() > std::numeric_limits<std::uint16_t>::max())
    throw InputError(cfg.blocks.back().loc, "too many blocks");

  // 2. Order: blocks in deck order, each along a Morton curve; ids in generation order.
  m.num_nodes = total;
  m.x.resize(3 * total);
  m.volume.resize(total);
  m.density.resize(total);
  m.block.resize(total);
  m.id.resize(total);
  std::size_t at = 0;
  std::int64_t next_id = 0;
  // Where each node came from, for the errors that name a node (check_coincident).
  std::vector<std::int64_t> first_id;
  std::vector<std::vector<int>> lines;
  // Pressures: every node's lattice point and spacing, in the serial order.
  std::vector<Vec3> serial_points(pressure ? total : 0);
  std::vector<double> serial_spacing(pressure ? total : 0);
  for (std::size_t b = 0; b < clouds.size(); ++b) {
    auto& cloud = clouds[b];
    first_id.push_back(next_id);
    lines.push_back(std::move(cloud.line));
    std::vector<double> xs(3 * cloud.position.size());
    for (std::size_t i = 0; i < cloud.position.size(); ++i)
      for (int d = 0; d < 3; ++d) xs[3 * i + d] = cloud.position[i][d];
    const auto order = neighbor::morton_order(xs, cfg.blocks[b].spacing);
    BlockInfo info;
    info.name = cfg.blocks[b].name;
    info.material = b;
    info.spacing = cfg.blocks[b].spacing;
    info.horizon = cfg.blocks[b].horizon;
    info.begin = at;
    const double rho = cfg.material(cfg.blocks[b].material).density;
    for (std::uint32_t src : order) {
      for (int d = 0; d < 3; ++d) m.x[3 * at + d] = xs[3 * src + d];
      m.volume[at] = cloud.volume[src];
      m.density[at] = rho;
      m.block[at] = static_cast<std::uint16_t>(b);
      m.id[at] = next_id + src;
      if (pressure) {
        serial_points[at] = lattice_points[b][src];
        serial_spacing[at] = cfg.blocks[b].spacing;
      }
      ++at;
    }
    next_id += static_cast<std::int64_t>(cloud.position.size());
    info.end = at;
    m.blocks.push_back(info);
  }
  clouds.clear();
  lattice_points.clear();
  // Every node's exposed facets, on the whole body before distribution: the same on any number
  // of ranks.
  const std::vector<std::uint8_t> facets =
      exposed_facets(serial_points, serial_spacing, disc.dimension);
  serial_points = {};
  serial_spacing = {};

  // Each node's search radius: with overlap partial volumes, cells that reach into the horizon
  // are bonded too.
  std::vector<double> horizon(total);
  for (const auto& b : m.blocks)
    std::fill(horizon.begin() + static_cast<std::ptrdiff_t>(b.begin),
              horizon.begin() + static_cast<std::ptrdiff_t>(b.end),
              b.horizon + (disc.partial_volume == config::Discretization::PartialVolume::Overlap
                               ? cell_radius(b.spacing, disc.dimension) * (1 - 1e-12)
                               : 0.0));
  // A periodic cell's images (neighbor/periodic.hpp), after the nodes: x shifted, the rest the
  // sources'.
  const double reach = *std::max_element(horizon.begin(), horizon.end());
  if (disc.is_periodic()) prob->periodic = periodic_box(cfg, m, reach);
  const neighbor::Images images = disc.is_periodic()
                                      ? neighbor::periodic_images(m.x, prob->periodic, reach)
                                      : neighbor::Images{};
  if (images.size() > std::numeric_limits<std::uint32_t>::max() - total)
    throw InputError(disc.periodic_loc, "more than 2^32 nodes and images");
  for (std::size_t k = 0; k < images.size(); ++k) {
    const std::size_t src = images.source[k];
    for (int d = 0; d < 3; ++d) m.x.push_back(m.x[3 * src + d] + images.shift[3 * k + d]);
    m.volume.push_back(m.volume[src]);
    m.density.push_back(m.density[src]);
    m.block.push_back(m.block[src]);
    m.id.push_back(m.id[src]);
  }

  // 3. Families (distributed runs: this rank's nodes, its ghosts and the exchange plan;
  //    periodic cells: the images the families reach are ghosts too, on any number of ranks).
  {
    for (std::uint32_t src : images.source) horizon.push_back(horizon[src]);
    if (par::distributed() || images.size() > 0) {
      std::vector<std::uint32_t> points;
      distribute(m, horizon, prob->halo, images.source, &points);
      if (images.size() > 0) {
        // Each ghost's offset from its source: an image's shift, zero for another rank's node.
        prob->cell.strain_rate = disc.periodic_strain_rate;
        prob->cell.ghost_shift.assign(3 * points.size(), 0.0);
        for (std::size_t g = 0; g < points.size(); ++g)
          if (points[g] >= total)
            for (int d = 0; d < 3; ++d)
              prob->cell.ghost_shift[3 * g + d] = images.shift[3 * (points[g] - total) + d];
      }
    } else {
      m.families = neighbor::find_families(m.x, horizon);
    }
    horizon = {};
  }
  const std::size_t nloc = m.num_local();
  m.halo = &prob->halo;
  check_coincident(m, cfg, first_id, lines);
  lines.clear();
  for (auto& w : overlap_warnings(m, cfg)) prob->warnings.push_back(std::move(w));
  for (const auto& in : cfg.interfaces)
    if (in.kind == config::Interface::Kind::Unbonded)
      drop_bonds_between(m, block_index(cfg, in.a), block_index(cfg, in.b));
  m.intact.assign(m.num_bonds(), kBondIntact);
  total = m.num_nodes;  // owned nodes from here on
  m.u.assign(3 * nloc, 0.0);
  m.v.assign(3 * nloc, 0.0);
  m.f.assign(3 * nloc, 0.0);
  m.strain_energy_density.assign(nloc, 0.0);
  m.dissipated.assign(nloc, 0.0);

  // 4. Materials and bond pairs (mixing rule across blocks: mean micromodulus, weaker s0).
  for (std::size_t b = 0; b < cfg.blocks.size(); ++b)
    prob->materials.push_back(make_material(cfg.material(cfg.blocks[b].material), context(b)));
  check_materials(cfg, prob->materials);
  const std::size_t nb = m.blocks.size();
  prob->pairs.num_blocks = nb;
  prob->pairs.c.resize(nb * nb);
  prob->pairs.s0.resize(nb * nb);
  for (const auto& mat : prob->materials) {
    prob->pairs.state_based.push_back(mat->state_based() ? 1 : 0);
    prob->pairs.state_a.push_back(mat->state_a());
    prob->pairs.state_b.push_back(mat->state_b());
    prob->pairs.alpha.push_back(mat->thermal_expansion());
  }
  {
    // Blocks whose bonds all stay inside them (after unbonded interfaces are dropped).
    std::vector<std::uint8_t> crosses(nb, 0);
    const auto& off = m.families.offset;
    const auto& nbr = m.families.neighbor;
    for (std::size_t i = 0; i < m.num_nodes; ++i)
      for (std::uint64_t k = off[i]; k < off[i + 1]; ++k)
        if (m.block[nbr[k]] != m.block[i]) crosses[m.block[i]] = 1;
    for (std::size_t b = 0; b < nb; ++b)
      prob->pairs.isolated.push_back(par::any(crosses[b] != 0) ? 0 : 1);
  }
  for (std::size_t a = 0; a < nb; ++a)
    for (std::size_t b = 0; b < nb; ++b) {
      prob->pairs.c[a * nb + b] =
          0.5 * (prob->materials[a]->micromodulus() + prob->materials[b]->micromodulus());
      prob->pairs.s0[a * nb + b] =
          std::min(prob->materials[a]->critical_stretch(), prob->materials[b]->critical_stretch());
    }
  for (const auto& in : cfg.interfaces) {
    if (in.kind == config::Interface::Kind::Unbonded) continue;
    const std::size_t a = block_index(cfg, in.a), b = block_index(cfg, in.b);
    double s0 = in.value;
    if (in.kind == config::Interface::Kind::FractureEnergy) {
      // The PMB relation with the pair's micromodulus, over the longer horizon of the two
      // (the reach of the bonds between them).
      MaterialContext ctx = context(cfg.blocks[a].horizon >= cfg.blocks[b].horizon ? a : b);
      s0 = pmb_critical_stretch(in.value, prob->pairs.c[a * nb + b], Influence::Constant, ctx);
    }
    prob->pairs.s0[a * nb + b] = prob->pairs.s0[b * nb + a] = s0;
  }

  // What distributed runs do not do yet (every rank sees the same deck, so every rank throws).
  // Newton needs every deformable block's tangent stiffness (solver/tangent.cpp).
  if (cfg.solver.type == "quasi_static" && cfg.solver.method == "newton")
    for (std::size_t b = 0; b < cfg.blocks.size(); ++b)
      if (!cfg.blocks[b].rigid && !prob->materials[b]->has_tangent())
        throw InputError(cfg.solver.method_loc,
                         fmt::format("method: newton needs the tangent stiffness of every "
                                     "block, and block '{}' (material '{}', model '{}') has none: "
                                     "use method: relaxation",
                                     cfg.blocks[b].name, cfg.blocks[b].material,
                                     prob->materials[b]->model_name()));

  if (par::distributed()) {
    if (cfg.solver.type == "quasi_static" && cfg.solver.method == "newton")
      throw InputError(cfg.solver.method_loc,
                       "method: newton runs on one process only: use relaxation with "
                       "mpirun, or run without mpirun");
  }

  // 5. Bond weights (influence function, partial volumes, surface correction), pre-cracks,
  //    weighted volumes.
  compute_bond_scales(m, prob->materials, disc);
  if (disc.surface_correction) apply_surface_correction(m, prob->materials, cfg, prob->halo);
  // In a periodic cell each pre-crack also stands at its periodic copies, so that a bond and
  // its twin across a face (the partner's bond to the node's image) are cut alike.
  std::vector<CrackPlane> planes;
  std::vector<std::size_t> plane_of;  // the pre-crack of each plane
  for (std::size_t c = 0; c < cfg.precracks.size(); ++c)
    for (const Vec3& shift : periodic_copies(prob->periodic)) {
      const auto& p = cfg.precracks[c];
      planes.push_back({p.corner + shift, p.edge1, p.edge2});
      plane_of.push_back(c);
    }
  {
    std::vector<std::size_t> cuts, crossing(cfg.precracks.size(), 0);
    m.precracked_bonds = cut_bonds(m, planes, &cuts);
    for (std::size_t k = 0; k < cuts.size(); ++k) crossing[plane_of[k]] += cuts[k];
    const auto global = par::sum(std::vector<std::uint64_t>(crossing.begin(), crossing.end()));
    for (std::size_t c = 0; c < global.size(); ++c)
      if (global[c] == 0)
        prob->warnings.push_back(format_warning(cfg.precracks[c].loc,
                                                "this pre-crack cuts no bond: it does not cross "
                                                "the body (check its corner and edges)"));
  }
  compute_weighted_volumes(m, prob->materials, prob->pairs, prob->halo, context);
  // The materials' internal state (model/state.hpp): per-bond arrays over the bonds of each
  // block's nodes, per-node arrays over every local node.
  for (std::size_t b = 0; b < m.blocks.size(); ++b) {
    const BlockInfo& blk = m.blocks[b];
    for (const StateField& f : prob->materials[b]->state_fields()) {
      try {
        m.state.declare(f, b, nloc, m.families.offset[blk.begin], m.families.offset[blk.end]);
      } catch (const std::invalid_argument& e) {
        throw InputError(cfg.blocks[b].loc, e.what());
      }
    }
  }
  for (std::size_t b = 0; b < m.blocks.size(); ++b) {
    prob->materials[b]->bind(m.state, b);
    // A rigid block's material computes no force.
    if (cfg.blocks[b].rigid) continue;
    try {
      prob->materials[b]->setup(m, prob->pairs, b);
    } catch (const std::invalid_argument& e) {
      throw InputError(cfg.blocks[b].loc, e.what());
    }
  }

  // 6. Node sets.
  for (const auto& ns : cfg.node_sets) {
    std::vector<std::size_t> blocks;
    double tol = std::numeric_limits<double>::infinity();
    for (const auto& name : ns.blocks) blocks.push_back(block_index(cfg, name));
    for (const auto& b : m.blocks) tol = std::min(tol, 1e-6 * b.spacing);
    NodeSetData data;
    data.name = ns.name;
    data.nodes = select_nodes(m, blocks, ns.region.get(), tol);
    if (!ns.mesh_set.empty())
      mesh_sets.keep(data.nodes, m, static_cast<std::size_t>(&ns - cfg.node_sets.data()));
    data.global_size = par::sum(std::uint64_t{data.nodes.size()});
    if (data.global_size == 0) {
      // A block reduced to one node by a spacing larger than its shape is the likely cause.
      std::string single;
      for (std::size_t b = 0; b < cfg.blocks.size() && single.empty(); ++b)
        if ((blocks.empty() || std::find(blocks.begin(), blocks.end(), b) != blocks.end()) &&
            cfg.blocks[b].shape && par::sum(std::uint64_t{m.blocks[b].size()}) == 1)
          single = fmt::format(
              "; block '{}' has a single node: its spacing {:.4g} m is larger "
              "than its shape",
              cfg.blocks[b].name, cfg.blocks[b].spacing);
      throw InputError(ns.loc, fmt::format("node set '{}' selects no node{}{}", ns.name,
                                           ns.region ? " (its region holds no node of its "
                                                       "blocks)"
                                                     : "",
                                           single));
    }
    prob->node_sets.push_back(std::move(data));
  }

  // No-fail regions: every bond with an end in one of these sets never breaks (pre-cracks
  // still cut it).
  if (!cfg.no_fail.empty()) {
    std::vector<double> keep(nloc, 0.0);  // as doubles: the ghosts' come by the exchange
    for (const auto& name : cfg.no_fail)
      for (const auto& ns : prob->node_sets)
        if (ns.name == name)
          for (std::uint32_t i : ns.nodes) keep[i] = 1;
    prob->halo.exchange(keep, 1);
    const auto& off = m.families.offset;
    const auto& nbr = m.families.neighbor;
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < total; ++i)
      for (std::uint64_t k = off[i]; k < off[i + 1]; ++k)
        if (m.intact[k] && (keep[i] != 0 || keep[nbr[k]] != 0)) m.intact[k] = kBondNoFail;
  }

  // 7. Initial conditions, in deck order.
  for (const auto& ic : cfg.initial_conditions) {
    std::vector<double>& field = ic.kind == config::InitialCondition::Kind::Velocity ? m.v : m.u;
    for (int d = 0; d < 3; ++d) {
      const Expression e(ic.expr[d], ic.expr_loc[d]);
      for (std::uint32_t i : target_nodes(*prob, cfg, ic.target))
        field[3 * i + d] = e.checked(m.x[3 * i], m.x[3 * i + 1], m.x[3 * i + 2], 0.0, m.id[i]);
    }
  }

  // 8. Boundary conditions.
  {
    Loads& L = prob->loads;
    std::vector<std::int64_t> owner(3 * total, -1);  // dof -> rule (last one wins)
    for (const auto& bc : cfg.boundary_conditions) {
      const auto nodes = target_nodes(*prob, cfg, bc.target);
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

  build_contact(*prob, cfg);

  // 9. Time step and step count (problem/limits.hpp: every derived quantity in range).
  {
    const auto g =
        par::sum(std::vector<std::uint64_t>{m.num_nodes, m.num_bonds(), m.precracked_bonds});
    prob->global_nodes = g[0];
    prob->global_bonds = g[1];
    prob->global_precracked_bonds = g[2];
  }
  time_step_and_steps(*prob, cfg);
  // Friction acts on velocities over a time step: a quasi-static run has neither.
  if (cfg.solver.type == "quasi_static" && prob->contact && prob->contact->friction()) {
    SourceLoc where = cfg.contact.loc;
    for (const auto& sf : cfg.surfaces)
      if (sf.friction > 0) {
        where = sf.loc;
        break;
      }
    prob->warnings.push_back(format_warning(
        where, "friction acts in explicit runs only: this quasi-static run ignores it"));
  }
  std::size_t lonely = 0;
  for (std::size_t i = 0; i < total; ++i)
    lonely += m.families.offset[i + 1] == m.families.offset[i] ? 1 : 0;
  lonely = par::sum(std::uint64_t{lonely});
  if (lonely)
    prob->warnings.push_back(
        fmt::format("warning: {} node(s) have no bond and will not move unless "
                    "prescribed",
                    lonely));
  return prob;
}

}  // namespace peridot
