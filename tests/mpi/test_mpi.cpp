// Distributed runs, in process: run under mpirun with any number of ranks (tests/CMakeLists.txt
// runs 1 to 4). The ghosts are exactly the nodes the families reach, the exchange delivers their
// owners' values, every family lists the same bonds in the same order as one process would,
// and the reproducible sums do not depend on how the terms are split.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <string>

#include "peridot/config/config.hpp"
#include "peridot/core/error.hpp"
#include "peridot/geometry/lattice.hpp"
#include "peridot/parallel/comm.hpp"
#include "peridot/parallel/decomposition.hpp"
#include "peridot/parallel/reduce.hpp"
#include "peridot/problem/problem.hpp"

namespace peridot {
namespace {

const char* kDeck =
    R"(discretization: {spacing: 1.0e-3, horizon_factor: 3.015, jitter: 0.2, seed: 3}
blocks:
  - {name: plate, material: m, shape: {box: {min: [0, 0, 0], max: [0.012, 0.009, 0.003]}}}
  - {name: disk, material: m, spacing: 0.7e-3,
     shape: {cylinder: {base: [0.006, 0.0045, 0.003], axis: [0, 0, 1], radius: 0.003, length: 0.003}}}
materials:
  m: {model: lps, density: 2000, youngs_modulus: 1.0e9, poissons_ratio: 0.25}
precracks:
  - {rectangle: {corner: [0, 0.0045, -1], edge1: [0.005, 0, 0], edge2: [0, 0, 3]}}
solver: {steps: 1, time_step: 1.0e-8}
)";

struct Global {
  std::vector<double> x;   // 3 n, by global index
  std::vector<double> h;   // horizon, by global index
  std::vector<int> owner;  // by global index
  std::vector<std::uint8_t> block;
};

// Every rank's owned nodes, gathered by global index.
Global gather(const Model& m) {
  std::vector<double> mine;
  for (std::size_t i = 0; i < m.num_nodes; ++i) {
    const std::uint32_t g =
        m.global_index.empty() ? static_cast<std::uint32_t>(i) : m.global_index[i];
    mine.insert(mine.end(), {static_cast<double>(g), m.x[3 * i], m.x[3 * i + 1], m.x[3 * i + 2],
                             m.blocks[m.block[i]].horizon, static_cast<double>(par::rank()),
                             static_cast<double>(m.block[i])});
  }
  const std::vector<double> all = par::allgatherv(mine);
  const std::size_t n = all.size() / 7;
  Global G;
  G.x.resize(3 * n);
  G.h.resize(n);
  G.owner.resize(n);
  G.block.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    const auto g = static_cast<std::size_t>(all[7 * k]);
    for (int c = 0; c < 3; ++c) G.x[3 * g + c] = all[7 * k + 1 + c];
    G.h[g] = all[7 * k + 4];
    G.owner[g] = static_cast<int>(all[7 * k + 5]);
    G.block[g] = static_cast<std::uint8_t>(all[7 * k + 6]);
  }
  return G;
}

