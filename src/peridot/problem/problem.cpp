#include "peridot/problem/problem.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <numeric>
#include <optional>
#include <stdexcept>

#include "peridot/damage/precrack.hpp"
#include "peridot/geometry/lattice.hpp"
#include "peridot/loading/surface.hpp"
#include "peridot/neighbor/families.hpp"
#include "peridot/parallel/comm.hpp"
#include "peridot/problem/bonds.hpp"
#include "peridot/problem/conditions.hpp"
#include "peridot/problem/distribute.hpp"
#include "peridot/problem/limits.hpp"
#include "peridot/problem/mesh_sets.hpp"
#include "peridot/problem/periodic.hpp"
#include "peridot/problem/region.hpp"

namespace peridot {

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

// Steps 1-3 from the whole cloud (every rank generates or reads every node, then keeps its own
// and its ghosts): node files, meshes, periodic cells, pressures, one process.
void whole_cloud(Problem& problem, const config::Config& cfg, MeshSets& mesh_sets,
                 std::vector<std::int64_t>& first_id, std::vector<NodeLines>& lines,
                 std::vector<std::uint8_t>& facets) {
  Problem* prob = &problem;
  Model& m = prob->model;
  const auto& disc = cfg.discretization;
  const double thickness = disc.dimension == 2 ? disc.thickness : 0.0;
  std::vector<geometry::NodeCloud> clouds;
  std::size_t total = 0;
  // Pressures need the lattice points before jitter (loading/surface.hpp).
  const bool pressure = has_pressure(cfg);
  std::vector<std::vector<Vec3>> lattice_points;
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
  // Pressures: every node's lattice point and spacing, in the serial order.
  std::vector<Vec3> serial_points(pressure ? total : 0);
  std::vector<double> serial_spacing(pressure ? total : 0);
  for (std::size_t b = 0; b < clouds.size(); ++b) {
    auto& cloud = clouds[b];
    first_id.push_back(next_id);
    lines.push_back({0, std::move(cloud.line)});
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
  if (pressure)
    facets = exposed_facets(serial_points, serial_spacing, disc.dimension, std::size_t(-1),
                            smallest_spacing(cfg));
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

  prob->setup_nodes_held = total + images.size();  // every node on every rank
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
}
}  // namespace

std::unique_ptr<Problem> build_problem(const config::Config& cfg, const BuildOptions& options) {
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
  std::vector<std::int64_t> first_id;  // per block, its first node's global id
  std::vector<NodeLines> lines;        // per block, the node file's line of each node
  std::vector<std::uint8_t> facets;    // pressures: exposed facets (whole cloud: per serial index)
  std::optional<MeshSets> mesh_sets;
  mesh_sets.emplace(cfg);
  if (RegionSetup region; !options.whole_cloud && region_setup_applies(cfg) &&
                          build_region(m, prob->halo, cfg, *mesh_sets, region)) {
    first_id = std::move(region.first_id);
    lines = std::move(region.lines);
    facets = std::move(region.facets);  // the owned nodes'
    prob->setup_nodes_held = region.held;
  } else {
    mesh_sets.emplace(cfg);  // what the region setup read of the meshes' sets, forgotten
    whole_cloud(*prob, cfg, *mesh_sets, first_id, lines, facets);
    if (!facets.empty() && !m.global_index.empty()) {  // distributed: the owned nodes'
      std::vector<std::uint8_t> own(m.num_nodes);
      for (std::size_t i = 0; i < own.size(); ++i) own[i] = facets[m.global_index[i]];
      facets = std::move(own);
    }
  }
  std::size_t total = m.num_nodes;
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
  if (cfg.solver.type == "quasi_static" &&
      (cfg.solver.method == "newton" || cfg.solver.method == "newton_krylov"))
    for (std::size_t b = 0; b < cfg.blocks.size(); ++b)
      if (!cfg.blocks[b].rigid && !prob->materials[b]->has_tangent())
        throw InputError(cfg.solver.method_loc,
                         fmt::format("method: {} needs the tangent stiffness of every "
                                     "block, and block '{}' (material '{}', model '{}') has none: "
                                     "use method: relaxation",
                                     cfg.solver.method, cfg.blocks[b].name, cfg.blocks[b].material,
                                     prob->materials[b]->model_name()));

#ifndef PERIDOT_HAVE_PETSC
  // With PETSc, newton under mpirun is the distributed newton_krylov (run/quasi_static_run.cpp).
  if (par::distributed()) {
    if (cfg.solver.type == "quasi_static" && cfg.solver.method == "newton")
      throw InputError(cfg.solver.method_loc,
                       "method: newton runs on one process only in a build without PETSc: use "
                       "relaxation with mpirun, or run without mpirun");
  }
#endif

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
      mesh_sets->keep(data.nodes, m, static_cast<std::size_t>(&ns - cfg.node_sets.data()));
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
  apply_initial_conditions(*prob, cfg);

  // 8. Boundary conditions.
  build_loads(*prob, cfg, total, facets);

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
