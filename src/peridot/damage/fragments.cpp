#include "peridot/damage/fragments.hpp"

#include <algorithm>
#include <numeric>

#include "peridot/parallel/comm.hpp"

namespace peridot {

namespace {

double serial_of(const Model& m, std::size_t i) {
  return m.global_index.empty() ? static_cast<double>(i) : static_cast<double>(m.global_index[i]);
}

// Union-find with path halving; the root of each set is its smallest index, so that the sets
// do not depend on the order of the unions.
struct Sets {
  std::vector<std::uint32_t> parent;
  explicit Sets(std::size_t n) : parent(n) {
    std::iota(parent.begin(), parent.end(), std::uint32_t{0});
  }
  std::uint32_t find(std::uint32_t a) {
    while (parent[a] != a) {
      parent[a] = parent[parent[a]];
      a = parent[a];
    }
    return a;
  }
  void join(std::uint32_t a, std::uint32_t b) {
    a = find(a);
    b = find(b);
    if (a == b) return;
    if (a < b)
      parent[b] = a;
    else
      parent[a] = b;
  }
};

}  // namespace

void label_fragments(const Model& m, std::vector<double>& label) {
  const std::size_t n = m.num_local();
  Sets sets(n);
  const auto& off = m.families.offset;
  const auto& nbr = m.families.neighbor;
  for (std::size_t i = 0; i < m.num_nodes; ++i)
    for (std::uint64_t k = off[i]; k < off[i + 1]; ++k)
      if (m.intact[k] != kBondBroken) sets.join(static_cast<std::uint32_t>(i), nbr[k]);
  std::vector<std::uint32_t> root(n);
  for (std::size_t i = 0; i < n; ++i) root[i] = sets.find(static_cast<std::uint32_t>(i));
  label.resize(n);
  for (std::size_t i = 0; i < n; ++i) label[i] = serial_of(m, i);
  const bool ghosts = m.halo && !m.halo->empty();
  std::vector<double> smallest(n);
  for (;;) {
    // Each local component's smallest label, to all its nodes.
    std::fill(smallest.begin(), smallest.end(), std::numeric_limits<double>::infinity());
    for (std::size_t i = 0; i < n; ++i) smallest[root[i]] = std::min(smallest[root[i]], label[i]);
    bool changed = false;
    for (std::size_t i = 0; i < n; ++i)
      if (smallest[root[i]] != label[i]) {
        label[i] = smallest[root[i]];
        changed = true;
      }
    if (!par::distributed()) break;
    // Owners' labels to their ghosts; again while any rank's labels moved.
    if (ghosts) {
      const std::vector<double> before(label.begin() + static_cast<std::ptrdiff_t>(m.num_nodes),
                                       label.end());
      m.halo->exchange(label, 1);
      changed = changed || !std::equal(before.begin(), before.end(),
                                       label.begin() + static_cast<std::ptrdiff_t>(m.num_nodes));
    }
    if (!par::any(changed)) break;
  }
}

std::vector<Fragment> fragment_statistics(const Model& m, const std::vector<double>& label) {
  // Per owned node: serial index, label, volume, mass, m y, m v, 1/2 m |v|^2.
  constexpr std::size_t kW = 11;
  std::vector<double> mine(kW * m.num_nodes);
  for (std::size_t i = 0; i < m.num_nodes; ++i) {
    double* r = &mine[kW * i];
    const double vol = m.volume[i], mass = m.density[i] * vol;
    r[0] = serial_of(m, i);
    r[1] = label[i];
    r[2] = vol;
    r[3] = mass;
    double v2 = 0;
    for (int c = 0; c < 3; ++c) {
      r[4 + c] = mass * (m.x[3 * i + c] + m.u[3 * i + c]);
      r[7 + c] = mass * m.v[3 * i + c];
      v2 += m.v[3 * i + c] * m.v[3 * i + c];
    }
    r[10] = 0.5 * mass * v2;
  }
  const std::vector<double> all = par::gatherv(mine);
  if (!par::is_root()) return {};
  // Serial order, then one pass that adds each node to its fragment.
  const std::size_t total = all.size() / kW;
  std::vector<std::size_t> at(total);
  for (std::size_t k = 0; k < total; ++k) at[static_cast<std::size_t>(all[kW * k])] = k;
  std::vector<Fragment> out;
  std::vector<std::size_t> index_of(total, static_cast<std::size_t>(-1));  // by label
  for (std::size_t s = 0; s < total; ++s) {
    const double* r = &all[kW * at[s]];
    const auto lab = static_cast<std::size_t>(r[1]);
    if (index_of[lab] == static_cast<std::size_t>(-1)) {
      index_of[lab] = out.size();
      out.push_back({});
      out.back().label = static_cast<std::int64_t>(lab);
    }
    Fragment& f = out[index_of[lab]];
    ++f.nodes;
    f.volume += r[2];
    f.mass += r[3];
    for (int c = 0; c < 3; ++c) {
      f.centre[c] += r[4 + c];
      f.velocity[c] += r[7 + c];
    }
    f.kinetic_energy += r[10];
  }
  for (Fragment& f : out)
    if (f.mass > 0) {
      f.centre = (1.0 / f.mass) * f.centre;
      f.velocity = (1.0 / f.mass) * f.velocity;
    }
  std::stable_sort(out.begin(), out.end(), [](const Fragment& a, const Fragment& b) {
    return a.mass != b.mass ? a.mass > b.mass : a.label < b.label;
  });
  return out;
}

}  // namespace peridot
