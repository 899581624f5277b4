#pragma once
// What lps.cpp's scalar and vector passes share (internal to material/): the kernels' arguments,
// a bond's numbers with its thermal strain, and the rare breaking of a node's bonds. lps.cpp is
// compiled with -ffp-contract=off (src/CMakeLists.txt), and so is every use of these.
#include <cstddef>
#include <cstdint>

#include "peridot/core/simd.hpp"
#include "peridot/material/material.hpp"
#include "peridot/material/ordinary_state.hpp"

namespace peridot::lps_detail {

using ordinary::Bond;
using ordinary::bond;

struct Args {
  const double *X, *U, *V, *Vel;
  double step_dt;
  const std::uint64_t* off;
  const std::uint32_t* nb;
  const std::uint16_t* bk;
  std::uint8_t* intact;
  const float* S;
  const double* dT;
  const double* inv_m;
  double* theta;
  double *F, *W, *D;
  double* rows;  // LpsMaterial::rows_ (vector path only)
  const BondPairs* pairs;
  std::size_t own;
  double a, b, kappa, theta_factor, s0, alpha;
  // Per node, sigma = (b/tf) theta (m - m')/m^2 (m' = sum w |xi|^2 V over the bonds counted in
  // theta): the force state's term -sigma |xi| that makes it the derivative of the node's energy
  // once its family has lost bonds (lps.hpp). sig[stride i]: the 4th column of rows_ where it
  // exists, else LpsMaterial::sigma_.
  double* sig;
  std::size_t sig_stride;
  bool s_always;  // the analytic m: S is not 0 for a whole family either
  // criterion: stress (LpsMaterial): the dilatations of the previous evaluation (null: the
  // stretch criterion) and beta/2; a bond within the block then holds while
  // e <= (s0 - beta (theta_i + theta_j)/2) |xi|, s0 = E s_c/(2G) (LpsMaterial).
  const double* theta_prev = nullptr;
  double half_beta = 0;
};

// The vector passes (lps_simd.cpp) for nodes [begin, end) of one block without thermal load,
// g.rows set: pass 0 the dilatations, pass 1 the forces (energy: and the strain energies). False
// where the build has no vector path (the scalar passes then run).
bool vector_pass(const Args& g, std::size_t begin, std::size_t end, int pass, bool scaled,
                 bool energy);

// The largest extension that bond (i, j) of one block holds at (the Mixed paths use s0 |xi|,
// no criterion: stress there). Both ends compute the same bits (the sum commutes).
inline double hold_limit(const Args& g, double s0, double r0, std::size_t i, std::size_t j) {
  if (g.theta_prev) return (s0 - g.half_beta * (g.theta_prev[i] + g.theta_prev[j])) * r0;
  return s0 * r0;
}

// sigma of a node from its dilatation, m' (sum w |xi|^2 V over the bonds counted in theta) and
// 1/m.
inline double sigma_of(const Args& g, double theta, double mp, double inv_m) {
  return g.b / g.theta_factor * theta * (1.0 - mp * inv_m) * inv_m;
}

// sigma of node i after its dilatation pass (theta its dilatation; lost: whether its family has
// a bond theta leaves out, broken now or before). A whole family with the numerical m has m' = m
// (to rounding): sigma is then exactly 0, and its forces keep their bits. Elsewhere m' is summed
// here, over the bonds left (rare, so the dilatation loop carries no extra sum): with the
// analytic m, at every node.
template <bool Mixed, bool Scaled>
inline double sigma_after(const Args& g, std::size_t i, double theta, bool lost) {
  if (!(lost || g.s_always)) return 0.0;
  double mp = 0;
  for (std::uint64_t k = g.off[i]; k < g.off[i + 1]; ++k) {
    if (!g.intact[k]) continue;
    const std::size_t j = g.nb[k];
    if constexpr (Mixed) {
      if (g.bk[j] != g.own && !g.pairs->state_based[g.bk[j]]) continue;
    }
    const double r0 = bond(g.X, g.U, i, j, 0.0).r0;
    const double w = Scaled ? g.S[k] : 1.0;
    mp += w * r0 * r0 * g.V[j];
  }
  return sigma_of(g, theta, mp, g.inv_m[i]);
}

// Thermal strain of bond i-j: the mean expansion coefficient of the two blocks times the mean
// temperature change of the two ends (0 without thermal load).
template <bool Mixed, bool Thermal>
inline double thermal_strain(const Args& g, std::size_t i, std::size_t j) {
  if constexpr (!Thermal) {
    return 0.0;
  } else if constexpr (Mixed) {
    return 0.5 * (g.pairs->alpha[g.own] + g.pairs->alpha[g.bk[j]]) * 0.5 * (g.dT[i] + g.dT[j]);
  } else {
    return g.alpha * 0.5 * (g.dT[i] + g.dT[j]);
  }
}

template <bool Mixed, bool Thermal>
inline Bond bond_at(const Args& g, std::size_t i, std::size_t j) {
  return bond(g.X, g.U, i, j, thermal_strain<Mixed, Thermal>(g, i, j));
}

// Rare: node i has bonds that fail at this configuration; mark them. The energy they take with
// them is the drop of the node's strain energy density at this configuration,
// W(old bonds) - W(new bonds) (dilatation and deviatoric parts; PMB bonds to bond-based blocks:
// 1/4 c s^2 |xi| V_j). Bonds are recomputed with bond(), which gives bitwise the numbers of the
// test that found the failure.
template <bool Mixed, bool Scaled, bool Thermal>
inline void break_bonds(const Args& g, std::size_t i) {
  const double inv_m = g.inv_m[i];
  auto is_state = [&](std::size_t j) {
    if constexpr (Mixed) return g.bk[j] == g.own || g.pairs->state_based[g.bk[j]] != 0;
    return true;
  };
  double sum_old = 0, sum_new = 0, spring_lost = 0, mp_old = 0, mp_new = 0;
  bool lost_old = false;  // whether the family had lost bonds before
  for (std::uint64_t k = g.off[i]; k < g.off[i + 1]; ++k) {
    if (!g.intact[k]) {
      lost_old = true;
      continue;
    }
    const std::size_t j = g.nb[k];
    const Bond b = bond_at<Mixed, Thermal>(g, i, j);
    const double w = Scaled ? g.S[k] : 1.0;
    const double s0 = Mixed ? g.pairs->s0_of(g.own, g.bk[j]) : g.s0;
    const bool fails =
        !(b.e <= (Mixed ? s0 * b.r0 : hold_limit(g, s0, b.r0, i, j))) && g.intact[k] != kBondNoFail;
    if (is_state(j)) {
      sum_old += w * b.r0 * b.e * g.V[j];
      mp_old += w * b.r0 * b.r0 * g.V[j];
      if (!fails) {
        sum_new += w * b.r0 * b.e * g.V[j];
        mp_new += w * b.r0 * b.r0 * g.V[j];
      }
    } else if (fails) {
      const double sv = b.e / b.r0;
      spring_lost += 0.25 * g.pairs->c_of(g.own, g.bk[j]) * w * sv * sv * b.r0 * g.V[j];
    }
    if (fails) g.intact[k] = 2;  // failing now: counted below, then set to 0
  }
  const double th_old = g.theta_factor * sum_old * inv_m;
  const double th_new = g.theta_factor * sum_new * inv_m;
  // As sigma_after computes them (the old one 0 if the family was whole).
  const double sig_old = lost_old || g.s_always ? sigma_of(g, th_old, mp_old, inv_m) : 0.0;
  const double sig_new = sigma_of(g, th_new, mp_new, inv_m);
  // Consistency with velocity Verlet: the step's second half-kick uses the forces after
  // the break, so the energy that leaves is the drop at u(n+1) less half the work the
  // change of i's force states, t_old - t_new, does over the step's extension increments
  // de = dt (v_j - v_i) . y/|y| (v is the mid-step velocity; dt = 0 at the first
  // evaluation).
  double dev_old = 0, dev_new = 0, work = 0;
  for (std::uint64_t k = g.off[i]; k < g.off[i + 1]; ++k) {
    if (!g.intact[k]) continue;
    const std::size_t j = g.nb[k];
    const Bond b = bond_at<Mixed, Thermal>(g, i, j);
    const double de = ordinary::extension_increment(g.Vel, g.step_dt, i, j, b);
    const double w = Scaled ? g.S[k] : 1.0;
    const bool fails = g.intact[k] == 2;
    if (!is_state(j)) {
      if (fails) {
        g.intact[k] = 0;
        work += 0.5 * g.pairs->c_of(g.own, g.bk[j]) * w * b.e / b.r0 * de * g.V[j];
      }
      continue;
    }
    const double d_old = b.e - th_old * b.r0 / g.theta_factor;
    dev_old += w * d_old * d_old * g.V[j];
    const double t_old = w * ((g.a * b.r0 * th_old + g.b * b.e) * inv_m - sig_old * b.r0);
    if (fails) {
      g.intact[k] = 0;
      work += t_old * de * g.V[j];
    } else {
      const double d_new = b.e - th_new * b.r0 / g.theta_factor;
      dev_new += w * d_new * d_new * g.V[j];
      const double t_new = w * ((g.a * b.r0 * th_new + g.b * b.e) * inv_m - sig_new * b.r0);
      work += (t_old - t_new) * de * g.V[j];
    }
  }
  g.D[i] += 0.5 * g.kappa * (th_old * th_old - th_new * th_new) +
            0.5 * g.b * inv_m * (dev_old - dev_new) + spring_lost - 0.5 * work;
}

}  // namespace peridot::lps_detail
