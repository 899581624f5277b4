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

namespace {

// Radius of a sphere (3D) or disk (2D) of a lattice cell's volume (area), as the overlap
// partial volume bonds cells that reach into the horizon.
double cell_reach(double spacing, int dimension) {
  return dimension == 3 ? spacing * std::cbrt(3.0 / (4.0 * std::numbers::pi))
                        : spacing / std::sqrt(std::numbers::pi);
}

double reach_of(const config::Config& cfg, const config::Block& b) {
  using PV = config::Discretization::PartialVolume;
  return b.horizon + (cfg.discretization.partial_volume == PV::Overlap
                          ? cell_reach(b.spacing, cfg.discretization.dimension)
                          : 0.0);
}

// Bonds of a node in the bulk: the lattice points within the horizon.
double bonds_per_node(double reach, double spacing, int dimension) {
  const double r = reach / spacing;
  return dimension == 3 ? 4.0 / 3.0 * std::numbers::pi * r * r * r : std::numbers::pi * r * r;
}

double memory_estimate(double nodes, double bonds) {
  return nodes * kBytesPerNode + bonds * kBytesPerBond;
}

std::string memory_available() {
  const std::size_t bytes = physical_memory_bytes();
  return bytes ? format_bytes(static_cast<double>(bytes)) : std::string("unknown");
}

bool beyond_memory(double bytes) {
  const std::size_t have = physical_memory_bytes();
  return !(bytes <= static_cast<double>(have ? have : std::numeric_limits<std::size_t>::max()));
}

}  // namespace

