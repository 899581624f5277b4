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

// check_nodes' last test: the search grid over [lo, hi] with the model beyond the memory.
bool grid_beyond_memory(double nodes, double bonds, const double lo[3], const double hi[3],
                        double hmax) {
  if (nodes == 0 || !(hmax > 0)) return false;
  double cells = 1;
  for (int d = 0; d < 3; ++d) cells *= std::floor((hi[d] - lo[d]) / hmax) + 1;
  return beyond_memory(2.0 * (8.0 * cells + memory_estimate(nodes, bonds)));
}

}  // namespace

bool nodes_beyond_memory(const config::Config& cfg, std::span<const std::uint64_t> nodes,
                         const double lo[3], const double hi[3]) {
  double n = 0, bonds = 0, hmax = 0;
  bool node_file = false;
  for (std::size_t b = 0; b < cfg.blocks.size(); ++b) {
    const double reach = reach_of(cfg, cfg.blocks[b]);
    hmax = std::max(hmax, reach);
    n += static_cast<double>(nodes[b]);
    bonds += static_cast<double>(nodes[b]) *
             bonds_per_node(reach, cfg.blocks[b].spacing, cfg.discretization.dimension);
    node_file = node_file || cfg.blocks[b].node_file.has_value();
  }
  return (node_file && beyond_memory(memory_estimate(n, bonds))) ||
         grid_beyond_memory(n, bonds, lo, hi, hmax);
}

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
  if (!grid_beyond_memory(nodes, bonds, lo, hi, hmax)) return;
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
                      const std::vector<NodeLines>& lines) {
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
    // The node's line, from the rank that read it (a Gmsh mesh's nodes have none).
    double held = -1;
    if (bc.node_file) {
      const NodeLines& nl = lines[b];
      const auto k = static_cast<std::uint64_t>(index);
      if (k >= nl.first && k - nl.first < nl.line.size()) held = nl.line[k - nl.first];
      held = par::max(held);
    }
    if (held > 0) {
      const auto line = static_cast<std::int64_t>(held);  // exact: lines are below 2^53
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

}  // namespace peridot