TEST(Mpi, GhostsAreExactlyWhatTheFamiliesReachAndTheExchangeFillsThem) {
  const config::Config cfg = config::parse_deck(kDeck, "mpi.yaml", ".");
  const auto prob = build_problem(cfg);
  const Model& m = prob->model;
  const Global G = gather(m);
  const std::size_t n = G.h.size();
  ASSERT_EQ(n, prob->global_nodes);
  auto gid = [&](std::size_t local) {
    return m.global_index.empty() ? static_cast<std::uint32_t>(local) : m.global_index[local];
  };
  // Brute force: every node within max(delta_i, delta_j), by global index, ascending.
  std::set<std::uint32_t> ghosts_needed;
  for (std::size_t i = 0; i < m.num_nodes; ++i) {
    const std::uint32_t gi = gid(i);
    std::vector<std::uint32_t> expect;
    for (std::uint32_t j = 0; j < n; ++j) {
      if (j == gi) continue;
      double r2 = 0;
      for (int c = 0; c < 3; ++c) r2 += std::pow(G.x[3 * j + c] - G.x[3 * gi + c], 2);
      const double h = std::max(G.h[gi], G.h[j]);
      if (r2 <= h * h) {
        expect.push_back(j);
        if (G.owner[j] != par::rank()) ghosts_needed.insert(j);
      }
    }
    std::vector<std::uint32_t> got;
    for (std::uint64_t k = m.families.offset[i]; k < m.families.offset[i + 1]; ++k)
      got.push_back(gid(m.families.neighbor[k]));
    ASSERT_EQ(got, expect) << "family of global node " << gi << " on rank " << par::rank();
  }
  std::set<std::uint32_t> ghosts;
  for (std::size_t k = m.num_nodes; k < m.num_local(); ++k) ghosts.insert(gid(k));
  EXPECT_EQ(ghosts, ghosts_needed) << "rank " << par::rank();
  EXPECT_EQ(prob->halo.ghost_count(), m.num_ghosts);
  // The exchange: each ghost gets its owner's value (here, its global index).
  std::vector<double> field(2 * m.num_local(), -1.0);
  for (std::size_t i = 0; i < m.num_nodes; ++i) {
    field[2 * i] = gid(i);
    field[2 * i + 1] = m.x[3 * i + 1];
  }
  prob->halo.exchange(field, 2);
  for (std::size_t k = m.num_nodes; k < m.num_local(); ++k) {
    EXPECT_EQ(field[2 * k], static_cast<double>(gid(k)));
    EXPECT_EQ(field[2 * k + 1], m.x[3 * k + 1]);
  }
  // The decomposition balances bonds: no rank holds more than 1.5x its share.
  const double bonds = static_cast<double>(m.num_bonds());
  const double share = static_cast<double>(prob->global_bonds) / par::size();
  EXPECT_LE(par::max(bonds), 1.5 * share);
}

// The region setup's problem is bitwise the whole cloud's: the same owned nodes and ghosts in
// the same order, ids, positions, volumes, families, bond weights, blocks' ranges and exchange
// plan.
void expect_same(const Problem& r, const Problem& w) {
  const Problem *region = &r, *whole = &w;
  const Model &a = region->model, &b = whole->model;
  ASSERT_EQ(a.num_nodes, b.num_nodes);
  ASSERT_EQ(a.num_ghosts, b.num_ghosts);
  EXPECT_EQ(a.global_index, b.global_index);
  EXPECT_EQ(a.id, b.id);
  EXPECT_EQ(a.x, b.x);  // bitwise: == on doubles
  EXPECT_EQ(a.volume, b.volume);
  EXPECT_EQ(a.density, b.density);
  EXPECT_EQ(a.block, b.block);
  EXPECT_EQ(a.families.offset, b.families.offset);
  EXPECT_EQ(a.families.neighbor, b.families.neighbor);
  EXPECT_EQ(a.bond_scale, b.bond_scale);
  ASSERT_EQ(a.blocks.size(), b.blocks.size());
  for (std::size_t k = 0; k < a.blocks.size(); ++k) {
    EXPECT_EQ(a.blocks[k].begin, b.blocks[k].begin);
    EXPECT_EQ(a.blocks[k].end, b.blocks[k].end);
  }
  ASSERT_EQ(region->halo.links.size(), whole->halo.links.size());
  for (std::size_t k = 0; k < region->halo.links.size(); ++k) {
    EXPECT_EQ(region->halo.links[k].rank, whole->halo.links[k].rank);
    EXPECT_EQ(region->halo.links[k].send, whole->halo.links[k].send);
    EXPECT_EQ(region->halo.links[k].recv_begin, whole->halo.links[k].recv_begin);
    EXPECT_EQ(region->halo.links[k].recv_end, whole->halo.links[k].recv_end);
  }
  EXPECT_EQ(region->global_bonds, whole->global_bonds);
  EXPECT_EQ(region->stable_time_step, whole->stable_time_step);
  // Pressures: the same nodes with the same facet weights and areas.
  const auto &pa = region->loads.pressures, &pb = whole->loads.pressures;
  ASSERT_EQ(pa.size(), pb.size());
  for (std::size_t k = 0; k < pa.size(); ++k) {
    EXPECT_EQ(pa[k].nodes, pb[k].nodes) << "pressure " << k;
    EXPECT_EQ(pa[k].w, pb[k].w) << "pressure " << k;
    EXPECT_EQ(pa[k].area, pb[k].area) << "pressure " << k;
  }
}

