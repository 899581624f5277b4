#include "peridot/problem/region.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <limits>
#include <tuple>
#include <utility>

#include "peridot/geometry/lattice.hpp"
#include "peridot/loading/surface.hpp"
#include "peridot/neighbor/families.hpp"
#include "peridot/parallel/comm.hpp"
#include "peridot/problem/bonds.hpp"
#include "peridot/problem/limits.hpp"
#include "peridot/problem/region_wire.hpp"

namespace peridot {

bool has_pressure(const config::Config& cfg) {
  return std::any_of(cfg.boundary_conditions.begin(), cfg.boundary_conditions.end(),
                     [](const config::BoundaryCondition& bc) {
                       return bc.kind == config::BoundaryCondition::Kind::Pressure;
                     });
}

double smallest_spacing(const config::Config& cfg) {
  double h = std::numeric_limits<double>::infinity();
  for (const auto& b : cfg.blocks) h = std::min(h, b.spacing);
  return h;
}

bool region_setup_applies(const config::Config& cfg) {
  if (!par::distributed() || cfg.discretization.is_periodic() || cfg.blocks.empty()) return false;
  double horizon = 0, spacing = 0;
  for (const auto& b : cfg.blocks) {
    if (!b.shape && !b.node_file) return false;
    horizon = std::max(horizon, b.horizon);
    spacing = std::max(spacing, b.spacing);
  }
  // A point that decides a facet of node i lies, per axis, within 1.5 of i's spacings of i's
  // lattice point (below kFacetReach), and jitter moves each node by at most jitter spacings
  // per axis. The near nodes of build_region are those inside a rank's box of owned nodes
  // grown by the reach (at least the largest horizon) on each axis: a per-axis test, which such
  // a horizon passes. (Were `near` ever narrowed by distance, the bound would need
  // sqrt(3) jitter per node.)
  return !has_pressure(cfg) ||
         horizon >= (kFacetReach + 2 * cfg.discretization.jitter) * spacing * (1 + 1e-9);
}

namespace {

using namespace region_wire;

constexpr std::uint64_t kGolden = 0x9e3779b97f4a7c15ULL;
// 1b. This rank's part of a node file's block: the lines that start in its 1/P of the file's
//     bytes (geometry::read_node_file_part), numbered from the lines of the parts before it;
//     its nodes' generation indices from the nodes of the parts before it. False where some
//     rank's part is not what read_node_file reads without an error (a malformed line, a
//     node off z = 0 in 2D, a volume below the smallest normal double) or the block has no
//     node: the whole cloud then reads the files and throws read_node_file's and check_nodes'
//     errors, naming the file and the line, as one process does.
bool read_node_file_share(const config::Config& cfg, std::size_t b, std::vector<Node>& nodes,
                          NodeLines& lines, std::uint64_t& in_block) {
  const auto& bc = cfg.blocks[b];
  geometry::NodeCloud cloud;
  bool bad = false;
  {
    geometry::NodeFilePart part;
    try {
      part = geometry::read_node_file_part(*bc.node_file, par::rank(), par::size());
    } catch (const InputError&) {
      bad = true;  // a folder, or no file to open
    }
    std::uint64_t all_lines = 0;
    const std::uint64_t first_line = 1 + before_me(part.lines, all_lines);
    try {
      if (!bad)
        geometry::parse_node_file_part(*bc.node_file, part, static_cast<std::int64_t>(first_line),
                                       bc.node_file_block, cloud);
    } catch (const InputError&) {
      bad = true;
    }
  }
  for (std::size_t i = 0; i < cloud.position.size() && !bad; ++i)
    bad = (cfg.discretization.dimension == 2 && cloud.position[i].z != 0) ||
          !(cloud.volume[i] >= DBL_MIN) || !std::isfinite(cloud.volume[i]);
  if (par::any(bad)) return false;
  const std::uint64_t first = before_me(cloud.position.size(), in_block);
  if (in_block == 0) return false;
  for (std::size_t i = 0; i < cloud.position.size(); ++i) {
    Node n;
    n.block = static_cast<std::uint16_t>(b);
    n.gen = static_cast<std::uint32_t>(first + i);
    for (int d = 0; d < 3; ++d) n.x[d] = n.p[d] = cloud.position[i][d];
    n.volume = cloud.volume[i];
    nodes.push_back(n);
  }
  lines.first = first;
  lines.line = std::move(cloud.line);
  return true;
}

// 1. This rank's share of every lattice: a block of each lattice's rows (j, k), a pencil along
//    x, jittered as the whole lattice would be: each row's first node index comes from every
//    row's count (one value per row of the lattice); and its part of every node file's block.
//    in_block: each block's node count. False where the whole cloud must read the node files.
bool generate_shares(const config::Config& cfg, MeshSets& mesh_sets, std::vector<double>& volume,
                     std::vector<std::uint64_t>& in_block, std::vector<Node>& nodes,
                     std::vector<NodeLines>& lines, std::size_t& held) {
  const auto& disc = cfg.discretization;
  const double thickness = disc.dimension == 2 ? disc.thickness : 0.0;
  const auto parts = static_cast<long>(par::size()), me = static_cast<long>(par::rank());
  const std::size_t nb = cfg.blocks.size();
  in_block.assign(nb, 0);
  volume.assign(nb, 0.0);
  lines.assign(nb, {});
  std::uint64_t total = 0;
  for (std::size_t b = 0; b < nb; ++b) {
    const auto& bc = cfg.blocks[b];
    if (bc.mesh) {
      // The mesh readers (Gmsh's API, the .inp and Exodus readers) read the whole mesh: every
      // rank reads it, with the global ids of its mesh sets' nodes, and keeps its 1/P of the
      // elements in the mesh's order.
      geometry::NodeCloud cloud;
      try {
        cloud = mesh_sets.read(b, total);
      } catch (const InputError&) {
        return false;  // every rank alike: the whole cloud names it
      }
      const std::size_t n = cloud.position.size();
      held = std::max(held, nodes.size() + n);
      for (std::size_t k = 0; k < n; ++k)
        if ((disc.dimension == 2 && cloud.position[k].z != 0) || !(cloud.volume[k] >= DBL_MIN) ||
            !std::isfinite(cloud.volume[k]))
          return false;
      if (n == 0) return false;
      in_block[b] = n;
      const std::size_t k0 = n * static_cast<std::size_t>(me) / static_cast<std::size_t>(parts),
                        k1 = n * static_cast<std::size_t>(me + 1) / static_cast<std::size_t>(parts);
      for (std::size_t k = k0; k < k1; ++k) {
        Node node;
        node.block = static_cast<std::uint16_t>(b);
        node.gen = static_cast<std::uint32_t>(k);
        for (int d = 0; d < 3; ++d) node.x[d] = node.p[d] = cloud.position[k][d];
        node.volume = cloud.volume[k];
        nodes.push_back(node);
      }
      if (!cloud.line.empty()) {  // an .inp's elements: their lines
        lines[b].first = k0;
        lines[b].line.assign(cloud.line.begin() + static_cast<std::ptrdiff_t>(k0),
                             cloud.line.begin() + static_cast<std::ptrdiff_t>(k1));
      }
      total += n;
      continue;
    }
    if (bc.node_file) {
      if (!read_node_file_share(cfg, b, nodes, lines[b], in_block[b])) return false;
      total += in_block[b];
      continue;
    }
    const geometry::LatticeGrid g = geometry::lattice_grid(*bc.shape, bc.spacing, thickness);
    volume[b] = g.volume;
    // Rank r's rows: a block of the n1 x n2 rows (j, k), the ranks a p1 x p2 grid over them
    // (p1 p2 = P, the blocks as near square as the divisors of P allow), so that a share's
    // halo is small against it.
    long p1 = 1;
    for (long d = 1; d <= parts; ++d)
      if (parts % d == 0) {
        auto skew = [&](long q) {
          const double a = static_cast<double>(g.n[1]) / static_cast<double>(q),
                       c = static_cast<double>(g.n[2]) / static_cast<double>(parts / q);
          return std::abs(std::log(a / c));
        };
        if (skew(d) < skew(p1)) p1 = d;
      }
    auto rows_of = [&](long r) {
      std::vector<long> rows;
      const long r1 = r % p1, r2 = r / p1, p2 = parts / p1;
      for (long k = g.n[2] * r2 / p2; k < g.n[2] * (r2 + 1) / p2; ++k)
        for (long j = g.n[1] * r1 / p1; j < g.n[1] * (r1 + 1) / p1; ++j)
          rows.push_back(j + g.n[1] * k);
      return rows;  // ascending
    };
    const std::vector<long> mine = rows_of(me);
    geometry::NodeCloud share;
    std::vector<std::uint32_t> row_count;
    for (long row : mine) {
      const std::size_t before_row = share.position.size();
      geometry::fill_lattice_rows(*bc.shape, g, row, row + 1, share);
      row_count.push_back(static_cast<std::uint32_t>(share.position.size() - before_row));
    }
    // Every row's count, in lattice order; a row's first node index is the sum before it.
    const std::vector<std::uint32_t> counts = par::allgatherv(row_count);
    std::vector<std::uint64_t> first(static_cast<std::size_t>(g.rows()) + 1, 0);
    {
      std::size_t at = 0;
      for (long r = 0; r < parts; ++r)
        for (long row : rows_of(r)) first[static_cast<std::size_t>(row) + 1] = counts[at++];
      for (std::size_t row = 0; row + 1 < first.size(); ++row) first[row + 1] += first[row];
    }
    in_block[b] = first.back();
    if (in_block[b] == 0)
      throw InputError(bc.loc, fmt::format("the block has no nodes: its shape holds no lattice "
                                           "point at spacing {}",
                                           bc.spacing));
    total += in_block[b];
    std::size_t at = 0;
    for (std::size_t r = 0; r < mine.size(); ++r) {
      geometry::NodeCloud row;
      row.position.assign(share.position.begin() + static_cast<std::ptrdiff_t>(at),
                          share.position.begin() + static_cast<std::ptrdiff_t>(at + row_count[r]));
      const std::uint64_t gen = first[static_cast<std::size_t>(mine[r])];
      // The lattice points before jitter, for pressures' facets (without jitter, x itself).
      std::vector<Vec3> before_jitter;
      if (disc.jitter > 0) before_jitter = row.position;
      geometry::apply_jitter(row, bc.spacing, disc.jitter, disc.seed + kGolden * b, disc.dimension,
                             gen);
      for (std::size_t i = 0; i < row.position.size(); ++i) {
        Node n;
        n.block = static_cast<std::uint16_t>(b);
        n.gen = static_cast<std::uint32_t>(gen + i);
        for (int d = 0; d < 3; ++d) {
          n.x[d] = row.position[i][d];
          n.p[d] = before_jitter.empty() ? n.x[d] : before_jitter[i][d];
        }
        nodes.push_back(n);
      }
      at += row_count[r];
    }
  }
  mesh_sets.check_found();
  if (total > std::numeric_limits<std::uint32_t>::max())
    throw InputError(cfg.blocks.front().loc, "more than 2^32 nodes");
  return true;
}

// 2. The serial order without gathering: a sample sort by (block, key, generation index), after
//    which this rank holds a run of the serial order, numbered by an exclusive scan of the runs.
template <class Key>
void sort_into_serial_order(const Wire& wire, std::vector<Node>& nodes, Key&& key) {
  const auto parts = static_cast<std::size_t>(par::size()),
             me = static_cast<std::size_t>(par::rank());
  for (Node& n : nodes) key(n);
  std::sort(nodes.begin(), nodes.end(), before);
  constexpr std::size_t kSamples = 64;  // per rank
  std::vector<double> mine;
  const std::size_t k = std::min(kSamples, nodes.size());
  for (std::size_t s = 0; s < k; ++s) wire.pack(nodes[(2 * s + 1) * nodes.size() / (2 * k)], mine);
  const std::vector<double> all = par::allgatherv(mine);
  std::vector<Node> samples;
  for (std::size_t i = 0; i + wire.width <= all.size(); i += wire.width) {
    Node n = wire.unpack(&all[i]);
    key(n);
    samples.push_back(n);
  }
  std::sort(samples.begin(), samples.end(), before);
  std::vector<Node> splitters;
  for (std::size_t r = 1; r < parts && !samples.empty(); ++r)
    splitters.push_back(samples[r * samples.size() / parts]);
  std::vector<std::vector<double>> to(parts);
  std::size_t dest = 0;
  for (const Node& n : nodes) {  // ascending: the destination only grows
    while (dest < splitters.size() && !before(n, splitters[dest])) ++dest;
    wire.pack(n, to[dest]);
  }
  nodes = {};
  nodes = send_nodes(wire, to);
  for (Node& n : nodes) key(n);
  std::sort(nodes.begin(), nodes.end(), before);
  std::vector<std::uint64_t> runs(parts, 0);
  runs[me] = nodes.size();
  runs = par::sum(std::move(runs));
  std::uint64_t at = 0;
  for (std::size_t r = 0; r < me; ++r) at += runs[r];
  for (Node& n : nodes) n.serial = static_cast<std::uint32_t>(at++);
}

}  // namespace

bool build_region(Model& m, par::Halo& halo, const config::Config& cfg, MeshSets& mesh_sets,
                  RegionSetup& out) {
  const auto& disc = cfg.discretization;
  const int parts = par::size(), me = par::rank();
  const std::size_t nb = cfg.blocks.size();
  if (nb > std::numeric_limits<std::uint16_t>::max())
    throw InputError(cfg.blocks.back().loc, "too many blocks");
  Wire wire;
  // Node files' (and meshes') nodes carry their volumes; with a pressure, every node its point
  // before jitter.
  wire.set(std::any_of(cfg.blocks.begin(), cfg.blocks.end(),
                       [](const config::Block& b) { return b.node_file.has_value(); }),
           has_pressure(cfg));
  std::vector<double> volume;
  std::vector<std::uint64_t> in_block;
  std::vector<Node> nodes;
  if (!generate_shares(cfg, mesh_sets, volume, in_block, nodes, out.lines, out.held)) return false;
  out.held = std::max(out.held, nodes.size());

  // Each block's jittered minimum (the Morton keys' origin) and the model's box, exactly (min
  // and max do not depend on which rank holds a term).
  std::vector<double> extent(3 * nb + 6, -kInf);  // -lo per block, -lo and hi of the model
  for (const Node& n : nodes)
    for (int d = 0; d < 3; ++d) {
      extent[3 * n.block + d] = std::max(extent[3 * n.block + d], -n.x[d]);
      extent[3 * nb + d] = std::max(extent[3 * nb + d], -n.x[d]);
      extent[3 * nb + 3 + d] = std::max(extent[3 * nb + 3 + d], n.x[d]);
    }
  extent = par::max(std::move(extent));
  {
    // check_nodes on what it needs of lattices: one node of each block (every node of a lattice
    // block has its volume; a node file's were checked as read), then its tests of the memory
    // and the search grid over the model's box.
    std::vector<geometry::NodeCloud> one(nb);
    for (std::size_t b = 0; b < nb; ++b)
      if (!cfg.blocks[b].node_file) {
        one[b].position.push_back({-extent[3 * b], -extent[3 * b + 1], -extent[3 * b + 2]});
        one[b].volume.push_back(volume[b]);
      }
    check_nodes(cfg, one);
    const double lo[3] = {-extent[3 * nb], -extent[3 * nb + 1], -extent[3 * nb + 2]};
    // Each rank reads its own memory and limits: the ranks decide together, so that none
    // takes the whole cloud's route alone (its collectives would not meet the others').
    if (par::any(nodes_beyond_memory(cfg, in_block, lo, &extent[3 * nb + 3]))) return false;
  }

  // Search radii as build_problem's (overlap partial volumes reach a cell further).
  std::vector<double> radius(nb);
  for (std::size_t b = 0; b < nb; ++b)
    radius[b] = cfg.blocks[b].horizon +
                (disc.partial_volume == config::Discretization::PartialVolume::Overlap
                     ? cell_radius(cfg.blocks[b].spacing, disc.dimension) * (1 - 1e-12)
                     : 0.0);
  const double reach = *std::max_element(radius.begin(), radius.end());

  // A node file's part is a run of its lines, whose box may be all of the block (a file in
  // layers, or in no order): the nodes go first to the pieces of a bisection by node count
  // (ties by global id), boxes that hold 1/P of the nodes each, so that the nodes near a
  // rank's are its halo, not the model.
  std::vector<std::uint64_t> block_begin(nb + 1, 0);
  for (std::size_t b = 0; b < nb; ++b) block_begin[b + 1] = block_begin[b] + in_block[b];
  if (wire.volumes) {
    std::vector<double> x(3 * nodes.size()), weight(nodes.size(), 1.0);
    std::vector<std::uint32_t> id(nodes.size());
    for (std::size_t k = 0; k < nodes.size(); ++k) {
      for (int d = 0; d < 3; ++d) x[3 * k + d] = nodes[k].x[d];
      id[k] = static_cast<std::uint32_t>(block_begin[nodes[k].block] + nodes[k].gen);
    }
    const std::vector<int> piece = par::rcb_partition_shared(x, weight, id, parts, m.dimension);
    x = {};
    std::vector<std::vector<double>> to(static_cast<std::size_t>(parts));
    for (std::size_t k = 0; k < nodes.size(); ++k)
      wire.pack(nodes[k], to[static_cast<std::size_t>(piece[k])]);
    nodes = {};
    nodes = send_nodes(wire, to);
    out.held = std::max(out.held, nodes.size());
  }

  // Bond counts of this rank's shares, over them and the other ranks' nodes near each
  // (a count is the number of points within the pair's horizon: whichever rank finds it).
  {
    std::vector<double> x, h;
    {
      const std::vector<Node> near = near_from_others(
          wire, nodes, reach, nb, [](const Node& n) { return std::size_t{n.block}; }, nullptr);
      for (const std::vector<Node>* v : {&std::as_const(nodes), &near})
        for (const Node& n : *v) {
          x.insert(x.end(), {n.x[0], n.x[1], n.x[2]});
          h.push_back(radius[n.block]);
        }
      out.held = std::max(out.held, nodes.size() + near.size());
    }
    const std::vector<std::uint32_t> bonds = neighbor::count_neighbors(x, h, 0, nodes.size());
    for (std::size_t k = 0; k < nodes.size(); ++k) nodes[k].bonds = bonds[k];
  }

  // 2. The serial order; 3. the bisection from the runs (par::rcb_partition_shared: the serial
  //    cuts, weights bond count + 1); 4. each node to its owner, in serial order there.
  sort_into_serial_order(wire, nodes, [&](Node& n) {
    const double lo[3] = {-extent[3 * n.block], -extent[3 * n.block + 1], -extent[3 * n.block + 2]};
    n.key = neighbor::morton_key(n.x, lo, cfg.blocks[n.block].spacing);
  });
  out.held = std::max(out.held, nodes.size());
  std::vector<int> owner;
  {
    std::vector<double> x(3 * nodes.size()), weight(nodes.size());
    std::vector<std::uint32_t> index(nodes.size());
    for (std::size_t k = 0; k < nodes.size(); ++k) {
      for (int d = 0; d < 3; ++d) x[3 * k + d] = nodes[k].x[d];
      weight[k] = 1.0 + nodes[k].bonds;
      index[k] = nodes[k].serial;
    }
    owner = par::rcb_partition_shared(x, weight, index, parts, m.dimension);
  }
  {
    std::vector<std::vector<double>> to(static_cast<std::size_t>(parts));
    for (std::size_t k = 0; k < nodes.size(); ++k)
      wire.pack(nodes[k], to[static_cast<std::size_t>(owner[k])]);
    nodes = {};
    nodes = send_nodes(wire, to);
  }
  auto by_serial = [](const Node& a, const Node& b) { return a.serial < b.serial; };
  std::sort(nodes.begin(), nodes.end(), by_serial);

  // 5. Ghosts: the other ranks' owned nodes near this rank's, with their owners; the families
  //    of the owned nodes over both, listed by serial index as one process lists them.
  std::vector<int> near_owner;
  std::vector<Node> near = near_from_others(
      wire, nodes, reach, 1, [](const Node&) { return std::size_t{0}; }, &near_owner);
  out.held = std::max(out.held, nodes.size() + near.size());
  const std::size_t own = nodes.size();
  if (wire.points) {
    // Pressures: the owned nodes' exposed facets among the points near them, which hold every
    // point within kFacetReach spacings of each (region_setup_applies): the whole body's bits.
    std::vector<Vec3> points;
    std::vector<double> spacing;
    points.reserve(own + near.size());
    spacing.reserve(own + near.size());
    for (const std::vector<Node>* v : {&std::as_const(nodes), &std::as_const(near)})
      for (const Node& n : *v) {
        points.push_back({n.p[0], n.p[1], n.p[2]});
        spacing.push_back(cfg.blocks[n.block].spacing);
      }
    // `near` must stay the box test's set (region_setup_applies); the buckets those of the
    // whole cloud's search (the deck's smallest spacing).
    out.facets = exposed_facets(points, spacing, disc.dimension, own, smallest_spacing(cfg));
  }
  // points: owned, then the near nodes; sorted by serial index into `order`.
  std::vector<std::uint32_t> order(own + near.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = static_cast<std::uint32_t>(k);
  auto node_at = [&](std::uint32_t k) -> const Node& { return k < own ? nodes[k] : near[k - own]; };
  auto owner_at = [&](std::uint32_t k) { return k < own ? me : near_owner[k - own]; };
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    return node_at(a).serial < node_at(b).serial;
  });
  std::vector<double> x, h;
  std::vector<std::uint32_t> query;
  for (std::size_t s = 0; s < order.size(); ++s) {
    const Node& n = node_at(order[s]);
    x.insert(x.end(), {n.x[0], n.x[1], n.x[2]});
    h.push_back(radius[n.block]);
    if (order[s] < own) query.push_back(static_cast<std::uint32_t>(s));
  }
  neighbor::Families fam = neighbor::find_families(x, h, query);
  x = {};
  h = {};
  // Ghosts grouped by owner, ascending serial index within (positions in `order`).
  std::vector<std::uint32_t> ghosts;
  {
    std::vector<std::uint8_t> seen(order.size(), 0);
    for (std::uint32_t s : fam.neighbor)
      if (order[s] >= own && !seen[s]) {
        seen[s] = 1;
        ghosts.push_back(s);
      }
  }
  std::sort(ghosts.begin(), ghosts.end(), [&](std::uint32_t a, std::uint32_t b) {
    const int oa = owner_at(order[a]), ob = owner_at(order[b]);
    return oa < ob || (oa == ob && a < b);
  });
  std::vector<std::uint32_t> local(order.size(), std::numeric_limits<std::uint32_t>::max());
  for (std::size_t k = 0; k < own; ++k) local[query[k]] = static_cast<std::uint32_t>(k);
  for (std::size_t k = 0; k < ghosts.size(); ++k)
    local[ghosts[k]] = static_cast<std::uint32_t>(own + k);
  for (auto& j : fam.neighbor) j = local[j];

