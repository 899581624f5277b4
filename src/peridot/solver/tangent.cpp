#include "peridot/solver/tangent.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>

#include "peridot/parallel/comm.hpp"

namespace peridot {

namespace {

struct BondGeom {
  double n[3];  // unit deformed bond
  double r0, r, e;
};

inline BondGeom bond_geom(const Model& m, const BondPairs& pairs, std::size_t i, std::size_t j) {
  BondGeom b;
  double y[3], r02 = 0, r2 = 0;
  for (int c = 0; c < 3; ++c) {
    const double xi = m.x[3 * j + c] - m.x[3 * i + c];
    y[c] = xi + m.u[3 * j + c] - m.u[3 * i + c];
    r02 += xi * xi;
    r2 += y[c] * y[c];
  }
  b.r0 = std::sqrt(r02);
  b.r = std::sqrt(r2);
  for (int c = 0; c < 3; ++c) b.n[c] = b.r > 0 ? y[c] / b.r : 0.0;
  double strain0 = 0;
  if (!m.temperature_change.empty())
    strain0 = 0.5 * (pairs.alpha[m.block[i]] + pairs.alpha[m.block[j]]) * 0.5 *
              (m.temperature_change[i] + m.temperature_change[j]);
  b.e = (b.r - b.r0) - strain0 * b.r0;
  return b;
}

// Accumulates 3x3 blocks d f_i / d u_l of one row node i, keyed by column node l.
class RowAccumulator {
 public:
  explicit RowAccumulator(std::size_t n) : acc_(9 * n, 0.0), mark_(n, 0) {}
  double* block(std::size_t l) {
    if (!mark_[l]) {
      mark_[l] = 1;
      touched_.push_back(static_cast<std::uint32_t>(l));
    }
    return &acc_[9 * l];
  }
  // B += s (a outer b)
  void outer(std::size_t l, const double a[3], const double b[3], double s) {
    double* B = block(l);
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) B[3 * r + c] += s * a[r] * b[c];
  }
  // B += s_par n n^T + s_perp (I - n n^T)
  void bond(std::size_t l, const double n[3], double s_par, double s_perp) {
    double* B = block(l);
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c)
        B[3 * r + c] += (s_par - s_perp) * n[r] * n[c] + (r == c ? s_perp : 0.0);
  }
  // Emits -V_i B as triplets of the free rows and columns, and clears.
  void emit(std::size_t i, double Vi, const std::vector<std::int64_t>& row_index,
            const std::vector<std::int64_t>& col_index, std::vector<Eigen::Triplet<double>>& out) {
    std::sort(touched_.begin(), touched_.end());
    for (int r = 0; r < 3; ++r) {
      const std::int64_t row = row_index[3 * i + r];
      if (row < 0) continue;
      for (std::uint32_t l : touched_)
        for (int c = 0; c < 3; ++c) {
          const std::int64_t col = col_index[3 * l + c];
          const double v = acc_[9 * l + 3 * r + c];
          if (col >= 0 && v != 0.0) out.emplace_back(row, col, -Vi * v);
        }
    }
    for (std::uint32_t l : touched_) {
      std::fill(&acc_[9 * l], &acc_[9 * l] + 9, 0.0);
      mark_[l] = 0;
    }
    touched_.clear();
  }

 private:
  std::vector<double> acc_;
  std::vector<std::uint8_t> mark_;
  std::vector<std::uint32_t> touched_;
};

}  // namespace