// Lattice blocks on several ranks: each rank generates only a share of the lattices and holds
// its region (problem/region.hpp), never every node, and builds bitwise what the whole cloud
// gives: the same owned nodes and ghosts in the same order, ids, positions, families, blocks'
// ranges and exchange plan.
TEST(Mpi, RegionSetupHoldsItsRegionAndBuildsWhatTheWholeCloudBuilds) {
  // kDeck's blocks, the plate longer across y (the halo of kDeck's is nearly every node; the
  // shares are blocks of the lattice rows along x, problem/region.cpp).
  std::string deck = kDeck;
  deck.replace(deck.find("0.012, 0.009"), 12, "0.012, 0.045");
  const config::Config cfg = config::parse_deck(deck, "mpi.yaml", ".");
  const auto region = build_problem(cfg);
  const auto whole = build_problem(cfg, BuildOptions{.whole_cloud = true});
  const Model& a = region->model;
  EXPECT_EQ(whole->setup_nodes_held, whole->global_nodes);
  if (par::size() > 1) {
    // A share of the rows, then a run of the serial order, then the owned nodes and the nodes
    // near them: about a rank's share and its halo.
    EXPECT_LT(par::max(static_cast<double>(region->setup_nodes_held)),
              (par::size() == 2 ? 0.9 : 0.75) * static_cast<double>(region->global_nodes));
    EXPECT_GT(region->setup_nodes_held, a.num_local() - 1);
  }
  expect_same(*region, *whole);
}

// A node file's path that every rank shares; rank 0 writes text there.
std::string shared_file(const std::string& name, const std::string& text) {
  std::string path;
  if (par::is_root()) {
    path = (std::filesystem::temp_directory_path() /
            fmt::format("peridot-mpi-{}-{}", ::getpid(), name))
               .string();
    std::ofstream(path, std::ios::binary) << text;
  }
  par::broadcast(path);
  par::barrier();
  return path;
}

// Jittered nodes of a box of n[0] x n[1] x n[2] cells of spacing dx from lo: "x y z id volume"
// lines (fmt's shortest decimal form, which reads back exactly).
void box_lines(std::string& out, const double lo[3], const long n[3], double dx, int id,
               std::uint64_t& state, std::size_t& count) {
  auto next = [&] {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(state >> 11) * 0x1.0p-53;
  };
  for (long k = 0; k < n[2]; ++k)
    for (long j = 0; j < n[1]; ++j)
      for (long i = 0; i < n[0]; ++i) {
        const double p[3] = {lo[0] + (i + 0.5 + 0.4 * (next() - 0.5)) * dx,
                             lo[1] + (j + 0.5 + 0.4 * (next() - 0.5)) * dx,
                             lo[2] + (k + 0.5 + 0.4 * (next() - 0.5)) * dx};
        out += fmt::format("{} {} {} {} {}\n", p[0], p[1], p[2], id,
                           dx * dx * dx * (0.9 + 0.2 * next()));
        if (++count % 97 == 0) out += "# a comment line\n\n   \t\n";
      }
}

// The node file of NodeFileDeck: a plate (block 1 of the file) and a tab beside it (block 2),
// their lines interleaved by rows, with comments and blank lines; the last line ends without
// '\n'. bad_node > 0: that node's line (counted among the node lines, from 1) lacks its block
// column, and *bad_line is its number.
std::string node_file_text(int bad_node = 0, int* bad_line = nullptr) {
  std::string plate, tab;
  std::uint64_t state = 7;
  std::size_t count = 0;
  const double plate_lo[3] = {0, 0, 0}, tab_lo[3] = {0.002, 0.045, 0};
  const long plate_n[3] = {12, 45, 3}, tab_n[3] = {8, 6, 4};
  box_lines(plate, plate_lo, plate_n, 1.0e-3, 1, state, count);
  box_lines(tab, tab_lo, tab_n, 0.75e-3, 2, state, count);
  std::string text = "# x y z block volume\n";
  std::size_t a = 0, b = 0;
  while (a < plate.size() || b < tab.size()) {
    for (int r = 0; r < 40 && a < plate.size(); ++r) {
      const std::size_t e = plate.find('\n', a) + 1;
      text.append(plate, a, e - a);
      a = e;
    }
    for (int r = 0; r < 7 && b < tab.size(); ++r) {
      const std::size_t e = tab.find('\n', b) + 1;
      text.append(tab, b, e - b);
      b = e;
    }
  }
  text.pop_back();  // the last line without '\n'
  int line = 0, node = 0;
  for (std::size_t at = 0; bad_node > 0 && at < text.size(); at = text.find('\n', at) + 1) {
    ++line;
    const std::size_t eol = text.find('\n', at);
    const std::string_view l(text.data() + at, eol - at);
    if (l.find_first_not_of(" \t") == std::string_view::npos || l[0] == '#') continue;
    if (++node < bad_node) continue;
    const std::size_t last = text.rfind(' ', eol), id = text.rfind(' ', last - 1);
    text.erase(id, last - id);  // " 1 0.00095" -> " 0.00095"
    *bad_line = line;
    break;
  }
  return text;
}

