// The LPS passes in vector lanes (AVX-512 or AVX2, whichever the build targets) for the common
// case: one block, no thermal load, the rows of x and u present (LpsMaterial::rows_). Each
// lane performs the scalar passes' operations in their order (lps.cpp, compiled like it with
// -ffp-contract=off), so the failure test agrees with the scalar re-computation of a bond.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "peridot/core/simd.hpp"
#include "peridot/material/lps_kernels.hpp"
#include "peridot/material/ordinary_state.hpp"

namespace peridot::lps_detail {

namespace {

using simd::madd;

#ifdef PERIDOT_SIMD_AVX512
// GCC 12 flags the _mm512_undefined_pd() inside some intrinsics as maybe-uninitialized.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

// The common case (one block, no thermal load) in AVX-512: 8 bonds of a node per step, the
// neighbours' positions and displacements read as rows and transposed (no gathers for them), the
// tail masked. Each node sums its own family in 8 lanes, reduced in a fixed order at the end, so
// results depend on the build only, not on the thread count. |xi|, |y| and e are those of
// bond() (same operations), so the failure test agrees with the scalar re-computation.
struct Lanes {
  __m256i j;  // neighbour indices (lanes past the family repeat its first bond)
  alignas(32) std::uint32_t jj[8];
  __m512d dx, dy, dz, ex, ey, ez, r0, r, e;
  __mmask8 lanes, was, keep;  // keep: kBondNoFail lanes
};

inline __attribute__((always_inline)) void load_bonds(const Args& g, std::uint64_t k,
                                                      std::uint64_t k1, __m512d xi, __m512d yi,
                                                      __m512d zi, __m512d ui, __m512d vi,
                                                      __m512d wi, Lanes& b) {
  const unsigned n = static_cast<unsigned>(std::min<std::uint64_t>(8, k1 - k));
  b.lanes = static_cast<__mmask8>((1u << n) - 1);
  b.j = _mm256_mask_loadu_epi32(_mm256_set1_epi32(static_cast<int>(g.nb[k])), b.lanes, g.nb + k);
  _mm256_store_si256(reinterpret_cast<__m256i*>(b.jj), b.j);
  __m512d xj, yj, zj, uj, vj, wj;
  simd::load_columns(g.X, b.jj, xj, yj, zj);
  simd::load_columns(g.U, b.jj, uj, vj, wj);
  b.dx = _mm512_sub_pd(xj, xi);
  b.dy = _mm512_sub_pd(yj, yi);
  b.dz = _mm512_sub_pd(zj, zi);
  b.ex = _mm512_add_pd(b.dx, _mm512_sub_pd(uj, ui));
  b.ey = _mm512_add_pd(b.dy, _mm512_sub_pd(vj, vi));
  b.ez = _mm512_add_pd(b.dz, _mm512_sub_pd(wj, wi));
  b.r0 = _mm512_sqrt_pd(
      _mm512_fmadd_pd(b.dz, b.dz, _mm512_fmadd_pd(b.dx, b.dx, _mm512_mul_pd(b.dy, b.dy))));
  b.r = _mm512_sqrt_pd(
      _mm512_fmadd_pd(b.ez, b.ez, _mm512_fmadd_pd(b.ex, b.ex, _mm512_mul_pd(b.ey, b.ey))));
  b.e = _mm512_sub_pd(b.r, b.r0);  // bond(): (r - r0) - 0 r0, the same bits
  const __m128i state = _mm_maskz_loadu_epi8(b.lanes, g.intact + k);
  b.was = static_cast<__mmask8>(_mm_test_epi8_mask(state, state));
  b.keep =
      static_cast<__mmask8>(_mm_mask_cmpeq_epi8_mask(b.lanes, state, _mm_set1_epi8(kBondNoFail)));
}

template <bool Scaled>
void dilatation_avx512(const Args& g, std::size_t begin, std::size_t end) {
  const __m512d s0 = _mm512_set1_pd(g.s0);
#pragma omp parallel for schedule(static)
  for (std::size_t i = begin; i < end; ++i) {
    const __m512d xi = _mm512_set1_pd(g.X[3 * i]), yi = _mm512_set1_pd(g.X[3 * i + 1]),
                  zi = _mm512_set1_pd(g.X[3 * i + 2]);
    const __m512d ui = _mm512_set1_pd(g.U[3 * i]), vi = _mm512_set1_pd(g.U[3 * i + 1]),
                  wi = _mm512_set1_pd(g.U[3 * i + 2]);
    __m512d sum = _mm512_setzero_pd();
    unsigned any_break = 0, lost = 0;
    const std::uint64_t k0 = g.off[i], k1 = g.off[i + 1];
    for (std::uint64_t k = k0; k < k1; k += 8) {
      Lanes b;
      load_bonds(g, k, k1, xi, yi, zi, ui, vi, wi, b);
      const __m512d Vj = _mm512_i32gather_pd(b.j, g.V, 8);
      const __mmask8 holds = _mm512_cmp_pd_mask(b.e, _mm512_mul_pd(s0, b.r0), _CMP_LE_OQ) | b.keep;
      any_break |= b.was & ~holds;
      lost |= b.lanes & ~b.was;  // lanes of bonds broken before
      __m512d term = b.r0;
      if constexpr (Scaled)
        term = _mm512_mul_pd(_mm512_cvtps_pd(_mm256_maskz_loadu_ps(b.lanes, g.S + k)), term);
      term = _mm512_mul_pd(term, b.e);
      sum = _mm512_mask3_fmadd_pd(term, Vj, sum, b.was & holds);
    }
    if (any_break) break_bonds<false, Scaled, false>(g, i);
    const double theta = g.theta_factor * _mm512_reduce_add_pd(sum) * g.inv_m[i];
    g.theta[i] = theta;
    const double sigma =
        lps_detail::sigma_after<false, Scaled>(g, i, theta, (lost | any_break) != 0);
    // The row pass 1 reads for neighbour i: theta_i / m_i, 1 / m_i, V_i, sigma_i.
    _mm256_storeu_pd(g.rows + 4 * i, _mm256_setr_pd(theta * g.inv_m[i], g.inv_m[i], g.V[i], sigma));
  }
}

template <bool Scaled, bool Energy>
void force_avx512(const Args& g, std::size_t begin, std::size_t end) {
  const __m512d a = _mm512_set1_pd(g.a), bm = _mm512_set1_pd(g.b),
                tf = _mm512_set1_pd(g.theta_factor);
#pragma omp parallel for schedule(static)
  for (std::size_t i = begin; i < end; ++i) {
    const double inv_mi = g.inv_m[i], ti = g.theta[i];
    const __m512d qi = _mm512_set1_pd(ti * inv_mi), mi = _mm512_set1_pd(inv_mi),
                  tiv = _mm512_set1_pd(ti), si = _mm512_set1_pd(g.rows[4 * i + 3]);
    const __m512d xi = _mm512_set1_pd(g.X[3 * i]), yi = _mm512_set1_pd(g.X[3 * i + 1]),
                  zi = _mm512_set1_pd(g.X[3 * i + 2]);
    const __m512d ui = _mm512_set1_pd(g.U[3 * i]), vi = _mm512_set1_pd(g.U[3 * i + 1]),
                  wi = _mm512_set1_pd(g.U[3 * i + 2]);
    __m512d fx = _mm512_setzero_pd(), fy = fx, fz = fx, dev = fx;
    const std::uint64_t k0 = g.off[i], k1 = g.off[i + 1];
    for (std::uint64_t k = k0; k < k1; k += 8) {
      Lanes b;
      load_bonds(g, k, k1, xi, yi, zi, ui, vi, wi, b);
      __m512d qj, mj, Vj, sj;
      simd::load_columns4(g.rows, b.jj, qj, mj, Vj, sj);
      // t = w (a |xi| (theta_i/m_i + theta_j/m_j) + (b e (1/m_i + 1/m_j) - |xi| (sigma_i +
      // sigma_j))); 0 for broken bonds. sigma_i + sigma_j = 0 leaves the sum's bits as they were.
      __m512d t = _mm512_fmadd_pd(
          _mm512_mul_pd(a, b.r0), _mm512_add_pd(qi, qj),
          _mm512_fnmadd_pd(b.r0, _mm512_add_pd(si, sj),
                           _mm512_mul_pd(_mm512_mul_pd(bm, b.e), _mm512_add_pd(mi, mj))));
      __m512d w = _mm512_set1_pd(1.0);
      if constexpr (Scaled) {
        w = _mm512_cvtps_pd(_mm256_maskz_loadu_ps(b.lanes, g.S + k));
        t = _mm512_mul_pd(w, t);
      }
      const __m512d h = _mm512_maskz_div_pd(b.was, _mm512_mul_pd(t, Vj), b.r);
      fx = _mm512_fmadd_pd(h, b.ex, fx);
      fy = _mm512_fmadd_pd(h, b.ey, fy);
      fz = _mm512_fmadd_pd(h, b.ez, fz);
      if constexpr (Energy) {
        const __m512d ed = _mm512_sub_pd(b.e, _mm512_div_pd(_mm512_mul_pd(tiv, b.r0), tf));
        dev = _mm512_mask3_fmadd_pd(_mm512_mul_pd(_mm512_mul_pd(w, ed), ed), Vj, dev, b.was);
      }
    }
    g.F[3 * i] = _mm512_reduce_add_pd(fx);
    g.F[3 * i + 1] = _mm512_reduce_add_pd(fy);
    g.F[3 * i + 2] = _mm512_reduce_add_pd(fz);
    if constexpr (Energy)
      g.W[i] = 0.5 * g.kappa * ti * ti + 0.5 * g.b * inv_mi * _mm512_reduce_add_pd(dev);
  }
}
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif
#endif

#ifdef PERIDOT_SIMD_AVX2
// The AVX-512 passes above in AVX2 lanes (4 bonds a step), for CPUs without AVX-512: rows of
// x and u read with 3-wide masked loads and transposed, each node's sums in 4 lanes reduced as
// (l0 + l1) + (l2 + l3). Deterministic for any thread count; the lane order is the build's.
struct Lanes4 {
  alignas(32) std::uint32_t jj[4];
  __m256d ex, ey, ez, r0, r, e;
  __m256d was;   // lanes of bonds intact at the start
  __m256d keep;  // kBondNoFail lanes
  int wasm = 0;
};

inline __m256d lane_mask(int m) {
  return _mm256_castsi256_pd(
      _mm256_cmpgt_epi64(_mm256_and_si256(_mm256_set1_epi64x(m), _mm256_setr_epi64x(1, 2, 4, 8)),
                         _mm256_setzero_si256()));
}

inline double reduce4(__m256d v) {
  alignas(32) double l[4];
  _mm256_store_pd(l, v);
  return (l[0] + l[1]) + (l[2] + l[3]);
}

// Rows (a[3j], a[3j+1], a[3j+2]) of the 4 nodes j[0..3] -> three 4-lane columns.
inline __attribute__((always_inline)) void load_columns3(const double* a, const std::uint32_t* j,
                                                         __m256d& cx, __m256d& cy, __m256d& cz) {
  const __m256i three = _mm256_setr_epi64x(-1, -1, -1, 0);
  const __m256d r0 = _mm256_maskload_pd(a + 3 * static_cast<std::size_t>(j[0]), three);
  const __m256d r1 = _mm256_maskload_pd(a + 3 * static_cast<std::size_t>(j[1]), three);
  const __m256d r2 = _mm256_maskload_pd(a + 3 * static_cast<std::size_t>(j[2]), three);
  const __m256d r3 = _mm256_maskload_pd(a + 3 * static_cast<std::size_t>(j[3]), three);
  const __m256d t0 = _mm256_unpacklo_pd(r0, r1), t1 = _mm256_unpackhi_pd(r0, r1);
  const __m256d t2 = _mm256_unpacklo_pd(r2, r3), t3 = _mm256_unpackhi_pd(r2, r3);
  cx = _mm256_permute2f128_pd(t0, t2, 0x20);
  cy = _mm256_permute2f128_pd(t1, t3, 0x20);
  cz = _mm256_permute2f128_pd(t0, t2, 0x31);
}

inline __attribute__((always_inline)) void load_bonds4(const Args& g, std::uint64_t k,
                                                       std::uint64_t k1, __m256d xi, __m256d yi,
                                                       __m256d zi, __m256d ui, __m256d vi,
                                                       __m256d wi, Lanes4& b) {
  const unsigned n = static_cast<unsigned>(std::min<std::uint64_t>(4, k1 - k));
  int was = 0, keep = 0;  // lanes past the family repeat its first bond
  simd::load_lanes(g.nb, g.intact, k, n, kBondNoFail, b.jj, was, keep);
  b.wasm = was;
  b.was = lane_mask(was);
  b.keep = lane_mask(keep);
  __m256d xj, yj, zj, uj, vj, wj;
  load_columns3(g.X, b.jj, xj, yj, zj);
  load_columns3(g.U, b.jj, uj, vj, wj);
  const __m256d dx = _mm256_sub_pd(xj, xi), dy = _mm256_sub_pd(yj, yi), dz = _mm256_sub_pd(zj, zi);
  b.ex = _mm256_add_pd(dx, _mm256_sub_pd(uj, ui));
  b.ey = _mm256_add_pd(dy, _mm256_sub_pd(vj, vi));
  b.ez = _mm256_add_pd(dz, _mm256_sub_pd(wj, wi));
  b.r0 = _mm256_sqrt_pd(_mm256_fmadd_pd(dz, dz, _mm256_fmadd_pd(dx, dx, _mm256_mul_pd(dy, dy))));
  b.r = _mm256_sqrt_pd(
      _mm256_fmadd_pd(b.ez, b.ez, _mm256_fmadd_pd(b.ex, b.ex, _mm256_mul_pd(b.ey, b.ey))));
  b.e = _mm256_sub_pd(b.r, b.r0);  // bond(): (r - r0) - 0 r0, the same bits
}

inline __m256d weights4(const float* S, std::uint64_t k, std::uint64_t k1) {
  return _mm256_cvtps_pd(
      simd::load_weights(S, k, static_cast<unsigned>(std::min<std::uint64_t>(4, k1 - k))));
}

template <bool Scaled>
void dilatation_avx2(const Args& g, std::size_t begin, std::size_t end) {
  const __m256d s0 = _mm256_set1_pd(g.s0);
#pragma omp parallel for schedule(static)
  for (std::size_t i = begin; i < end; ++i) {
    const __m256d xi = _mm256_set1_pd(g.X[3 * i]), yi = _mm256_set1_pd(g.X[3 * i + 1]),
                  zi = _mm256_set1_pd(g.X[3 * i + 2]);
    const __m256d ui = _mm256_set1_pd(g.U[3 * i]), vi = _mm256_set1_pd(g.U[3 * i + 1]),
                  wi = _mm256_set1_pd(g.U[3 * i + 2]);
    __m256d sum = _mm256_setzero_pd();
    int any_break = 0;
    std::uint64_t was_count = 0;  // fewer than the family's bonds: some broke before
    const std::uint64_t k0 = g.off[i], k1 = g.off[i + 1];
    for (std::uint64_t k = k0; k < k1; k += 4) {
      Lanes4 b;
      load_bonds4(g, k, k1, xi, yi, zi, ui, vi, wi, b);
      const __m256d Vj = _mm256_setr_pd(g.V[b.jj[0]], g.V[b.jj[1]], g.V[b.jj[2]], g.V[b.jj[3]]);
      const __m256d holds =
          _mm256_or_pd(_mm256_cmp_pd(b.e, _mm256_mul_pd(s0, b.r0), _CMP_LE_OQ), b.keep);
      any_break |= b.wasm & ~_mm256_movemask_pd(holds);
      was_count += static_cast<unsigned>(__builtin_popcount(static_cast<unsigned>(b.wasm)));
      __m256d term = b.r0;
      if constexpr (Scaled) term = _mm256_mul_pd(weights4(g.S, k, k1), term);
      term = _mm256_mul_pd(term, b.e);
      sum = _mm256_blendv_pd(sum, _mm256_fmadd_pd(term, Vj, sum), _mm256_and_pd(b.was, holds));
    }
    if (any_break) break_bonds<false, Scaled, false>(g, i);
    const double theta = g.theta_factor * reduce4(sum) * g.inv_m[i];
    g.theta[i] = theta;
    const double sigma =
        lps_detail::sigma_after<false, Scaled>(g, i, theta, any_break || was_count != k1 - k0);
    // The row pass 1 reads for neighbour i: theta_i / m_i, 1 / m_i, V_i, sigma_i.
    _mm256_storeu_pd(g.rows + 4 * i, _mm256_setr_pd(theta * g.inv_m[i], g.inv_m[i], g.V[i], sigma));
  }
}

template <bool Scaled, bool Energy>
void force_avx2(const Args& g, std::size_t begin, std::size_t end) {
  const __m256d a = _mm256_set1_pd(g.a), bm = _mm256_set1_pd(g.b),
                tf = _mm256_set1_pd(g.theta_factor);
#pragma omp parallel for schedule(static)
  for (std::size_t i = begin; i < end; ++i) {
    const double inv_mi = g.inv_m[i], ti = g.theta[i];
    const __m256d qi = _mm256_set1_pd(ti * inv_mi), mi = _mm256_set1_pd(inv_mi),
                  tiv = _mm256_set1_pd(ti), si = _mm256_set1_pd(g.rows[4 * i + 3]);
    const __m256d xi = _mm256_set1_pd(g.X[3 * i]), yi = _mm256_set1_pd(g.X[3 * i + 1]),
                  zi = _mm256_set1_pd(g.X[3 * i + 2]);
    const __m256d ui = _mm256_set1_pd(g.U[3 * i]), vi = _mm256_set1_pd(g.U[3 * i + 1]),
                  wi = _mm256_set1_pd(g.U[3 * i + 2]);
    __m256d fx = _mm256_setzero_pd(), fy = fx, fz = fx, dev = fx;
    const std::uint64_t k0 = g.off[i], k1 = g.off[i + 1];
    for (std::uint64_t k = k0; k < k1; k += 4) {
      Lanes4 b;
      load_bonds4(g, k, k1, xi, yi, zi, ui, vi, wi, b);
      __m256d qj, mj, Vj, sj;
      simd::load_columns4(g.rows, b.jj, qj, mj, Vj, sj);
      // t = w (a |xi| (theta_i/m_i + theta_j/m_j) + (b e (1/m_i + 1/m_j) - |xi| (sigma_i +
      // sigma_j))); 0 for broken bonds. sigma_i + sigma_j = 0 leaves the sum's bits as they were.
      __m256d t = _mm256_fmadd_pd(
          _mm256_mul_pd(a, b.r0), _mm256_add_pd(qi, qj),
          _mm256_fnmadd_pd(b.r0, _mm256_add_pd(si, sj),
                           _mm256_mul_pd(_mm256_mul_pd(bm, b.e), _mm256_add_pd(mi, mj))));
      __m256d w = _mm256_set1_pd(1.0);
      if constexpr (Scaled) {
        w = weights4(g.S, k, k1);
        t = _mm256_mul_pd(w, t);
      }
      const __m256d h = _mm256_and_pd(b.was, _mm256_div_pd(_mm256_mul_pd(t, Vj), b.r));
      fx = _mm256_fmadd_pd(h, b.ex, fx);
      fy = _mm256_fmadd_pd(h, b.ey, fy);
      fz = _mm256_fmadd_pd(h, b.ez, fz);
      if constexpr (Energy) {
        const __m256d ed = _mm256_sub_pd(b.e, _mm256_div_pd(_mm256_mul_pd(tiv, b.r0), tf));
        dev = _mm256_blendv_pd(
            dev, _mm256_fmadd_pd(_mm256_mul_pd(_mm256_mul_pd(w, ed), ed), Vj, dev), b.was);
      }
    }
    g.F[3 * i] = reduce4(fx);
    g.F[3 * i + 1] = reduce4(fy);
    g.F[3 * i + 2] = reduce4(fz);
    if constexpr (Energy) g.W[i] = 0.5 * g.kappa * ti * ti + 0.5 * g.b * inv_mi * reduce4(dev);
  }
}
#endif

}  // namespace

bool vector_pass(const Args& g, std::size_t begin, std::size_t end, int pass, bool scaled,
                 bool energy) {
#if defined(PERIDOT_SIMD_AVX512)
  if (pass == 0) {
    if (scaled)
      dilatation_avx512<true>(g, begin, end);
    else
      dilatation_avx512<false>(g, begin, end);
  } else if (scaled) {
    if (energy)
      force_avx512<true, true>(g, begin, end);
    else
      force_avx512<true, false>(g, begin, end);
  } else {
    if (energy)
      force_avx512<false, true>(g, begin, end);
    else
      force_avx512<false, false>(g, begin, end);
  }
  return true;
#elif defined(PERIDOT_SIMD_AVX2)
  if (pass == 0) {
    if (scaled)
      dilatation_avx2<true>(g, begin, end);
    else
      dilatation_avx2<false>(g, begin, end);
  } else if (scaled) {
    if (energy)
      force_avx2<true, true>(g, begin, end);
    else
      force_avx2<true, false>(g, begin, end);
  } else {
    if (energy)
      force_avx2<false, true>(g, begin, end);
    else
      force_avx2<false, false>(g, begin, end);
  }
  return true;
#else
  (void)g, (void)begin, (void)end, (void)pass, (void)scaled, (void)energy;
  return false;
#endif
}

}  // namespace peridot::lps_detail