std::string format_bytes(double b) {
  const char* unit[] = {"B", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
  int u = 0;
  while (b >= 1024 && u < 6) {
    b /= 1024;
    ++u;
  }
  return u == 6 && b >= 1024 ? fmt::format("{:.3g} EiB", b) : fmt::format("{:.1f} {}", b, unit[u]);
}

void check_lattices(const config::Config& cfg) {
  const int dim = cfg.discretization.dimension;
  double nodes = 0, bonds = 0, largest = -1;
  std::size_t largest_block = 0;
  for (std::size_t bi = 0; bi < cfg.blocks.size(); ++bi) {
    const config::Block& b = cfg.blocks[bi];
    if (!b.shape) continue;  // node files: checked once read
    const double reach = reach_of(cfg, b);
    if (reach < b.spacing) {
      std::string hint;
      if (b.horizon_loc.key == "discretization.horizon_factor" &&
          cfg.discretization.horizon_factor >= b.spacing)
        hint = fmt::format(" (is 'horizon_factor: {}' meant as 'horizon: {}'?)",
                           cfg.discretization.horizon_factor, cfg.discretization.horizon_factor);
      throw InputError(b.horizon_loc,
                       fmt::format("block '{}' has a horizon of {:.4g} m, {:.3g} times its spacing "
                                   "{:.4g} m: no two lattice nodes lie within it, so no node "
                                   "would have a bond (a horizon is usually about 3 "
                                   "spacings){}",
                                   b.name, b.horizon, b.horizon / b.spacing, b.spacing, hint));
    }
    const geometry::Aabb box = b.shape->bounds();
    double count[3], points = 1;
    for (int d = 0; d < 3; ++d) {
      count[d] =
          d == 2 && dim == 2 ? 1.0 : std::max(1.0, std::round((box.hi[d] - box.lo[d]) / b.spacing));
      points *= count[d];
    }
    if (!(points <= 4294967295.0))
      throw InputError(b.spacing_loc,
                       fmt::format("at a spacing of {:.4g} m block '{}' ({:.4g} x {:.4g} x "
                                   "{:.4g} m) spans {:.3g} x {:.3g} x {:.3g} lattice points, "
                                   "{:.3g} in all: more than the 2^32 nodes a model can hold",
                                   b.spacing, b.name, box.hi.x - box.lo.x, box.hi.y - box.lo.y,
                                   box.hi.z - box.lo.z, count[0], count[1], count[2], points));
    const double cell = dim == 3 ? b.spacing * b.spacing * b.spacing : b.spacing * b.spacing;
    const double n = std::min(points, std::max(1.0, b.shape->volume() / cell));
    nodes += n;
    bonds += n * bonds_per_node(reach, b.spacing, dim);
    if (n > largest) {
      largest = n;
      largest_block = bi;
    }
  }
  const double bytes = memory_estimate(nodes, bonds);
  if (largest >= 0 && beyond_memory(bytes)) {
    const config::Block& b = cfg.blocks[largest_block];
    throw InputError(b.spacing_loc,
                     fmt::format("the model would need about {} of memory ({:.3g} nodes, {:.3g} "
                                 "bonds; block '{}' at a spacing of {:.4g} m and a horizon of "
                                 "{:.4g} m has {:.3g} nodes), more than the {} this machine "
                                 "has",
                                 format_bytes(bytes), nodes, bonds, b.name, b.spacing, b.horizon,
                                 largest, memory_available()));
  }
}

void check_nodes(const config::Config& cfg, const std::vector<geometry::NodeCloud>& clouds) {
  const int dim = cfg.discretization.dimension;
  double nodes = 0, bonds = 0, lo[3], hi[3], hmax = 0;
  for (int d = 0; d < 3; ++d) {
    lo[d] = std::numeric_limits<double>::infinity();
    hi[d] = -lo[d];
  }
  for (std::size_t bi = 0; bi < clouds.size(); ++bi) {
    const config::Block& b = cfg.blocks[bi];
    const geometry::NodeCloud& c = clouds[bi];
    for (std::size_t i = 0; i < c.volume.size(); ++i)
      if (!(c.volume[i] >= DBL_MIN) || !std::isfinite(c.volume[i])) {
        if (!c.line.empty())
          throw InputError(SourceLoc{*b.node_file, c.line[i], 1, ""},
                           fmt::format("node volume {:.4g} m^3 is below the smallest normal "
                                       "double ({:.4g}): the arithmetic on it would lose its "
                                       "digits",
                                       c.volume[i], DBL_MIN));
        throw InputError(
            dim == 2 ? cfg.discretization.thickness_loc : b.spacing_loc,
            fmt::format(
                "a node of block '{}' carries a volume of {:.4g} m^3 ({}, "
                "spacing {:.4g} m{}), below the smallest normal double: "
                "check the units",
                b.name, c.volume[i], dim == 2 ? "spacing^2 x thickness" : "spacing^3", b.spacing,
                dim == 2 ? fmt::format(", thickness {:.4g} m", cfg.discretization.thickness) : ""));
      }
    const double n = static_cast<double>(c.position.size());
    const double reach = reach_of(cfg, b);
    hmax = std::max(hmax, reach);
    nodes += n;
    bonds += n * bonds_per_node(reach, b.spacing, dim);
    for (const Vec3& p : c.position)
      for (int d = 0; d < 3; ++d) {
        lo[d] = std::min(lo[d], p[d]);
        hi[d] = std::max(hi[d], p[d]);
      }
  }
  // Node files: their size is known now.
  const double bytes = memory_estimate(nodes, bonds);
  if (beyond_memory(bytes))
    for (std::size_t bi = 0; bi < clouds.size(); ++bi)
      if (cfg.blocks[bi].node_file)
        throw InputError(cfg.blocks[bi].loc,
                         fmt::format("the model would need about {} of memory ({:.3g} nodes, "
                                     "{:.3g} bonds), more than the {} this machine has",
                                     format_bytes(bytes), nodes, bonds, memory_available()));
  if (nodes == 0 || !(hmax > 0)) return;
  // The neighbour search's cell grid: cells of the largest horizon over the bounding box.
  double cells = 1;
  for (int d = 0; d < 3; ++d) cells *= std::floor((hi[d] - lo[d]) / hmax) + 1;
  const double grid = 8.0 * cells;
  if (!beyond_memory(2.0 * (grid + bytes))) return;
  // Name the node farthest from the middle of the model (the median in each direction).
  std::vector<double> coord;
  Vec3 mid;
  for (int d = 0; d < 3; ++d) {
    coord.clear();
    for (const auto& c : clouds)
      for (const Vec3& p : c.position) coord.push_back(p[d]);
    std::nth_element(coord.begin(), coord.begin() + static_cast<long>(coord.size() / 2),
                     coord.end());
    mid[d] = coord[coord.size() / 2];
  }
  double far = -1;
  std::size_t far_block = 0, far_node = 0;
  for (std::size_t bi = 0; bi < clouds.size(); ++bi)
    for (std::size_t i = 0; i < clouds[bi].position.size(); ++i) {
      const double r = norm(clouds[bi].position[i] - mid);
      if (r > far) {
        far = r;
        far_block = bi;
        far_node = i;
      }
    }
  const geometry::NodeCloud& c = clouds[far_block];
  const Vec3 p = c.position[far_node];
  const std::string what = fmt::format(
      "a node at ({:.4g}, {:.4g}, {:.4g}) lies {:.3g} m from the middle of the "
      "model: the model then spans {:.3g} x {:.3g} x {:.3g} m, and its neighbour "
      "search would need {:.3g} cells of the horizon ({:.4g} m), about {} of "
      "memory ({} available)",
      p.x, p.y, p.z, far, hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2], cells, hmax,
      format_bytes(grid), memory_available());
  if (!c.line.empty())
    throw InputError(SourceLoc{*cfg.blocks[far_block].node_file, c.line[far_node], 1, ""}, what);
  throw InputError(cfg.blocks[far_block].loc,
                   what + fmt::format(" (block '{}')", cfg.blocks[far_block].name));
}