void assemble_tangent_rows(const Model& m, const BondPairs& pairs,
                           const std::vector<std::int64_t>& row_index,
                           const std::vector<std::int64_t>& col_index, bool neighbour_dilatation,
                           std::vector<std::vector<Eigen::Triplet<double>>>& rows,
                           double keep_spacings) {
  const std::size_t n = m.num_nodes;
  const bool one_process = par::size() == 1;
  const auto& off = m.families.offset;
  const auto& nbr = m.families.neighbor;
  const bool any_state = !m.inverse_weighted_volume.empty();
  const double q = m.dimension == 2 ? 2.0 : 3.0;
  auto is_state = [&](std::size_t i, std::size_t j) {
    return any_state && pairs.state_based[m.block[i]] && pairs.state_based[m.block[j]];
  };
  auto weight = [&](std::uint64_t k) {
    return m.bond_scale.empty() ? 1.0 : static_cast<double>(m.bond_scale[k]);
  };
  // The node whose displacement a neighbour takes: itself, or on one process, for a periodic
  // cell's image, its source (every ghost is then an image, and u_image = u_source). A ghost of
  // a distributed run stays itself: col_index names its owner's column.
  auto column = [&](std::size_t j) -> std::size_t {
    return j < n || !one_process ? j : static_cast<std::size_t>(m.global_index[j]);
  };

  // Per state bond i->k: d theta_i / d u_k = q w |xi| V_k n / m_i (and minus their sum for u_i).
  std::vector<double> G;
  if (any_state) {
    G.assign(3 * m.num_bonds(), 0.0);
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i)
      for (std::uint64_t k = off[i]; k < off[i + 1]; ++k) {
        const std::size_t j = nbr[k];
        if (!m.intact[k] || !is_state(i, j)) continue;
        const BondGeom b = bond_geom(m, pairs, i, j);
        const double s = q * weight(k) * b.r0 * m.volume[j] * m.inverse_weighted_volume[i];
        for (int c = 0; c < 3; ++c) G[3 * k + c] = s * b.n[c];
      }
  }
  // The coefficient of theta_i in a state bond's |xi| term: a_i/m_i, less LPS's surface term
  // sigma_i = c_i theta_i with c_i = b_i/q (1 - m'_i/m_i)/m_i, m'_i = sum w |xi|^2 V over the
  // intact state bonds (material/lps_kernels.hpp, sigma_of): 0 to rounding for a whole family
  // with the lattice sum m, not once bonds have broken or with the analytic m. A ghost of a
  // distributed run leaves its own out (its family is its owner's).
  std::vector<double> A;
  if (any_state) {
    A.assign(n, 0.0);
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t bi = m.block[i];
      if (!pairs.state_based[bi] || i >= m.num_local()) continue;
      double mp = 0;
      for (std::uint64_t k = off[i]; k < off[i + 1]; ++k) {
        const std::size_t j = nbr[k];
        if (!m.intact[k] || !is_state(i, j)) continue;
        const double r0 = bond_geom(m, pairs, i, j).r0;
        mp += weight(k) * r0 * r0 * m.volume[j];
      }
      const double imi = m.inverse_weighted_volume[i];
      A[i] = pairs.state_a[bi] * imi - pairs.state_b[bi] / q * (1.0 - mp * imi) * imi;
    }
  }
  auto coefficient = [&](std::size_t j) {
    const std::size_t c = column(j);
    if (c < m.num_local()) return A[c];
    return pairs.state_a[m.block[j]] * m.inverse_weighted_volume[j];
  };
  // A bond the preconditioner's sparser matrix leaves out (keep_spacings), by its reference
  // length (x of the neighbour itself: an image's own position, not its source's) against the
  // larger of its ends' block spacings. Symmetric in i and j, so both ends and both ranks agree.
  auto far = [&](std::size_t i, std::size_t j) {
    if (keep_spacings <= 0) return false;
    const double spacing =
        std::max(m.blocks[m.block[i]].spacing, m.blocks[m.block[j]].spacing) * keep_spacings;
    if (!(spacing > 0)) return false;
    double r2 = 0;
    for (int c = 0; c < 3; ++c)
      r2 += (m.x[3 * j + c] - m.x[3 * i + c]) * (m.x[3 * j + c] - m.x[3 * i + c]);
    return r2 > spacing * spacing * (1 + 1e-9);
  };
  auto add_theta_gradient = [&](RowAccumulator& acc, std::size_t owner, const double h[3]) {
    double self[3] = {0, 0, 0};
    for (std::uint64_t k = off[owner]; k < off[owner + 1]; ++k) {
      const double* g = &G[3 * k];
      if (g[0] == 0.0 && g[1] == 0.0 && g[2] == 0.0) continue;
      if (far(owner, nbr[k])) continue;
      acc.outer(column(nbr[k]), h, g, 1.0);
      for (int c = 0; c < 3; ++c) self[c] -= g[c];
    }
    acc.outer(owner, h, self, 1.0);
  };

  rows.assign(n, {});
