// EMU's inelastic bond laws on PMB bonds: micro-plastic (elastic-perfectly-plastic) and
// visco-micro-elastic bonds (material/pmb.hpp, pmb_forces_inelastic). One node at a time, its
// family in order; both ends of a bond compute the same stretch from the negated vectors and
// advance the same per-bond state, so a bond yields, flows and breaks alike at both ends.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <type_traits>
#include <vector>

#include "peridot/core/simd.hpp"
#include "peridot/material/pmb.hpp"
#include "peridot/material/pmb_law.hpp"

namespace peridot {

void pmb_forces_inelastic(Model& m, std::size_t begin, std::size_t end, double c_own, double s0_own,
                          double alpha_own, const BondPairs* pairs, bool energy,
                          const InelasticBonds& in) {
  using simd::madd;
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
  const bool plastic = in.plastic != nullptr, viscous = in.stretch_prev != nullptr;
  const std::size_t b0 = plastic ? in.plastic->bond_begin : in.stretch_prev->bond_begin;
  const double* sp = plastic ? in.plastic->read() : nullptr;
  double* sp_next = plastic ? in.plastic->write() : nullptr;
  const double* pw = plastic ? in.plastic_work->read() : nullptr;
  double* pw_next = plastic ? in.plastic_work->write() : nullptr;
  const double* sn = viscous ? in.stretch_prev->read() : nullptr;
  double* sn_next = viscous ? in.stretch_prev->write() : nullptr;
  const double* vw = viscous ? in.viscous_work->read() : nullptr;
  double* vw_next = viscous ? in.viscous_work->write() : nullptr;
  const double dt = m.history_dt, sy = in.s_yield, tau = in.tau;
  const std::size_t own = begin < end ? bk[begin] : 0;
  const double* str = in.strength;
  const std::size_t sb = in.strength_base;

  if (!pairs && !dT) {
    // One block without thermal strain: each node's bonds in two loops, the first computing
    // each bond's stretch, plastic stretch, force and energy terms independently of the others
    // (GCC vectorises it), the second breaking bonds and adding the terms in the family's order.
    // The operations per bond are those of the general loop below, so the numbers are its bits.
    // a or b by the bits, without a branch (a conditional expression of computed values may be
    // compiled into one, which stops the vectoriser).
    auto select = [](bool c, double a, double b) {
      std::uint64_t ia, ib;
      std::memcpy(&ia, &a, sizeof ia);
      std::memcpy(&ib, &b, sizeof ib);
      const std::uint64_t mask = std::uint64_t{0} - static_cast<std::uint64_t>(c);
      const std::uint64_t r = (ia & mask) | (ib & ~mask);
      double out;
      std::memcpy(&out, &r, sizeof out);
      return out;
    };
    auto run = [&](auto plastic_c, auto viscous_c, auto weighted_c, auto step_c) {
      constexpr bool kPlastic = decltype(plastic_c)::value, kViscous = decltype(viscous_c)::value,
                     kWeighted = decltype(weighted_c)::value, kStep = decltype(step_c)::value;
      const double syl = sy, taul = tau, dtl = dt, s0l = s0_own, cl = c_own;
#pragma omp parallel
      {
        std::vector<double> buf;
#pragma omp for schedule(static)
        for (std::size_t i = begin; i < end; ++i) {
          const std::uint64_t k0 = off[i], nk = off[i + 1] - k0;
          if (buf.size() < 8 * nk) buf.resize(8 * nk);
          double *bs = buf.data(), *bt = bs + nk, *bx = bt + nk, *by = bx + nk, *bz = by + nk,
                 *be = bz + nk, *bp = be + nk, *bv = bp + nk;
#pragma omp simd
          for (std::uint64_t q = 0; q < nk; ++q) {
            const std::uint64_t k = k0 + q;
            const std::size_t kb = k - b0;
            const std::size_t j = nb[k];
            const double dx = X[3 * j] - X[3 * i], dy = X[3 * j + 1] - X[3 * i + 1],
                         dz = X[3 * j + 2] - X[3 * i + 2];
            const double ex = dx + (U[3 * j] - U[3 * i]), ey = dy + (U[3 * j + 1] - U[3 * i + 1]),
                         ez = dz + (U[3 * j + 2] - U[3 * i + 2]);
            const double r0 = std::sqrt(madd(dz, dz, madd(dx, dx, dy * dy)));
            const double r = std::sqrt(madd(ez, ez, madd(ex, ex, ey * ey)));
            const double strain0 = 0.0;
            const double s = madd(-strain0, r0, r - r0) / r0;
            double cw = cl;
            if constexpr (kWeighted) cw = cl * S[k];
            const double q0 = 0.25 * cw * r0 * V[j];
            double se = s;
            if constexpr (kPlastic) {
              const double p0 = sp[kb], d = s - p0, above = s - syl, below = s + syl;
              const double p = select(d > syl, above, select(d < -syl, below, p0));
              bp[q] = 2.0 * q0 * (s - p) * (p - p0);
              sp_next[kb] = p;  // the second loop keeps the committed value of broken bonds
              se = s - p;
            }
            double sv = se;
            if constexpr (kViscous) {
              double rate = 0.0;
              if constexpr (kStep) rate = (s - sn[kb]) / dtl;
              sv += taul * rate;
              bv[q] = 2.0 * q0 * taul * rate * (s - sn[kb]);
              sn_next[kb] = s;  // likewise, and of bonds that break now
            }
            bs[q] = s;
            be[q] = q0 * se * se;
            bt[q] = cw * sv / r * V[j];
            bx[q] = ex;
            by[q] = ey;
            bz[q] = ez;
          }
          double fx = 0, fy = 0, fz = 0, w = 0, lost = 0, plastic_work = 0, viscous_work = 0;
          for (std::uint64_t q = 0; q < nk; ++q) {
            const std::uint64_t k = k0 + q;
            const std::size_t kb = k - b0;
            if (!intact[k]) {
              if constexpr (kPlastic) sp_next[kb] = sp[kb];
              if constexpr (kViscous) sn_next[kb] = sn[kb];
              continue;
            }
            if constexpr (kPlastic) plastic_work += bp[q];
            const double s0b = str ? std::min(str[i - sb], str[nb[k] - sb]) : s0l;
            if (!(bs[q] <= s0b) && intact[k] != kBondNoFail) {
              intact[k] = kBondBroken;
              lost += be[q];
              if constexpr (kViscous) sn_next[kb] = sn[kb];
              continue;
            }
            if constexpr (kViscous) viscous_work += bv[q];
            fx = madd(bt[q], bx[q], fx);
            fy = madd(bt[q], by[q], fy);
            fz = madd(bt[q], bz[q], fz);
            if (energy) w += be[q];
          }
          F[3 * i] = fx;
          F[3 * i + 1] = fy;
          F[3 * i + 2] = fz;
          if (energy) W[i] = w;
          D[i] += lost;
          if constexpr (kPlastic) pw_next[i] = pw[i] + plastic_work;
          if constexpr (kViscous) vw_next[i] = vw[i] + viscous_work;
        }
      }
    };
    auto weights = [&](auto p, auto v) {
      if (S && dt > 0)
        run(p, v, std::true_type{}, std::true_type{});
      else if (S)
        run(p, v, std::true_type{}, std::false_type{});
      else if (dt > 0)
        run(p, v, std::false_type{}, std::true_type{});
      else
        run(p, v, std::false_type{}, std::false_type{});
    };
    if (plastic && viscous)
      weights(std::true_type{}, std::true_type{});
    else if (plastic)
      weights(std::true_type{}, std::false_type{});
    else
      weights(std::false_type{}, std::true_type{});
    return;
  }

#pragma omp parallel for schedule(static)
  for (std::size_t i = begin; i < end; ++i) {
    double fx = 0, fy = 0, fz = 0, w = 0, lost = 0, plastic_work = 0, viscous_work = 0;
    for (std::uint64_t k = off[i]; k < off[i + 1]; ++k) {
      const std::size_t kb = k - b0;
      // The state stays as committed for bonds that carry no force or leave the block.
      if (plastic) sp_next[kb] = sp[kb];
      if (viscous) sn_next[kb] = sn[kb];
      if (!intact[k]) continue;
      const std::size_t j = nb[k];
      const double dx = X[3 * j] - X[3 * i], dy = X[3 * j + 1] - X[3 * i + 1],
                   dz = X[3 * j + 2] - X[3 * i + 2];
      const double ex = dx + (U[3 * j] - U[3 * i]), ey = dy + (U[3 * j + 1] - U[3 * i + 1]),
                   ez = dz + (U[3 * j + 2] - U[3 * i + 2]);
      const double r0 = std::sqrt(madd(dz, dz, madd(dx, dx, dy * dy)));
      const double r = std::sqrt(madd(ez, ez, madd(ex, ex, ey * ey)));
      const bool inside = !pairs || bk[j] == own;
      const double c = inside ? c_own : pairs->c_of(own, bk[j]);
      const double s0 = !inside ? pairs->s0_of(own, bk[j])
                        : str   ? std::min(str[i - sb], str[j - sb])
                                : s0_own;
      const double alpha = pairs ? 0.5 * (pairs->alpha[own] + pairs->alpha[bk[j]]) : alpha_own;
      const double strain0 = dT ? alpha * 0.5 * (dT[i] + dT[j]) : 0.0;
      const double s = pmb_law::stretch(r, r0, strain0);
      const double cw = S ? c * S[k] : c;
      const double q0 = 0.25 * cw * r0 * V[j];  // energy per (elastic stretch)^2
      // Micro-plastic: the elastic stretch s - s_p stays within +-s_Y.
      double se = s;
      if (plastic && inside) {
        double p = sp[kb];
        if (s - p > sy)
          p = s - sy;
        else if (s - p < -sy)
          p = s + sy;
        plastic_work += 2.0 * q0 * (s - p) * (p - sp[kb]);  // 1/2 c w (s - s_p) ds_p |xi| V
        sp_next[kb] = p;
        se = s - p;
      }
      if (!(s <= s0) && intact[k] != kBondNoFail) {
        intact[k] = kBondBroken;
        lost += q0 * se * se;
        continue;
      }
      // Visco-micro-elastic: c w tau ds/dt along the bond.
      double sv = se;
      if (viscous && inside) {
        const double rate = dt > 0 ? (s - sn[kb]) / dt : 0.0;
        sv += tau * rate;
        viscous_work += 2.0 * q0 * tau * rate * (s - sn[kb]);  // 1/2 c w tau sdot ds |xi| V
        sn_next[kb] = s;
      }
      const double t = pmb_law::force(cw, sv, r, V[j]);
      fx = madd(t, ex, fx);
      fy = madd(t, ey, fy);
      fz = madd(t, ez, fz);
      if (energy) w += pmb_law::energy(cw, se, r0) * V[j];
    }
    F[3 * i] = fx;
    F[3 * i + 1] = fy;
    F[3 * i + 2] = fz;
    if (energy) W[i] = w;
    D[i] += lost;
    if (plastic) pw_next[i] = pw[i] + plastic_work;
    if (viscous) vw_next[i] = vw[i] + viscous_work;
  }
}

}  // namespace peridot
