#include "peridot/damage/fragments.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <numeric>

#include "peridot/parallel/comm.hpp"

namespace peridot {

namespace {

double serial_of(const Model& m, std::size_t i) {
  return m.global_index.empty() ? static_cast<double>(i) : static_cast<double>(m.global_index[i]);
}

// Union-find with path halving; each set's root is its smallest index.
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

constexpr double kDust = -1;

}  // namespace

double FragmentSummary::mean_mass() const {
  if (fragments.empty()) return 0.0;
  double s = 0;
  for (const Fragment& f : fragments) s += f.mass;
  return s / static_cast<double>(fragments.size());
}

void label_fragments(const Model& m, const std::vector<double>& damage, double max_damage,
                     std::vector<double>& label) {
  const std::size_t n = m.num_local();
  const bool ghosts = m.halo && !m.halo->empty();
  label.assign(n, kDust);
  for (std::size_t i = 0; i < m.num_nodes; ++i)
    label[i] = damage[i] < max_damage ? serial_of(m, i) : kDust;
  if (ghosts) m.halo->exchange(label, 1);  // the ghosts' dust is their owners'
  Sets sets(n);
  const auto& off = m.families.offset;
  const auto& nbr = m.families.neighbor;
  for (std::size_t i = 0; i < m.num_nodes; ++i) {
    if (label[i] == kDust) continue;
    for (std::uint64_t k = off[i]; k < off[i + 1]; ++k)
      if (m.intact[k] != kBondBroken && label[nbr[k]] != kDust)
        sets.join(static_cast<std::uint32_t>(i), nbr[k]);
  }
  std::vector<std::uint32_t> root(n);
  for (std::size_t i = 0; i < n; ++i) root[i] = sets.find(static_cast<std::uint32_t>(i));
  std::vector<double> smallest(n);
  for (;;) {
    // Each local set's smallest label, to all its nodes (dust nodes are sets of their own).
    std::fill(smallest.begin(), smallest.end(), std::numeric_limits<double>::infinity());
    for (std::size_t i = 0; i < n; ++i) smallest[root[i]] = std::min(smallest[root[i]], label[i]);
    bool changed = false;
    for (std::size_t i = 0; i < n; ++i)
      if (smallest[root[i]] != label[i]) {
        label[i] = smallest[root[i]];
        changed = true;
      }
    // Labels cross to other ranks, and across a periodic cell's faces, through the ghosts.
    if (!ghosts && !par::distributed()) break;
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

FragmentSummary fragment_statistics(const Model& m, const std::vector<double>& label) {
  // Per owned node: serial index, label, volume, mass, y (3), v (3).
  constexpr std::size_t kW = 10;
  std::vector<double> mine(kW * m.num_nodes);
  for (std::size_t i = 0; i < m.num_nodes; ++i) {
    double* r = &mine[kW * i];
    r[0] = serial_of(m, i);
    r[1] = label[i];
    r[2] = m.volume[i];
    r[3] = m.density[i] * m.volume[i];
    for (int c = 0; c < 3; ++c) {
      r[4 + c] = m.x[3 * i + c] + m.u[3 * i + c];
      r[7 + c] = m.v[3 * i + c];
    }
  }
  const std::vector<double> all = par::gatherv(mine);
  FragmentSummary out;
  if (!par::is_root()) return out;
  const std::size_t total = all.size() / kW;
  std::vector<std::size_t> at(total);  // serial index -> row
  for (std::size_t k = 0; k < total; ++k) at[static_cast<std::size_t>(all[kW * k])] = k;
  // Pass 1, in serial order: sums, and the box.
  std::vector<Fragment>& f = out.fragments;
  std::vector<std::size_t> index_of(total, static_cast<std::size_t>(-1));  // by label
  std::vector<Vec3> lo, hi;
  for (std::size_t s = 0; s < total; ++s) {
    const double* r = &all[kW * at[s]];
    out.total_mass += r[3];
    if (r[1] == kDust) {
      out.dust_mass += r[3];
      continue;
    }
    const auto lab = static_cast<std::size_t>(r[1]);
    const Vec3 y{r[4], r[5], r[6]};
    if (index_of[lab] == static_cast<std::size_t>(-1)) {
      index_of[lab] = f.size();
      f.push_back({});
      f.back().label = static_cast<std::int64_t>(lab);
      lo.push_back(y);
      hi.push_back(y);
    }
    const std::size_t q = index_of[lab];
    Fragment& g = f[q];
    ++g.nodes;
    g.volume += r[2];
    g.mass += r[3];
    for (int c = 0; c < 3; ++c) {
      g.centre[c] += r[3] * y[c];
      g.velocity[c] += r[3] * r[7 + c];
      lo[q][c] = std::min(lo[q][c], y[c]);
      hi[q][c] = std::max(hi[q][c], y[c]);
    }
  }
  for (std::size_t q = 0; q < f.size(); ++q) {
    Fragment& g = f[q];
    if (g.mass > 0) {
      g.centre = (1.0 / g.mass) * g.centre;
      g.velocity = (1.0 / g.mass) * g.velocity;
    }
    g.diameter = std::cbrt(6.0 * g.volume / std::numbers::pi);
    g.extent = std::max({hi[q].x - lo[q].x, hi[q].y - lo[q].y, hi[q].z - lo[q].z});
  }
  // Pass 2: kinetic energy about each fragment's own motion.
  for (std::size_t s = 0; s < total; ++s) {
    const double* r = &all[kW * at[s]];
    if (r[1] == kDust) continue;
    Fragment& g = f[index_of[static_cast<std::size_t>(r[1])]];
    double w2 = 0;
    for (int c = 0; c < 3; ++c) {
      const double w = r[7 + c] - g.velocity[c];
      w2 += w * w;
    }
    g.kinetic_energy += 0.5 * r[3] * w2;
  }
  std::stable_sort(f.begin(), f.end(), [](const Fragment& a, const Fragment& b) {
    return a.mass != b.mass ? a.mass > b.mass : a.label < b.label;
  });
  return out;
}

}  // namespace peridot
