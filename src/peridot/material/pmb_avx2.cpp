// The PMB kernels (pmb.cpp's plain one, pmb_general.cpp's general one) in AVX2 lanes, for CPUs
// with AVX2 and FMA but no AVX-512. The layout is that of their AVX-512 paths: nodes kGroup at a
// time; pass 1 takes 4 bonds per step (stretch, critical stretch, failure, force scalar t, energy
// term) and writes t, e and q per bond to a buffer, the rare breaking bonds' dissipation added lane
// by lane in bond order; pass 2 makes the in-order sums of the kGroup nodes interleaved. Every lane
// performs the operations of pmb_forces_general_scalar in its order (this file is compiled with
// -ffp-contract=off), so the results are its bits; tests/unit/material/test_pmb.cpp checks them.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "peridot/material/pmb_kernels.hpp"
#include "peridot/material/pmb_law.hpp"

#ifdef PERIDOT_SIMD_AVX2
namespace peridot::pmb_detail {

namespace {

using simd::madd;
using simd::Vec4;

constexpr int kGroup = 4;

// Lanes l < n of a 4-bit mask.
inline int lanes_of(unsigned n) {
  return static_cast<int>((1u << n) - 1);
}

// A 4-bit lane mask as a vector mask.
inline __m256d mask_of(int m) {
  return _mm256_castsi256_pd(
      _mm256_cmpgt_epi64(_mm256_and_si256(_mm256_set1_epi64x(m), _mm256_setr_epi64x(1, 2, 4, 8)),
                         _mm256_setzero_si256()));
}

template <bool Energy, bool Mixed, bool SA>
void general(const GeneralArgs& a, std::size_t begin, std::size_t end) {
  const std::size_t stride = LaneBuffer<4>::stride(a.off, begin, end);  // doubles per array
  constexpr int kArrays = Energy ? 5 : 4;  // t, ex, ey, ez [, q of bonds kept]
  const std::size_t groups = (end - begin + kGroup - 1) / kGroup;
  const __m256d c_all = _mm256_set1_pd(a.c), s0_all = _mm256_set1_pd(a.s0);
  const __m256d inf = _mm256_set1_pd(std::numeric_limits<double>::infinity());
  const bool force_on_break = SA && a.sa->force_on_breaking_step;
  const double* __restrict X = a.X;
  const double* __restrict U = a.U;
  const float* __restrict S = a.S;
#pragma omp parallel
  {
    LaneBuffer<4> storage(stride * kArrays * kGroup);
    double* const buf = storage.data();
#pragma omp for schedule(static)
    for (std::size_t g = 0; g < groups; ++g) {
      const std::size_t i0 = begin + g * kGroup;
      const int members = static_cast<int>(std::min<std::size_t>(kGroup, end - i0));
      int len[kGroup] = {};
      for (int l = 0; l < members; ++l) {
        const std::size_t i = i0 + l;
        double* __restrict tb = buf + stride * kArrays * l;
        double* __restrict xb = tb + stride;
        double* __restrict yb = xb + stride;
        double* __restrict zb = yb + stride;
        const __m256d xi = _mm256_set1_pd(X[3 * i]), yi = _mm256_set1_pd(X[3 * i + 1]),
                      zi = _mm256_set1_pd(X[3 * i + 2]);
        const __m256d ui = _mm256_set1_pd(U[3 * i]), vi = _mm256_set1_pd(U[3 * i + 1]),
                      wi = _mm256_set1_pd(U[3 * i + 2]);
        const double* crow = nullptr;
        const double* s0row = nullptr;
        std::uint16_t bi = 0;
        if constexpr (Mixed) {
          bi = a.blk[i];
          crow = a.pairs->c.data() + bi * a.pairs->num_blocks;
          s0row = a.pairs->s0.data() + bi * a.pairs->num_blocks;
        }
        __m256d prev_i = inf, smin = inf;
        if constexpr (SA) prev_i = _mm256_set1_pd(a.sa->s0_prev[i - a.sa->base]);
        bool any = false;
        double first = 0;  // the stretch of the first bond intact at the start
        double lost = 0;
        const std::uint64_t k0 = a.off[i], k1 = a.off[i + 1];
        len[l] = static_cast<int>(k1 - k0);
        for (std::uint64_t k = k0; k < k1; k += 4) {
          const std::size_t q = k - k0;
          const unsigned n = static_cast<unsigned>(std::min<std::uint64_t>(4, k1 - k));
          const int lanes = lanes_of(n);
          // Lanes past the family repeat its first bond (harmless numbers, masked off below).
          alignas(32) std::uint32_t jj[4];
          int was = 0, keep = 0;
          simd::load_lanes(a.nb, a.intact, k, n, kBondNoFail, jj, was, keep);
          __m256d xj, yj, zj, Vj, uj, vj, wj, s0j;
          simd::load_columns4(a.XV, jj, xj, yj, zj, Vj);
          simd::load_columns4(a.US, jj, uj, vj, wj, s0j);
          __m256d c = c_all, s0 = s0_all;
          __m256d same = _mm256_castsi256_pd(_mm256_set1_epi64x(-1));  // bonds within i's block
          if constexpr (Mixed) {
            alignas(32) double cb[4], sb[4];
            alignas(32) std::int64_t eq[4];
            for (int b = 0; b < 4; ++b) {
              const std::uint16_t bj = a.blk[jj[b]];
              cb[b] = crow[bj];
              sb[b] = s0row[bj];
              eq[b] = bj == bi ? -1 : 0;
            }
            c = _mm256_load_pd(cb);
            s0 = _mm256_load_pd(sb);
            same = _mm256_castsi256_pd(_mm256_load_si256(reinterpret_cast<const __m256i*>(eq)));
          }
          const __m256d dx = _mm256_sub_pd(xj, xi), dy = _mm256_sub_pd(yj, yi),
                        dz = _mm256_sub_pd(zj, zi);
          const __m256d ex = _mm256_add_pd(dx, _mm256_sub_pd(uj, ui));
          const __m256d ey = _mm256_add_pd(dy, _mm256_sub_pd(vj, vi));
          const __m256d ez = _mm256_add_pd(dz, _mm256_sub_pd(wj, wi));
          const __m256d r0 = _mm256_sqrt_pd(
              _mm256_fmadd_pd(dz, dz, _mm256_fmadd_pd(dx, dx, _mm256_mul_pd(dy, dy))));
          const __m256d r = _mm256_sqrt_pd(
              _mm256_fmadd_pd(ez, ez, _mm256_fmadd_pd(ex, ex, _mm256_mul_pd(ey, ey))));
          // madd(-0.0, |xi|, |y| - |xi|) of the scalar code is |y| - |xi| exactly.
          const __m256d s = pmb_law::stretch<Vec4>(r, r0);
          __m256d cw = c;
          if (S) cw = _mm256_mul_pd(c, _mm256_cvtps_pd(simd::load_weights(S, k, n)));
          if constexpr (SA) {
            if (!any && was) {
              any = true;
              alignas(32) double sl[4];
              _mm256_store_pd(sl, s);
              first = sl[__builtin_ctz(static_cast<unsigned>(was))];
            }
            const __m256d wasv = mask_of(was);
            // (s < smin) ? s : smin where the bond was intact.
            smin = _mm256_blendv_pd(smin, _mm256_min_pd(s, smin), wasv);
            // s0 = std::min(s0_prev_i, s0_prev_j) = (prev_j < prev_i) ? prev_j : prev_i.
            s0 = _mm256_blendv_pd(s0, _mm256_min_pd(s0j, prev_i), same);
          }
          const int le = _mm256_movemask_pd(_mm256_cmp_pd(s, s0, _CMP_LE_OQ));
          const int ok = was & (le | keep) & lanes;
          const int breaks = was & ~ok;
          const int pushes = force_on_break ? was : ok;
          const __m256d pushv = mask_of(pushes);
          _mm256_store_pd(tb + q, _mm256_and_pd(pushv, pmb_law::force<Vec4>(cw, s, r, Vj)));
          _mm256_store_pd(xb + q, ex);
          _mm256_store_pd(yb + q, ey);
          _mm256_store_pd(zb + q, ez);
          if (Energy || breaks) {
            const __m256d qv = _mm256_mul_pd(pmb_law::energy<Vec4>(cw, s, r0), Vj);
            if constexpr (Energy) {
              const __m256d okv = mask_of(ok);
              _mm256_store_pd(zb + stride + q, _mm256_and_pd(okv, qv));
            }
            if (breaks) {
              alignas(32) double e[4], ss[4], rr[4], rr0[4];
              _mm256_store_pd(e, qv);
              _mm256_store_pd(ss, s);
              _mm256_store_pd(rr, r);
              _mm256_store_pd(rr0, r0);
              for (unsigned b = 0; b < n; ++b)
                if (breaks >> b & 1) {
                  lost += breaking_loss(a.Vel, a.step_dt, i, jj[b], xb[q + b], yb[q + b], zb[q + b],
                                        rr[b], rr0[b], ss[b], e[b]);
                  a.intact[k + b] = 0;
                }
            }
          }
        }
        a.D[i] += lost;
        if constexpr (SA) {
          alignas(32) double sl[4];
          _mm256_store_pd(sl, smin);
          const double lanemin = std::min(std::min(sl[0], sl[1]), std::min(sl[2], sl[3]));
          const double m = std::isnan(first) ? first : lanemin;
          a.sa->s0_next[i - a.sa->base] =
              any ? madd(-a.sa->alpha, m,
                         a.sa->s00_node ? a.sa->s00_node[i - a.sa->base] : a.sa->s00)
                  : std::numeric_limits<double>::infinity();
        }
      }
      pmb_detail::sum_group<kGroup, Energy, false>(buf, stride, kArrays, len, members, i0, a.F,
                                                   a.W);
    }
  }
}

template <bool Energy, bool Mixed>
void general(const GeneralArgs& a, std::size_t begin, std::size_t end) {
  if (a.sa)
    general<Energy, Mixed, true>(a, begin, end);
  else
    general<Energy, Mixed, false>(a, begin, end);
}

// The plain kernel (pmb.cpp's pmb_avx512 in 4 lanes): constant c and s0 (the pair's across
// blocks), no weights; energy as madd(q, V_j, W) in pass 2.
template <bool Energy, bool Mixed>
void plain(const KernelArgs& a, const double* __restrict XV, const double* __restrict US,
           std::size_t begin, std::size_t end) {
  const std::size_t stride = LaneBuffer<4>::stride(a.off, begin, end);  // doubles per array
  constexpr int kArrays = Energy ? 6 : 4;  // t, ex, ey, ez [, q masked, V_j]
  const std::size_t groups = (end - begin + kGroup - 1) / kGroup;
  const __m256d c_all = _mm256_set1_pd(a.c), s0_all = _mm256_set1_pd(a.s0);
  const double* __restrict X = a.X;
  const double* __restrict U = a.U;
#pragma omp parallel
  {
    LaneBuffer<4> storage(stride * kArrays * kGroup);
    double* const buf = storage.data();
#pragma omp for schedule(static)
    for (std::size_t g = 0; g < groups; ++g) {
      const std::size_t i0 = begin + g * kGroup;
      const int members = static_cast<int>(std::min<std::size_t>(kGroup, end - i0));
      int len[kGroup] = {};
      for (int l = 0; l < members; ++l) {
        const std::size_t i = i0 + l;
        double* __restrict tb = buf + stride * kArrays * l;
        double* __restrict xb = tb + stride;
        double* __restrict yb = xb + stride;
        double* __restrict zb = yb + stride;
        const __m256d xi = _mm256_set1_pd(X[3 * i]), yi = _mm256_set1_pd(X[3 * i + 1]),
                      zi = _mm256_set1_pd(X[3 * i + 2]);
        const __m256d ui = _mm256_set1_pd(U[3 * i]), vi = _mm256_set1_pd(U[3 * i + 1]),
                      wi = _mm256_set1_pd(U[3 * i + 2]);
        const double* crow = nullptr;
        const double* s0row = nullptr;
        if constexpr (Mixed) {
          crow = a.pairs->c.data() + a.blk[i] * a.pairs->num_blocks;
          s0row = a.pairs->s0.data() + a.blk[i] * a.pairs->num_blocks;
        }
        double lost = 0;
        const std::uint64_t k0 = a.off[i], k1 = a.off[i + 1];
        len[l] = static_cast<int>(k1 - k0);
        for (std::uint64_t k = k0; k < k1; k += 4) {
          const std::size_t q = k - k0;
          const unsigned n = static_cast<unsigned>(std::min<std::uint64_t>(4, k1 - k));
          // Lanes past the family repeat its first bond (harmless numbers, masked off below).
          alignas(32) std::uint32_t jj[4];
          int was = 0, keep = 0;
          simd::load_lanes(a.nb, a.intact, k, n, kBondNoFail, jj, was, keep);
          __m256d xj, yj, zj, Vj, uj, vj, wj, unused;
          simd::load_columns4(XV, jj, xj, yj, zj, Vj);
          simd::load_columns4(US, jj, uj, vj, wj, unused);
          __m256d c = c_all, s0 = s0_all;
          if constexpr (Mixed) {
            alignas(32) double cb[4], sb[4];
            for (int b = 0; b < 4; ++b) {
              cb[b] = crow[a.blk[jj[b]]];
              sb[b] = s0row[a.blk[jj[b]]];
            }
            c = _mm256_load_pd(cb);
            s0 = _mm256_load_pd(sb);
          }
          const __m256d dx = _mm256_sub_pd(xj, xi), dy = _mm256_sub_pd(yj, yi),
                        dz = _mm256_sub_pd(zj, zi);
          const __m256d ex = _mm256_add_pd(dx, _mm256_sub_pd(uj, ui));
          const __m256d ey = _mm256_add_pd(dy, _mm256_sub_pd(vj, vi));
          const __m256d ez = _mm256_add_pd(dz, _mm256_sub_pd(wj, wi));
          const __m256d r0 = _mm256_sqrt_pd(
              _mm256_fmadd_pd(dz, dz, _mm256_fmadd_pd(dx, dx, _mm256_mul_pd(dy, dy))));
          const __m256d r = _mm256_sqrt_pd(
              _mm256_fmadd_pd(ez, ez, _mm256_fmadd_pd(ex, ex, _mm256_mul_pd(ey, ey))));
          const __m256d s = pmb_law::stretch<Vec4>(r, r0);
          const int le = _mm256_movemask_pd(_mm256_cmp_pd(s, s0, _CMP_LE_OQ));
          const int ok = was & (le | keep);
          const int breaks = was & ~ok;
          _mm256_store_pd(tb + q, _mm256_and_pd(mask_of(ok), pmb_law::force<Vec4>(c, s, r, Vj)));
          _mm256_store_pd(xb + q, ex);
          _mm256_store_pd(yb + q, ey);
          _mm256_store_pd(zb + q, ez);
          if (Energy || breaks) {
            const __m256d qv = pmb_law::energy<Vec4>(c, s, r0);
            if constexpr (Energy) {
              _mm256_store_pd(zb + stride + q, _mm256_and_pd(mask_of(ok), qv));
              _mm256_store_pd(zb + 2 * stride + q, Vj);
            }
            if (breaks) {
              alignas(32) double e[4], rr[4], rr0[4];
              _mm256_store_pd(e, _mm256_mul_pd(qv, Vj));
              _mm256_store_pd(rr, r);
              _mm256_store_pd(rr0, r0);
              for (unsigned b = 0; b < n; ++b)
                if (breaks >> b & 1) {
                  lost += e[b] * previous_stretch_ratio(a, i, jj[b], xb[q + b], yb[q + b],
                                                        zb[q + b], rr[b], rr0[b]);
                  a.intact[k + b] = 0;
                }
            }
          }
        }
        a.D[i] += lost;
      }
      pmb_detail::sum_group<kGroup, Energy, true>(buf, stride, kArrays, len, members, i0, a.F, a.W);
    }
  }
}
}  // namespace

void pmb_avx2(const KernelArgs& a, const double* XV, const double* US, std::size_t begin,
              std::size_t end, bool energy) {
  if (a.pairs) {
    if (energy)
      plain<true, true>(a, XV, US, begin, end);
    else
      plain<false, true>(a, XV, US, begin, end);
  } else {
    if (energy)
      plain<true, false>(a, XV, US, begin, end);
    else
      plain<false, false>(a, XV, US, begin, end);
  }
}

void general_avx2(const GeneralArgs& a, std::size_t begin, std::size_t end, bool energy) {
  if (a.pairs) {
    if (energy)
      general<true, true>(a, begin, end);
    else
      general<false, true>(a, begin, end);
  } else {
    if (energy)
      general<true, false>(a, begin, end);
    else
      general<false, false>(a, begin, end);
  }
}

}  // namespace peridot::pmb_detail
#endif