void check_materials(const config::Config& cfg,
                     const std::vector<std::unique_ptr<Material>>& materials) {
  for (std::size_t b = 0; b < materials.size(); ++b) {
    const Material& mat = *materials[b];
    const config::Block& blk = cfg.blocks[b];
    const SourceLoc& at = cfg.material(blk.material).loc;
    const std::string over =
        fmt::format("calibrated for block '{}' (horizon {:.4g} m{})", blk.name, blk.horizon,
                    cfg.discretization.dimension == 2
                        ? fmt::format(", thickness {:.4g} m", cfg.discretization.thickness)
                        : "");
    const double c = mat.micromodulus(), s0 = mat.critical_stretch();
    if (!(c >= DBL_MIN) || !std::isfinite(c))
      throw InputError(at, fmt::format("the micromodulus c = {:.4g} N/m^6, {}, is not a finite "
                                       "positive number: the moduli, horizon or thickness are "
                                       "out of range (check the units)",
                                       c, over));
    if (!(s0 > 0))
      throw InputError(at, fmt::format("the critical stretch {:.4g}, {}, is not a positive "
                                       "number: the fracture energy or the moduli are out of "
                                       "range (check the units)",
                                       s0, over));
  }
}

std::vector<std::string> overlap_warnings(const Model& m, const config::Config& cfg) {
  const std::size_t nb = m.blocks.size();
  std::vector<std::string> out;
  if (nb < 2) return out;
  // Per ordered pair (a, b), a < b: the nodes of b with a node of a closer than half a spacing.
  std::vector<std::uint64_t> close(nb * nb, 0);
  const auto& off = m.families.offset;
  const auto& nbr = m.families.neighbor;
  for (std::size_t i = 0; i < m.num_nodes; ++i) {
    const std::size_t b = m.block[i];
    for (std::uint64_t k = off[i]; k < off[i + 1]; ++k) {
      const std::size_t j = nbr[k], a = m.block[j];
      if (a >= b) continue;
      const double h = 0.5 * std::min(m.blocks[a].spacing, m.blocks[b].spacing);
      double r2 = 0;
      for (int e = 0; e < 3; ++e)
        r2 += (m.x[3 * j + e] - m.x[3 * i + e]) * (m.x[3 * j + e] - m.x[3 * i + e]);
      if (r2 < h * h) {
        ++close[a * nb + b];
        break;  // count each node of b once
      }
    }
  }
  close = par::sum(std::move(close));
  for (std::size_t b = 0; b < nb; ++b)
    for (std::size_t a = 0; a < b; ++a)
      if (close[a * nb + b])
        out.push_back(format_warning(
            cfg.blocks[b].loc,
            fmt::format("blocks '{}' and '{}' overlap: {} node(s) of '{}' lie within half a "
                        "spacing of a node of '{}', so that region has their mass twice and "
                        "bonds far shorter than the spacing (a much smaller stable time step); "
                        "use a 'difference' shape to cut one out of the other",
                        cfg.blocks[a].name, cfg.blocks[b].name, close[a * nb + b],
                        cfg.blocks[b].name, cfg.blocks[a].name)));
  return out;
}