  // The model's arrays: owned nodes, then ghosts.
  out.first_id.assign(block_begin.begin(), block_begin.end() - 1);
  const std::size_t nloc = own + ghosts.size();
  m.x.resize(3 * nloc);
  m.volume.resize(nloc);
  m.density.resize(nloc);
  m.block.resize(nloc);
  m.id.resize(nloc);
  m.global_index.resize(nloc);
  std::vector<std::uint32_t> owned_serial(own), ghost_serial(ghosts.size());
  std::vector<int> ghost_owner(ghosts.size());
  for (std::size_t i = 0; i < nloc; ++i) {
    const std::uint32_t k = i < own ? static_cast<std::uint32_t>(i) : order[ghosts[i - own]];
    const Node& n = node_at(k);
    for (int d = 0; d < 3; ++d) m.x[3 * i + d] = n.x[d];
    m.volume[i] = cfg.blocks[n.block].node_file ? n.volume : volume[n.block];
    m.density[i] = cfg.material(cfg.blocks[n.block].material).density;
    m.block[i] = n.block;
    m.id[i] = static_cast<std::int64_t>(block_begin[n.block] + n.gen);
    m.global_index[i] = n.serial;
    if (i < own) {
      owned_serial[i] = n.serial;
    } else {
      ghost_serial[i - own] = n.serial;
      ghost_owner[i - own] = owner_at(k);
    }
  }
  m.blocks.clear();
  for (std::size_t b = 0; b < nb; ++b) {
    BlockInfo info;
    info.name = cfg.blocks[b].name;
    info.material = b;
    info.spacing = cfg.blocks[b].spacing;
    info.horizon = cfg.blocks[b].horizon;
    auto at = [&](std::uint64_t s) {
      return static_cast<std::size_t>(
          std::lower_bound(owned_serial.begin(), owned_serial.end(), s) - owned_serial.begin());
    };
    info.begin = at(block_begin[b]);
    info.end = at(block_begin[b + 1]);
    m.blocks.push_back(info);
  }
  m.num_nodes = own;
  m.num_ghosts = ghosts.size();
  m.families = std::move(fam);
  halo = par::build_halo(owned_serial, ghost_serial, ghost_owner);
  return true;
}

}  // namespace peridot
