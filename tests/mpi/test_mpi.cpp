// Distributed runs, in process: run under mpirun with any number of ranks (tests/CMakeLists.txt
// runs 1 to 4). The ghosts are exactly the nodes the families reach, the exchange delivers their
// owners' values, every family lists the same bonds in the same order as one process would,
// and the reproducible sums do not depend on how the terms are split.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <string>

#include "peridot/config/config.hpp"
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
  const Model &a = region->model, &b = whole->model;
  EXPECT_EQ(whole->setup_nodes_held, whole->global_nodes);
  if (par::size() > 1) {
    // A share of the rows, then a run of the serial order, then the owned nodes and the nodes
    // near them: about a rank's share and its halo.
    EXPECT_LT(par::max(static_cast<double>(region->setup_nodes_held)),
              (par::size() == 2 ? 0.9 : 0.75) * static_cast<double>(region->global_nodes));
    EXPECT_GT(region->setup_nodes_held, a.num_local() - 1);
  }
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
