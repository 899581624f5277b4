// The PMB kernel with every option: per-bond weights (influence function, partial volumes,
// surface correction), thermal strain, the energy criterion, mixed blocks and the
// Silling-Askari criterion. The plain kernel in pmb.cpp serves the default case (constant
// influence, no correction, no thermal load) at full speed.
//
// This file is compiled with -ffp-contract=off (src/CMakeLists.txt): the arithmetic is spelled
// out, with madd (fma where the hardware fuses, FP_FAST_FMA) exactly where GCC 12 contracted the
// earlier version of this kernel at -O3 -march=native, so the numbers are the same bits as
// before, and the AVX-512 path below performs the same operations lane by lane:
//   xi = X_j - X_i;  e = xi + (U_j - U_i)
//   |xi| = sqrt(madd(xi_z, xi_z, madd(xi_x, xi_x, xi_y xi_y))), |y| likewise from e
//   s = madd(-strain0, |xi|, |y| - |xi|) / |xi|  (strain0 = alpha dT, 0 without thermal load)
//   cw = c S_k (S the float bond weight, 1 without);  q = ((((0.25 cw) s) s) |xi|) V_j
//   t = ((cw s) / |y|) V_j;  f_i = madd(t, e, f_i) over the family in order
//   W_i = W_i + q over the bonds intact after the pass, in order
//   a breaking bond adds (q (s - de/|xi|)) / s to D_i in order, de = (dt madd(dv_z, e_z,
//   madd(dv_x, e_x, dv_y e_y))) / |y| (breaking_loss)
//   Silling-Askari: s0_next_i = madd(-alpha, smin_i, s00) (s00 the node's own with a
//   statistical strength)
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <stdexcept>
#include <string_view>
#include <vector>

#include "peridot/core/simd.hpp"
#include "peridot/material/pmb.hpp"
#include "peridot/material/pmb_kernels.hpp"
#include "peridot/material/pmb_law.hpp"