std::string node_file_deck(const std::string& path) {
  return fmt::format(
      R"(discretization: {{spacing: 1.0e-3, horizon_factor: 3.015, jitter: 0.2, seed: 3}}
blocks:
  - {{name: plate, material: m, nodes: {{file: {0}, block_id: 1}}}}
  - {{name: disk, material: m, spacing: 0.7e-3,
     shape: {{cylinder: {{base: [0.006, 0.0045, 0.003], axis: [0, 0, 1], radius: 0.003, length: 0.003}}}}}}
  - {{name: tab, material: m, spacing: 0.75e-3, nodes: {{file: {0}, block_id: 2}}}}
materials:
  m: {{model: lps, density: 2000, youngs_modulus: 1.0e9, poissons_ratio: 0.25}}
precracks:
  - {{rectangle: {{corner: [0, 0.0045, -1], edge1: [0.005, 0, 0], edge2: [0, 0, 3]}}}}
solver: {{steps: 1, time_step: 1.0e-8}}
)",
      path);
}

// Node-file blocks (with a lattice block between them) on several ranks: each rank reads the
// lines that start in its 1/P of the file's bytes, and the region setup builds bitwise what
// the whole cloud gives (every rank reading the whole file).
TEST(Mpi, RegionSetupReadsANodeFileInPartsAndBuildsWhatTheWholeCloudBuilds) {
  const std::string path = shared_file("nodes.txt", node_file_text());
  const config::Config cfg = config::parse_deck(node_file_deck(path), "mpi.yaml", ".");
  const auto region = build_problem(cfg);
  const auto whole = build_problem(cfg, BuildOptions{.whole_cloud = true});
  EXPECT_EQ(whole->setup_nodes_held, whole->global_nodes);
  EXPECT_EQ(par::sum(std::uint64_t{region->model.blocks[0].size()}), 12u * 45 * 3);
  EXPECT_EQ(par::sum(std::uint64_t{region->model.blocks[2].size()}), 8u * 6 * 4);
  if (par::size() > 1) {
    EXPECT_LT(par::max(static_cast<double>(region->setup_nodes_held)),
              (par::size() == 2 ? 0.9 : 0.75) * static_cast<double>(region->global_nodes));
  }
  expect_same(*region, *whole);
  if (par::is_root()) std::filesystem::remove(path);
}

// A malformed line in any rank's part, and coincident nodes on lines of different parts, give
// the errors one process gives: the file, the line and the column.
TEST(Mpi, RegionSetupOfANodeFileNamesTheBadLineOnAnyRankCount) {
  for (int node : {1, 700, 1500}) {
    int bad = 0;
    const std::string path = shared_file("bad.txt", node_file_text(node, &bad));
    const config::Config cfg = config::parse_deck(node_file_deck(path), "mpi.yaml", ".");
    std::string serial;
    try {
      geometry::read_node_file(path, 1);
    } catch (const InputError& e) {
      serial = e.what();
    }
    ASSERT_NE(serial.find(fmt::format("{}:{}:", path, bad)), std::string::npos) << serial;
    try {
      build_problem(cfg);
      ADD_FAILURE() << "no error for the line " << bad;
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()), serial);
    }
    par::barrier();
    if (par::is_root()) std::filesystem::remove(path);
  }
  // Line 3's node again on line 1600 (the plate's, within its part on 2-4 ranks).
  std::string text = node_file_text();
  std::size_t at = 0;
  for (int l = 1; l < 3; ++l) at = text.find('\n', at) + 1;
  const std::string third = text.substr(at, text.find('\n', at) - at);
  at = 0;
  for (int l = 1; l < 1600; ++l) at = text.find('\n', at) + 1;
  text.replace(at, text.find('\n', at) - at, third);
  const std::string path = shared_file("twice.txt", text);
  const config::Config cfg = config::parse_deck(node_file_deck(path), "mpi.yaml", ".");
  std::string region_error, whole_error;
  try {
    build_problem(cfg);
  } catch (const InputError& e) {
    region_error = e.what();
  }
  try {
    build_problem(cfg, BuildOptions{.whole_cloud = true});
  } catch (const InputError& e) {
    whole_error = e.what();
  }
  EXPECT_NE(region_error.find("line 3 of"), std::string::npos) << region_error;
  EXPECT_NE(region_error.find("line 1600 of"), std::string::npos) << region_error;
  EXPECT_EQ(region_error, whole_error);
  par::barrier();
  if (par::is_root()) std::filesystem::remove(path);
}