#pragma omp parallel
  {
    RowAccumulator acc(m.num_local());
#pragma omp for schedule(dynamic, 64)
    for (std::size_t i = 0; i < n; ++i) {
      if (row_index[3 * i] < 0 && row_index[3 * i + 1] < 0 && row_index[3 * i + 2] < 0) continue;
      const std::size_t bi = m.block[i];
      double h[3] = {0, 0, 0};  // sum_j V_j w |xi| a_i / m_i n_ij: the theta_i coupling
      bool state_node = false;
      for (std::uint64_t k = off[i]; k < off[i + 1]; ++k) {
        if (!m.intact[k]) continue;
        const std::size_t j = nbr[k];
        const std::size_t bj = m.block[j];
        const BondGeom b = bond_geom(m, pairs, i, j);
        const double w = weight(k), Vj = m.volume[j];
        const bool drop = far(i, j);
        if (!is_state(i, j)) {
          if (drop) continue;
          const double cw = pairs.c_of(bi, bj) * w * Vj;
          const double s = b.e / b.r0;
          acc.bond(column(j), b.n, cw / b.r0, cw * s / b.r);
          acc.bond(i, b.n, -cw / b.r0, -cw * s / b.r);
          continue;
        }
        state_node = true;
        const double imi = m.inverse_weighted_volume[i], imj = m.inverse_weighted_volume[j];
        const double Ai = A[i], Aj = coefficient(j);  // a_i/m_i - c_i, a_j/m_j - c_j
        const double hi = Vj * w * b.r0 * Ai;
        for (int c = 0; c < 3; ++c) h[c] += hi * b.n[c];
        if (drop) continue;
        const double bb = pairs.state_b[bi] * imi + pairs.state_b[bj] * imj;
        const double t = w * (b.r0 * (Ai * m.dilatation[i] + Aj * m.dilatation[j]) + b.e * bb);
        acc.bond(column(j), b.n, Vj * w * bb, Vj * t / b.r);
        acc.bond(i, b.n, -Vj * w * bb, -Vj * t / b.r);
        // theta_j coupling: V_j w |xi| (a_j / m_j - c_j) n_ij outer d theta_j / du.
        const double pj = Vj * w * b.r0 * Aj;
        const double p[3] = {pj * b.n[0], pj * b.n[1], pj * b.n[2]};
        // An image's dilatation is its source's; a ghost's family is its owner's (not here).
        if (neighbour_dilatation && column(j) < n) add_theta_gradient(acc, column(j), p);
      }
      if (state_node) add_theta_gradient(acc, i, h);
      acc.emit(i, m.volume[i], row_index, col_index, rows[i]);
    }
  }
}

void assemble_tangent(const Model& m, const BondPairs& pairs,
                      const std::vector<std::int64_t>& free_index, std::int64_t n_free,
                      Eigen::SparseMatrix<double>& K) {
  std::vector<std::vector<Eigen::Triplet<double>>> rows;
  assemble_tangent_rows(m, pairs, free_index, free_index, true, rows);
  std::size_t nnz = 0;
  for (const auto& r : rows) nnz += r.size();
  std::vector<Eigen::Triplet<double>> all;
  all.reserve(nnz);
  for (auto& r : rows) {
    all.insert(all.end(), r.begin(), r.end());
    std::vector<Eigen::Triplet<double>>().swap(r);
  }
  K.resize(n_free, n_free);
  K.setFromTriplets(all.begin(), all.end());
}

}  // namespace peridot