namespace peridot {

using pmb_detail::breaking_loss;
using pmb_detail::GeneralArgs;
using pmb_detail::LaneBuffer;
using simd::madd;

void pmb_forces_general_scalar(Model& m, std::size_t begin, std::size_t end, double c_own,
                               double s0_own, double alpha_own, const BondPairs* pairs, bool energy,
                               const EnergyCriterion& crit, const SillingAskari* sa) {
  const double* X = m.x.data();
  const double* U = m.u.data();
  const double* V = m.volume.data();
  const auto* off = m.families.offset.data();
  const auto* nb = m.families.neighbor.data();
  const std::uint16_t* bk = m.block.data();
  std::uint8_t* intact = m.intact.data();
  const float* S = m.bond_scale.empty() ? nullptr : m.bond_scale.data();
  const double* dT = m.temperature_change.empty() ? nullptr : m.temperature_change.data();
  double* F = m.f.data();
  double* W = m.strain_energy_density.data();
  double* D = m.dissipated.data();
  const double* Vel = m.v.data();
  const double step_dt = m.step_dt;

#pragma omp parallel for schedule(static)
  for (std::size_t i = begin; i < end; ++i) {
    double fx = 0, fy = 0, fz = 0, w = 0, lost = 0;
    double smin = std::numeric_limits<double>::infinity();
    bool any = false;
    for (std::uint64_t k = off[i]; k < off[i + 1]; ++k) {
      if (!intact[k]) continue;
      const std::size_t j = nb[k];
      const double dx = X[3 * j] - X[3 * i], dy = X[3 * j + 1] - X[3 * i + 1],
                   dz = X[3 * j + 2] - X[3 * i + 2];
      const double ex = dx + (U[3 * j] - U[3 * i]), ey = dy + (U[3 * j + 1] - U[3 * i + 1]),
                   ez = dz + (U[3 * j + 2] - U[3 * i + 2]);
      const double r0 = std::sqrt(madd(dz, dz, madd(dx, dx, dy * dy)));
      const double r = std::sqrt(madd(ez, ez, madd(ex, ex, ey * ey)));
      double c = c_own, s0 = s0_own, alpha = alpha_own;
      bool by_energy = crit.wc > 0;
      if (pairs) {
        c = pairs->c_of(bk[i], bk[j]);
        s0 = pairs->s0_of(bk[i], bk[j]);
        alpha = 0.5 * (pairs->alpha[bk[i]] + pairs->alpha[bk[j]]);
        by_energy = by_energy && bk[i] == bk[j];
      }
      // Mechanical stretch: the thermal strain alpha dT (mean of the ends) comes off.
      const double strain0 = dT ? alpha * 0.5 * (dT[i] + dT[j]) : 0.0;
      const double s = pmb_law::stretch(r, r0, strain0);
      const double cw = S ? c * S[k] : c;
      const double q = pmb_law::energy(cw, s, r0) * V[j];
      if (sa) {
        smin = any ? std::min(smin, s) : s;
        any = true;
        if (!pairs || bk[i] == bk[j])
          s0 = std::min(sa->s0_prev[i - sa->base], sa->s0_prev[j - sa->base]);
      }
      bool fails;
      if (by_energy) {
        const double omega =
            crit.influence == Influence::Constant
                ? 1.0
                : influence(crit.influence, std::min(r0, crit.horizon), crit.horizon);
        fails = s > 0 && !(0.5 * c * omega * s * s * r0 < crit.wc);
      } else {
        fails = !(s <= s0);
      }
      if (fails && intact[k] != kBondNoFail) {
        intact[k] = 0;
        lost += breaking_loss(Vel, step_dt, i, j, ex, ey, ez, r, r0, s, q);
        if (!sa || !sa->force_on_breaking_step) continue;
      }
      const double t = pmb_law::force(cw, s, r, V[j]);
      fx = madd(t, ex, fx);
      fy = madd(t, ey, fy);
      fz = madd(t, ez, fz);
      if (energy && intact[k]) w += q;
    }
    F[3 * i] = fx;
    F[3 * i + 1] = fy;
    F[3 * i + 2] = fz;
    if (energy) W[i] = w;
    D[i] += lost;
    if (sa)
      sa->s0_next[i - sa->base] =
          any ? madd(-sa->alpha, smin, sa->s00_node ? sa->s00_node[i - sa->base] : sa->s00)
              : std::numeric_limits<double>::infinity();
  }
}

#ifdef PERIDOT_SIMD_AVX512
namespace {

// GCC 12 flags the _mm512_undefined_pd() inside some intrinsics as maybe-uninitialized.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

using simd::load_columns4;

// The vector path of the cases without thermal strain and energy criterion, in the layout of
// pmb_avx512 (pmb.cpp): nodes kGroup at a time; pass 1 takes 8 bonds per step in AVX-512 lanes
// (stretch, critical stretch, failure, force scalar t, energy term) and writes t, e and q per
// bond to a buffer, the rare breaking bonds' dissipation is added lane by lane in bond order;
// pass 2 makes the in-order sums of the kGroup nodes interleaved. Silling-Askari: smin is the
// sequential min (std::min(smin, s): NaN stretches after the first are skipped, a NaN first one
// stays) over the bonds intact at the start: lanewise minima of the non-NaN stretches and the
// first stretch give it exactly, since s = (|y| - |xi|)/|xi| is never -0 for |xi| > 0.
// Bonds that add nothing (broken, or not pushing) store t = 0 and q = 0, which leave the sums
// as they are: madd(0, e, f) = f and w + 0 = w, f and w starting at +0 and never becoming -0.
constexpr int kGroup = 4;

template <bool Energy, bool Mixed, bool SA>
void general_avx512(const GeneralArgs& a, std::size_t begin, std::size_t end) {
  const std::size_t stride = LaneBuffer<8>::stride(a.off, begin, end);  // doubles per array
  constexpr int kArrays = Energy ? 5 : 4;  // t, ex, ey, ez [, q of bonds kept]
  const std::size_t groups = (end - begin + kGroup - 1) / kGroup;
  const __m512d c_all = _mm512_set1_pd(a.c), s0_all = _mm512_set1_pd(a.s0);
  const __m512d inf = _mm512_set1_pd(std::numeric_limits<double>::infinity());
  const bool force_on_break = SA && a.sa->force_on_breaking_step;
  const double* __restrict X = a.X;
  const double* __restrict U = a.U;
  const float* __restrict S = a.S;
#pragma omp parallel
  {
    LaneBuffer<8> storage(stride * kArrays * kGroup);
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
        const __m512d xi = _mm512_set1_pd(X[3 * i]), yi = _mm512_set1_pd(X[3 * i + 1]),
                      zi = _mm512_set1_pd(X[3 * i + 2]);
        const __m512d ui = _mm512_set1_pd(U[3 * i]), vi = _mm512_set1_pd(U[3 * i + 1]),
                      wi = _mm512_set1_pd(U[3 * i + 2]);
        const double* crow = nullptr;
        const double* s0row = nullptr;
        __m256i bi = _mm256_setzero_si256();
        if constexpr (Mixed) {
          crow = a.pairs->c.data() + a.blk[i] * a.pairs->num_blocks;
          s0row = a.pairs->s0.data() + a.blk[i] * a.pairs->num_blocks;
          bi = _mm256_set1_epi32(a.blk[i]);
        }
        __m512d prev_i = inf, smin = inf;
        if constexpr (SA) prev_i = _mm512_set1_pd(a.sa->s0_prev[i - a.sa->base]);
        bool any = false;
        double first = 0;  // the stretch of the first bond intact at the start
        double lost = 0;
        const std::uint64_t k0 = a.off[i], k1 = a.off[i + 1];
        len[l] = static_cast<int>(k1 - k0);
        for (std::uint64_t k = k0; k < k1; k += 8) {
          const std::size_t q = k - k0;
          const unsigned n = static_cast<unsigned>(std::min<std::uint64_t>(8, k1 - k));
          const __mmask8 lanes = static_cast<__mmask8>((1u << n) - 1);
          // Lanes past the family repeat its first bond (harmless numbers, masked off below).
          const __m256i jv = _mm256_mask_loadu_epi32(_mm256_set1_epi32(static_cast<int>(a.nb[k])),
                                                     lanes, a.nb + k);
          alignas(32) std::uint32_t jj[8];
          _mm256_store_si256(reinterpret_cast<__m256i*>(jj), jv);
          __m512d xj, yj, zj, Vj, uj, vj, wj, s0j;
          load_columns4(a.XV, jj, xj, yj, zj, Vj);
          load_columns4(a.US, jj, uj, vj, wj, s0j);
          __m512d c = c_all, s0 = s0_all;
          __mmask8 same = lanes;  // bonds within i's block
          if constexpr (Mixed) {
            alignas(32) std::int32_t bj[8];
            for (int b = 0; b < 8; ++b) bj[b] = a.blk[jj[b]];
            const __m256i bv = _mm256_load_si256(reinterpret_cast<const __m256i*>(bj));
            c = _mm512_i32gather_pd(bv, crow, 8);
            s0 = _mm512_i32gather_pd(bv, s0row, 8);
            same = _mm256_mask_cmpeq_epi32_mask(lanes, bv, bi);
          }
          const __m512d dx = _mm512_sub_pd(xj, xi), dy = _mm512_sub_pd(yj, yi),
                        dz = _mm512_sub_pd(zj, zi);
          const __m512d ex = _mm512_add_pd(dx, _mm512_sub_pd(uj, ui));
          const __m512d ey = _mm512_add_pd(dy, _mm512_sub_pd(vj, vi));
          const __m512d ez = _mm512_add_pd(dz, _mm512_sub_pd(wj, wi));
          const __m512d r0 = _mm512_sqrt_pd(
              _mm512_fmadd_pd(dz, dz, _mm512_fmadd_pd(dx, dx, _mm512_mul_pd(dy, dy))));
          const __m512d r = _mm512_sqrt_pd(
              _mm512_fmadd_pd(ez, ez, _mm512_fmadd_pd(ex, ex, _mm512_mul_pd(ey, ey))));
          // madd(-0.0, |xi|, |y| - |xi|) of the scalar code is |y| - |xi| exactly.
          const __m512d s = pmb_law::stretch<simd::Vec8>(r, r0);
          const __m512d cw =
              S ? _mm512_mul_pd(c, _mm512_cvtps_pd(_mm256_maskz_loadu_ps(lanes, S + k))) : c;
          const __m128i state = _mm_maskz_loadu_epi8(lanes, a.intact + k);
          const __mmask8 was = static_cast<__mmask8>(_mm_test_epi8_mask(state, state));
          const __mmask8 keep = static_cast<__mmask8>(
              _mm_mask_cmpeq_epi8_mask(lanes, state, _mm_set1_epi8(kBondNoFail)));
          if constexpr (SA) {
            if (!any && was) {
              any = true;
              first = _mm512_cvtsd_f64(_mm512_maskz_compress_pd(was, s));
            }
            smin = _mm512_mask_min_pd(smin, was, s, smin);  // (s < smin) ? s : smin
            // s0 = std::min(s0_prev_i, s0_prev_j) = (prev_j < prev_i) ? prev_j : prev_i.
            s0 = _mm512_mask_min_pd(s0, same, s0j, prev_i);
          }
          const __mmask8 ok = was & (_mm512_cmp_pd_mask(s, s0, _CMP_LE_OQ) | keep);
          const __mmask8 breaks = was & ~ok;
          const __mmask8 pushes = force_on_break ? was : ok;
          _mm512_store_pd(tb + q,
                          _mm512_maskz_mov_pd(pushes, pmb_law::force<simd::Vec8>(cw, s, r, Vj)));
          _mm512_store_pd(xb + q, ex);
          _mm512_store_pd(yb + q, ey);
          _mm512_store_pd(zb + q, ez);
          if (Energy || breaks) {
            const __m512d qv = _mm512_mul_pd(pmb_law::energy<simd::Vec8>(cw, s, r0), Vj);
            if constexpr (Energy) _mm512_store_pd(zb + stride + q, _mm512_maskz_mov_pd(ok, qv));
            if (breaks) {
              alignas(64) double e[8], ss[8], rr[8], rr0[8];
              _mm512_store_pd(e, qv);
              _mm512_store_pd(ss, s);
              _mm512_store_pd(rr, r);
              _mm512_store_pd(rr0, r0);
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
          const double m = std::isnan(first) ? first : _mm512_reduce_min_pd(smin);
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
void general_avx512(const GeneralArgs& a, std::size_t begin, std::size_t end) {
  if (a.sa)
    general_avx512<Energy, Mixed, true>(a, begin, end);
  else
    general_avx512<Energy, Mixed, false>(a, begin, end);
}

#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

}  // namespace
#endif

void pack_pmb_rows(const Model& m, const SillingAskari* sa, PmbRows& rows) {
  const std::size_t n = m.num_local();
  rows.resize(8 * n);
  double* __restrict xv = rows.data();
  double* __restrict us = xv + 4 * n;
  const double* __restrict x = m.x.data();
  const double* __restrict u = m.u.data();
  const double* __restrict vol = m.volume.data();
#pragma omp parallel for schedule(static)
  for (std::size_t j = 0; j < n; ++j) {
    for (int d = 0; d < 3; ++d) {
      xv[4 * j + d] = x[3 * j + d];
      us[4 * j + d] = u[3 * j + d];
    }
    xv[4 * j + 3] = vol[j];
    us[4 * j + 3] =
        sa && j >= sa->base && j - sa->base < sa->size ? sa->s0_prev[j - sa->base] : 0.0;
  }
}

void pmb_forces_general(Model& m, std::size_t begin, std::size_t end, double c, double s0,
                        double alpha, const BondPairs* pairs, bool energy,
                        const EnergyCriterion& crit, const SillingAskari* sa,
                        [[maybe_unused]] PmbRows* rows) {
  // The kernels read s0_prev[i - base] for every i in [begin, end): a SillingAskari whose extent
  // [base, base + size) does not cover them (size left at 0 would pack s0 = 0 for every
  // neighbour and break every bond) is refused.
  if (sa && begin < end && (begin < sa->base || end - sa->base > sa->size))
    throw std::invalid_argument(
        "pmb_forces_general: SillingAskari [base, base + size) must cover [begin, end)");
#if defined(PERIDOT_SIMD_AVX512) || defined(PERIDOT_SIMD_AVX2)
  // Thermal strain and the energy criterion stay scalar.
  if (m.temperature_change.empty() && !(crit.wc > 0)) {
    PmbRows own;
    PmbRows& xvus = rows ? *rows : own;
    pack_pmb_rows(m, sa, xvus);
    const GeneralArgs a{m.x.data(),
                        m.u.data(),
                        m.v.data(),
                        m.families.offset.data(),
                        m.families.neighbor.data(),
                        m.block.data(),
                        m.intact.data(),
                        m.bond_scale.empty() ? nullptr : m.bond_scale.data(),
                        m.f.data(),
                        m.strain_energy_density.data(),
                        m.dissipated.data(),
                        m.step_dt,
                        c,
                        s0,
                        pairs,
                        sa,
                        xvus.data(),
                        xvus.data() + 4 * m.num_local()};
#ifdef PERIDOT_SIMD_AVX2
    pmb_detail::general_avx2(a, begin, end, energy);
#else
    if (pairs) {
      if (energy)
        general_avx512<true, true>(a, begin, end);
      else
        general_avx512<false, true>(a, begin, end);
    } else {
      if (energy)
        general_avx512<true, false>(a, begin, end);
      else
        general_avx512<false, false>(a, begin, end);
    }
#endif
    return;
  }
#endif
  pmb_forces_general_scalar(m, begin, end, c, s0, alpha, pairs, energy, crit, sa);
}

}  // namespace peridot