// An Abaqus .inp bar of nx x ny x nz hexes of 1 mm below z = 0, its elements written layer by
// layer (z outermost), with the node set END of its nodes on x = 0.
std::string inp_bar(int nx, int ny, int nz) {
  auto node = [&](int i, int j, int k) { return 1 + i + (nx + 1) * (j + (ny + 1) * k); };
  std::string text = "*HEADING\n a bar\n*NODE\n";
  for (int k = 0; k <= nz; ++k)
    for (int j = 0; j <= ny; ++j)
      for (int i = 0; i <= nx; ++i)
        text += fmt::format("{}, {}, {}, {}\n", node(i, j, k), i * 1e-3, j * 1e-3, (k - nz) * 1e-3);
  text += "*ELEMENT, TYPE=C3D8, ELSET=BAR\n";
  int e = 0;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
        text += fmt::format("{}, {}, {}, {}, {}, {}, {}, {}, {}\n", ++e, node(i, j, k),
                            node(i + 1, j, k), node(i + 1, j + 1, k), node(i, j + 1, k),
                            node(i, j, k + 1), node(i + 1, j, k + 1), node(i + 1, j + 1, k + 1),
                            node(i, j + 1, k + 1));
  text += "*NSET, NSET=END\n";
  for (int k = 0; k <= nz; ++k)
    for (int j = 0; j <= ny; ++j) text += fmt::format("{}\n", node(0, j, k));
  return text;
}

// A mesh block (under the node file's plate, bonded to it) on several ranks: every rank reads the
// whole mesh (its readers read whole files) and keeps 1/P of its elements; the problem, and the
// node set given by the mesh's set, are bitwise the whole cloud's.
TEST(Mpi, RegionSetupOfAMeshBuildsWhatTheWholeCloudBuilds) {
  const std::string mesh = shared_file("bar.inp", inp_bar(30, 8, 3));
  const std::string nodes = shared_file("nodes.txt", node_file_text());
  std::string deck = node_file_deck(nodes);
  deck.replace(deck.find("  - {name: disk"), 0,
               fmt::format("  - {{name: bar, material: m, nodes: {{mesh: {}}}}}\n", mesh));
  deck.replace(deck.find("precracks:"), 0,
               "node_sets: {end: {block: bar, mesh_set: end}}\n"
               "boundary_conditions: [{node_set: end, displacement: {x: 0, y: 0, z: 0}}]\n");
  const config::Config cfg = config::parse_deck(deck, "mpi.yaml", ".");
  const auto region = build_problem(cfg);
  const auto whole = build_problem(cfg, BuildOptions{.whole_cloud = true});
  EXPECT_EQ(par::sum(std::uint64_t{region->model.blocks[1].size()}), 30u * 8 * 3);
  // Every rank held the whole mesh while it read it, and then 1/P of it.
  if (par::size() > 1) {
    EXPECT_LT(par::max(static_cast<double>(region->setup_nodes_held)),
              static_cast<double>(whole->setup_nodes_held));
  }
  expect_same(*region, *whole);
  ASSERT_EQ(region->node_sets.size(), 1u);
  EXPECT_EQ(region->node_sets[0].global_size, 8u * 3);
  EXPECT_EQ(region->node_sets[0].nodes, whole->node_sets[0].nodes);
  EXPECT_EQ(region->loads.dofs.size(), whole->loads.dofs.size());
  par::barrier();
  if (par::is_root()) {
    std::filesystem::remove(mesh);
    std::filesystem::remove(nodes);
  }
}

