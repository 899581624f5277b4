#pragma once
// The model's data: nodes as flat arrays (structure of arrays; 3-vectors interleaved xyz so that
// one neighbour's components share a cache line), bond families in compressed rows, and the
// per-block ranges. Nodes of a block are contiguous (sorted by block, then along a Morton
// curve), so material kernels run over [begin, end) ranges.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "peridot/model/state.hpp"
#include "peridot/neighbor/families.hpp"
#include "peridot/parallel/decomposition.hpp"

namespace peridot {

// Bond states (Model::intact). Kernels may use 2 as scratch for "failing in this pass".
inline constexpr std::uint8_t kBondBroken = 0, kBondIntact = 1, kBondNoFail = 3;

struct BlockInfo {
  std::string name;
  std::size_t material = 0;  // index into the model's materials
  double spacing = 0;
  double horizon = 0;
  std::size_t begin = 0, end = 0;  // node range
  std::size_t size() const { return end - begin; }
};

struct Model {
  // Nodes this process owns: kernels, integrators and sums run over [0, num_nodes). In a
  // distributed run the node arrays are longer: num_ghosts ghost nodes (owned by other ranks,
  // reached by this rank's families) follow, and the halo exchange fills their entries.
  std::size_t num_nodes = 0;
  std::size_t num_ghosts = 0;
  std::size_t num_local() const { return num_nodes + num_ghosts; }
  // Distributed runs: the serial index of each local node (its place in a one-process run's
  // order); families are listed in ascending serial index, so that every node sums its bonds in
  // the same order on any number of ranks. Empty in a one-process run (the identity).
  std::vector<std::uint32_t> global_index;
  // The ghost exchange (the Problem's; null or empty on one process), for kernels that keep
  // per-node state of their own that neighbours read (Silling-Askari s0).
  const par::Halo* halo = nullptr;
  // Node fields.
  std::vector<double> x;  // reference position, 3 n (n = num_local())
  std::vector<double> u;  // displacement, 3 n
  std::vector<double> v;  // velocity, 3 n
  std::vector<double> f;  // force density (internal + body), 3 n
  std::vector<double> volume;
  std::vector<double> density;  // per node (from its block's material)
  std::vector<std::uint16_t> block;
  std::vector<std::int64_t> id;            // global id: order of generation, before any reordering
  std::vector<double> temperature_change;  // per node Delta T (K); empty: no thermal load
  // Per-node results.
  std::vector<double> strain_energy_density;  // filled on energy steps
  std::vector<double> dissipated;             // cumulative energy density of broken bonds
  // State-based models: weighted volume m (fixed at setup) and dilatation theta (per step).
  // Empty when no block is state-based.
  std::vector<double> weighted_volume, inverse_weighted_volume, dilatation;
  // Bonds.
  neighbor::Families families;
  // One per directed bond: kBondBroken (0), kBondIntact (1), or kBondNoFail (3: intact and
  // never breaks, a no-fail region). Nonzero means the bond carries force.
  std::vector<std::uint8_t> intact;
  // Per directed bond: influence function x partial-volume fraction x surface correction,
  // identical at both ends of a bond. Empty when all are 1 (constant influence, no correction).
  std::vector<float> bond_scale;
  // The internal state the blocks' material models declare (model/state.hpp).
  MaterialState state;
  int dimension = 3;
  std::size_t precracked_bonds = 0;  // directed bonds cut at t = 0
  std::vector<BlockInfo> blocks;
  // Time since the previous force evaluation (0 for the first). During a force evaluation
  // v holds the mid-step velocity, so u(n) = u(n+1) - step_dt v: kernels use it to apportion
  // the energy of bonds that break during the step consistently with the integrator.
  double step_dt = 0;
  double time = 0;  // time of the current force evaluation (moving contact surfaces)
  // Time over which the materials' history advances from its committed state to this
  // evaluation's (model/state.hpp): the time step, or the load step's increment of t in a
  // quasi-static run; 0 at t = 0.
  double history_dt = 0;

  std::size_t num_bonds() const { return families.num_bonds(); }
  // Bytes held by the arrays above (what `peridot check` reports).
  std::size_t memory_bytes() const;
};

// phi_i = 1 - sum(intact V_j) / sum(V_j) over the family.
void compute_damage(const Model& m, std::vector<double>& damage);

// Directed bonds currently broken (pre-cracks included), over every rank (a collective).
std::size_t count_broken(const Model& m);
// The same per block (bonds counted at the node that owns them), over every rank.
std::vector<std::size_t> count_broken_per_block(const Model& m);

}  // namespace peridot