void check_coincident(const Model& m, const config::Config& cfg,
                      const std::vector<std::int64_t>& first_id,
                      const std::vector<std::vector<int>>& lines) {
  // The first pair by the smaller global id, then the larger, over every rank: the same error
  // for any threads and ranks. Each pair is found from the families (the bonds of owned nodes).
  constexpr double kNone = std::numeric_limits<double>::infinity();
  double lo = kNone, hi = kNone;
  std::size_t at_i = 0, at_j = 0;
  const auto& off = m.families.offset;
  const auto& nbr = m.families.neighbor;
  for (std::size_t i = 0; i < m.num_nodes; ++i) {
    const double hi_b = m.blocks[m.block[i]].spacing;
    for (std::uint64_t k = off[i]; k < off[i + 1]; ++k) {
      const std::size_t j = nbr[k];
      const double tol = 1e-6 * std::min(hi_b, m.blocks[m.block[j]].spacing);
      double r2 = 0;
      for (int e = 0; e < 3; ++e)
        r2 += (m.x[3 * j + e] - m.x[3 * i + e]) * (m.x[3 * j + e] - m.x[3 * i + e]);
      if (!(r2 < tol * tol)) continue;
      const double a = static_cast<double>(std::min(m.id[i], m.id[j]));
      const double b = static_cast<double>(std::max(m.id[i], m.id[j]));
      if (a < lo || (a == lo && b < hi)) {
        lo = a;
        hi = b;
        at_i = m.id[i] < m.id[j] ? i : j;
        at_j = m.id[i] < m.id[j] ? j : i;
      }
    }
  }
  const double first = par::min(lo);
  if (first == kNone) return;
  const double second = par::min(lo == first ? hi : kNone);
  // A rank that holds the pair gives both nodes' positions and blocks (an element-wise max).
  std::vector<double> d(8, -kNone);
  if (lo == first && hi == second)
    d = {m.x[3 * at_i], m.x[3 * at_i + 1], m.x[3 * at_i + 2], static_cast<double>(m.block[at_i]),
         m.x[3 * at_j], m.x[3 * at_j + 1], m.x[3 * at_j + 2], static_cast<double>(m.block[at_j])};
  d = par::max(std::move(d));
  const std::int64_t ids[2] = {static_cast<std::int64_t>(first), static_cast<std::int64_t>(second)};
  std::string names[2];
  SourceLoc where;
  double spacing = kNone;
  for (int e = 0; e < 2; ++e) {
    const std::size_t b = static_cast<std::size_t>(d[4 * e + 3]);
    const config::Block& bc = cfg.blocks[b];
    spacing = std::min(spacing, bc.spacing);
    const std::int64_t index = ids[e] - first_id[b];
    if (bc.node_file && !lines[b].empty()) {  // a Gmsh mesh's nodes have no line
      const int line = lines[b][static_cast<std::size_t>(index)];
      names[e] = fmt::format("the node of line {} of '{}' (block '{}') at ({:.6g}, {:.6g}, {:.6g})",
                             line, *bc.node_file, bc.name, d[4 * e], d[4 * e + 1], d[4 * e + 2]);
      where = SourceLoc{*bc.node_file, line, 1, ""};
    } else {
      names[e] = fmt::format(
          "node {} of block '{}' (lattice point {} of the block) at ({:.6g}, "
          "{:.6g}, {:.6g})",
          ids[e], bc.name, index, d[4 * e], d[4 * e + 1], d[4 * e + 2]);
      where = bc.loc;
    }
  }
  const double dist = std::sqrt((d[4] - d[0]) * (d[4] - d[0]) + (d[5] - d[1]) * (d[5] - d[1]) +
                                (d[6] - d[2]) * (d[6] - d[2]));
  throw InputError(where, fmt::format("{} and {} coincide (distance {:.4g} m, less than 1e-6 of "
                                      "the spacing {:.4g} m): a bond of zero length has no "
                                      "direction and its force is not a number; remove one of them",
                                      names[0], names[1], dist, spacing));
}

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