// Pressures on several ranks: each rank finds its owned nodes' exposed facets among the nodes
// near them (problem/region.hpp), the whole body's bits: the same pressure terms as the whole
// cloud's. With a horizon too short to reach every point that decides a facet (1.7 spacings
// against 1.66 + 2 x the jitter), the whole cloud builds them.
TEST(Mpi, RegionSetupFindsTheWholeBodysFacetsForPressures) {
  const std::string deck =
      "discretization: {spacing: 1.0e-3, horizon_factor: 3.015, jitter: 0.2, seed: 5}\n"
      "blocks:\n"
      "  - {name: plate, material: m, shape: {box: {min: [0, 0, 0], max: [0.012, 0.045, "
      "0.003]}}}\n"
      "  - {name: post, material: m, shape: {box: {min: [0.004, 0.01, 0.005], max: [0.008, "
      "0.02, 0.009]}}}\n"
      "materials: {m: {model: pmb, density: 2440, youngs_modulus: 72.0e9}}\n"
      "boundary_conditions:\n"
      "  - {block: plate, pressure: \"1e8 * (1 + y / 0.045)\"}\n"
      "  - {block: post, pressure: \"5e7\"}\n"
      "solver: {final_time: 1.0e-6}\n";
  for (const char* factor : {"3.015", "1.7"}) {
    std::string text = deck;
    text.replace(text.find("3.015"), 5, factor);
    const config::Config cfg = config::parse_deck(text, "mpi.yaml", ".");
    const auto region = build_problem(cfg);
    const auto whole = build_problem(cfg, BuildOptions{.whole_cloud = true});
    const bool short_reach = std::string(factor) == "1.7";
    if (par::size() > 1) {
      if (short_reach) {
        EXPECT_EQ(region->setup_nodes_held, region->global_nodes) << "the whole cloud's route";
      } else {
        EXPECT_LT(par::max(static_cast<double>(region->setup_nodes_held)),
                  static_cast<double>(region->global_nodes));
      }
    }
    SCOPED_TRACE(fmt::format("horizon factor {}", factor));
    expect_same(*region, *whole);
    const auto& a = region->loads.pressures;
    ASSERT_EQ(a.size(), 2u);
    // The plate's six faces (12 x 45, 12 x 3, 45 x 3 cells, two of each) and the post's (4 x 10,
    // 4 x 4, 10 x 4), in m^2, over the ranks: a facet between two ranks' nodes is not exposed.
    EXPECT_NEAR(par::reproducible_sum(&a[0].area, 1), 2 * (540.0 + 36 + 135) * 1e-6, 1e-12);
    EXPECT_NEAR(par::reproducible_sum(&a[1].area, 1), 2 * (40.0 + 16 + 40) * 1e-6, 1e-12);
  }
}

