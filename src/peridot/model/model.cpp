#include "peridot/model/model.hpp"

#include "peridot/parallel/comm.hpp"

namespace peridot {

template <class T>
static std::size_t bytes(const std::vector<T>& v) {
  return v.capacity() * sizeof(T);
}

std::size_t Model::memory_bytes() const {
  return bytes(x) + bytes(u) + bytes(v) + bytes(f) + bytes(volume) + bytes(density) + bytes(block) +
         bytes(id) + bytes(strain_energy_density) + bytes(dissipated) + bytes(families.offset) +
         bytes(families.neighbor) + bytes(intact) + bytes(bond_scale) + bytes(temperature_change) +
         bytes(weighted_volume) + bytes(inverse_weighted_volume) + bytes(dilatation) +
         bytes(global_index) + state.memory_bytes();
}

void compute_damage(const Model& m, std::vector<double>& damage) {
  damage.assign(m.num_nodes, 0.0);
  const auto& off = m.families.offset;
  const auto& nb = m.families.neighbor;
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < m.num_nodes; ++i) {
    double all = 0, kept = 0;
    for (std::uint64_t k = off[i]; k < off[i + 1]; ++k) {
      const double vj = m.volume[nb[k]];
      all += vj;
      kept += m.intact[k] ? vj : 0.0;
    }
    damage[i] = all > 0 ? 1.0 - kept / all : 0.0;
  }
}

std::size_t count_broken(const Model& m) {
  std::size_t broken = 0;
#pragma omp parallel for reduction(+ : broken) schedule(static)
  for (std::size_t k = 0; k < m.intact.size(); ++k) broken += m.intact[k] ? 0 : 1;
  return par::sum(std::uint64_t{broken});
}

}  // namespace peridot

namespace peridot {

std::vector<std::size_t> count_broken_per_block(const Model& m) {
  std::vector<std::size_t> out;
  for (const auto& b : m.blocks) {
    std::size_t broken = 0;
    const std::uint64_t k0 = m.families.offset[b.begin], k1 = m.families.offset[b.end];
#pragma omp parallel for reduction(+ : broken) schedule(static)
    for (std::uint64_t k = k0; k < k1; ++k) broken += m.intact[k] ? 0 : 1;
    out.push_back(broken);
  }
  std::vector<std::uint64_t> all(out.begin(), out.end());
  all = par::sum(std::move(all));
  return {all.begin(), all.end()};
}

}  // namespace peridot