// The same where the facets' points are the hardest to hold: a finer block (0.5 mm) bonded on
// the plate's top, both under pressure (a facet of either block is covered by the other's
// points), and a 2D plate.
TEST(Mpi, RegionSetupFindsTheFacetsOfTouchingBlocksOfTwoSpacingsAndIn2D) {
  const std::string touching =
      "discretization: {spacing: 1.0e-3, horizon_factor: 3.015, jitter: 0.2, seed: 5}\n"
      "blocks:\n"
      "  - {name: plate, material: m, shape: {box: {min: [0, 0, 0], max: [0.012, 0.045, "
      "0.003]}}}\n"
      "  - {name: post, material: m, spacing: 5.0e-4, shape: {box: {min: [0.004, 0.01, 0.003], "
      "max: [0.008, 0.02, 0.006]}}}\n"
      "materials: {m: {model: pmb, density: 2440, youngs_modulus: 72.0e9}}\n"
      "boundary_conditions:\n"
      "  - {block: plate, pressure: \"1e8 * (1 + y / 0.045)\"}\n"
      "  - {block: post, pressure: \"5e7\"}\n"
      "solver: {final_time: 1.0e-6}\n";
  const std::string plane =
      "discretization: {spacing: 1.0e-3, horizon_factor: 3.015, jitter: 0.2, seed: 5, "
      "dimension: 2, thickness: 1.0e-3}\n"
      "blocks:\n"
      "  - {name: plate, material: m, shape: {rectangle: {min: [0, 0], max: [0.03, 0.09]}}}\n"
      "materials: {m: {model: pmb, density: 2440, youngs_modulus: 72.0e9}}\n"
      "boundary_conditions:\n"
      "  - {block: plate, pressure: \"1e8 * (1 + y / 0.09)\"}\n"
      "solver: {final_time: 1.0e-6}\n";
  for (const std::string* deck : {&touching, &plane}) {
    const config::Config cfg = config::parse_deck(*deck, "mpi.yaml", ".");
    const auto region = build_problem(cfg);
    const auto whole = build_problem(cfg, BuildOptions{.whole_cloud = true});
    if (par::size() > 1) {
      EXPECT_LT(par::max(static_cast<double>(region->setup_nodes_held)),
                static_cast<double>(region->global_nodes));
    }
    expect_same(*region, *whole);
    ASSERT_EQ(region->loads.pressures.size(), deck == &plane ? 1u : 2u);
    // The 2D plate's edge: 2 x (30 + 90) cells of 1 mm x the thickness.
    if (deck == &plane) {
      EXPECT_NEAR(par::reproducible_sum(&region->loads.pressures[0].area, 1),
                  2 * (30.0 + 90) * 1e-6, 1e-12);
    }
  }
}

// Gathers past MPI's int counts (2^31 - 1 values) go in messages of at most that many to 64-bit
// offsets: with the limit set to 7 values, blocks of 3 + 5 r values from rank r (none from rank
// 2), several messages each, arrive whole and in rank order, to rank 0 and to every rank; the
// same with the limit back at MPI's.
TEST(Mpi, GathersPastTheMessageLimitArriveWholeInRankOrder) {
  const int p = par::size(), r = par::rank();
  auto block_of = [](int q) {
    std::vector<double> v(q == 2 ? 0 : 3 + 5 * static_cast<std::size_t>(q));
    for (std::size_t k = 0; k < v.size(); ++k) v[k] = 1000.0 * q + static_cast<double>(k);
    return v;
  };
  std::vector<double> expected;
  for (int q = 0; q < p; ++q) {
    const std::vector<double> b = block_of(q);
    expected.insert(expected.end(), b.begin(), b.end());
  }
  std::vector<std::int64_t> ids(static_cast<std::size_t>(3 * r + 4), r), expected_ids;
  for (int q = 0; q < p; ++q) expected_ids.insert(expected_ids.end(), 3 * q + 4, q);
  for (const std::size_t limit : {std::size_t{7}, std::size_t{0}}) {
    par::detail::set_message_limit(limit);
    EXPECT_EQ(par::allgatherv(block_of(r)), expected) << "limit " << limit;
    const std::vector<double> to_root = par::gatherv(block_of(r));
    EXPECT_EQ(to_root, r == 0 ? expected : std::vector<double>{}) << "limit " << limit;
    EXPECT_EQ(par::allgatherv(ids), expected_ids) << "limit " << limit;
    const std::vector<std::uint8_t> bytes(static_cast<std::size_t>(r) + 9, std::uint8_t(r));
    std::vector<std::uint8_t> expected_bytes;
    for (int q = 0; q < p; ++q)
      expected_bytes.insert(expected_bytes.end(), static_cast<std::size_t>(q) + 9, std::uint8_t(q));
    EXPECT_EQ(par::gatherv(bytes), r == 0 ? expected_bytes : std::vector<std::uint8_t>{});
  }
}

TEST(Mpi, ReproducibleSumsDoNotDependOnTheSplit) {
  // Terms of mixed signs and magnitudes; each rank takes an uneven slice.
  const std::size_t n = 10007;
  std::vector<double> all(n);
  for (std::size_t i = 0; i < n; ++i)
    all[i] =
        std::sin(0.37 * static_cast<double>(i)) * std::pow(10.0, static_cast<double>(i % 13) - 6);
  const int p = par::size(), r = par::rank();
  const std::size_t b = n * static_cast<std::size_t>(r) * static_cast<std::size_t>(r) /
                        (static_cast<std::size_t>(p) * static_cast<std::size_t>(p));
  const std::size_t e = n * static_cast<std::size_t>(r + 1) * static_cast<std::size_t>(r + 1) /
                        (static_cast<std::size_t>(p) * static_cast<std::size_t>(p));
  const double split = par::reproducible_sum(all.data() + b, e - b);
  // Every rank alone over every term (a collective too: every rank calls it) is the reference.
  std::vector<double> reversed(all.rbegin(), all.rend());
  double whole = 0;
  {
    // Only rank 0 contributes all terms, the others none.
    whole = par::reproducible_sum(reversed.data(), r == 0 ? n : 0);
  }
  EXPECT_EQ(split, whole);
  long double exact = 0;
  for (double t : all) exact += t;
  EXPECT_NEAR(split, static_cast<double>(exact),
              1e-15 * std::abs(static_cast<double>(exact)) + 1e-18);
}

// Recursive bisection from each rank's share of the nodes gives every node the owner that the
// serial bisection over all of them gives: on lattices (many equal coordinates, broken by
// index) and jittered clouds, in 2D and 3D, for part counts unrelated to the ranks, with the
// nodes dealt to the ranks out of order and unevenly (some ranks none).
TEST(Mpi, SharedBisectionGivesTheSerialPartition) {
  const int p = par::size(), r = par::rank();
  for (int shape = 0; shape < 3; ++shape) {
    std::vector<double> x, w;
    std::uint64_t state = 12345 + static_cast<std::uint64_t>(shape);
    auto next = [&] {
      state = state * 6364136223846793005ULL + 1442695040888963407ULL;
      return static_cast<double>(state >> 11) * 0x1.0p-53;
    };
    const int dims = shape == 2 ? 2 : 3;
    for (int k = 0; k < (dims == 2 ? 1 : 9); ++k)
      for (int j = 0; j < 17; ++j)
        for (int i = 0; i < 23; ++i) {
          const double jit = shape == 1 ? 0.3 : 0.0;
          x.insert(x.end(), {i + jit * (next() - 0.5), j + jit * (next() - 0.5),
                             dims == 2 ? 0.0 : k + jit * (next() - 0.5)});
          w.push_back(1.0 + std::floor(120 * next()));  // bond counts + 1
        }
    const std::size_t n = w.size();
    // Node i goes to rank (i * 7919 mod 101) mod (p + 1); the last share (rank p) is dropped
    // onto rank 0, so that rank 0 holds the most and, with 4 ranks, some shares are uneven.
    std::vector<double> mx, mw;
    std::vector<std::uint32_t> mi;
    for (std::size_t i = 0; i < n; ++i) {
      int to = static_cast<int>((i * 7919) % 101) % (p + 1);
      if (to == p) to = 0;
      if (to != r) continue;
      mx.insert(mx.end(), {x[3 * i], x[3 * i + 1], x[3 * i + 2]});
      mw.push_back(w[i]);
      mi.push_back(static_cast<std::uint32_t>(i));
    }
    for (int parts : {1, 2, 3, 5, 8, 13}) {
      const std::vector<int> serial = par::rcb_partition(x, w, parts, dims);
      const std::vector<int> shared = par::rcb_partition_shared(mx, mw, mi, parts, dims);
      ASSERT_EQ(shared.size(), mi.size());
      for (std::size_t k = 0; k < mi.size(); ++k)
        ASSERT_EQ(shared[k], serial[mi[k]])
            << "node " << mi[k] << ", shape " << shape << ", parts " << parts << ", rank " << r;
    }
  }
}

}  // namespace
}  // namespace peridot

int main(int argc, char** argv) {
  peridot::par::init(&argc, &argv);
  ::testing::InitGoogleTest(&argc, argv);
  // Only rank 0 prints the results (each rank runs every test: they are collectives).
  if (!peridot::par::is_root()) {
    auto& listeners = ::testing::UnitTest::GetInstance()->listeners();
    delete listeners.Release(listeners.default_result_printer());
  }
  int rc = RUN_ALL_TESTS();
  // The run fails when any rank failed.
  rc = peridot::par::any(rc != 0) ? 1 : 0;
  peridot::par::finalize();
  return rc;
}
