#include "peridot/material/lps.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>

#include "peridot/core/simd.hpp"
#include "peridot/material/lps_kernels.hpp"
#include "peridot/material/ordinary_state.hpp"

namespace peridot {

std::vector<ParamSpec> LpsMaterial::parameters() {
  std::vector<ParamSpec> p = density_and_moduli_params();
  p.push_back(failure_param({"stretch", "stress"}));
  p.push_back(influence_param());
  p.push_back(thermal_expansion_param());
  p.push_back(weighted_volume_param());
  return p;
}

LpsMaterial::LpsMaterial(const MaterialParams& p, const MaterialContext& ctx)
    : density_(p.density),
      alpha_(p.thermal_expansion),
      influence_(p.influence),
      analytic_m_(p.analytic_weighted_volume),
      dimension_(ctx.dimension) {
  const IsotropicModuli mod = isotropic_moduli(p);
  K_ = mod.K;
  G_ = mod.G;
  kappa_ = plane_bulk_modulus(K_, G_, ctx);
  if (dimension_ == 3) {
    a_ = 3 * K_ - 5 * G_;
    b_ = 15 * G_;
    theta_factor_ = 3;
  } else {
    a_ = 2 * kappa_ - 4 * G_;
    b_ = 8 * G_;
    theta_factor_ = 2;
  }
  c_ = pmb_micromodulus(kappa_, influence_, ctx);
  s0_ = critical_stretch_of(p.failure, c_, influence_, ctx);
  if (p.values.has("failure")) {
    const ParamValues& f = p.values.table("failure");
    if (f.has("criterion") && f.choice("criterion") == "stress") {
      // sigma_n = lambda theta + 2G s, lambda = kappa - 2G/d (3D K - 2G/3; plane strain the
      // same; plane stress 2G nu/(1 - nu)): in units of 2G, s + beta theta.
      by_stress_ = true;
      stress_beta_ = (kappa_ - 2.0 * G_ / theta_factor_) / (2.0 * G_);
      // The critical sigma_n: the uniaxial tensile strength E s_c (2D: the plane's uniaxial
      // modulus, plane strain E/(1 - nu^2)), in units of 2G: E/(2G) s_c = (1 + nu) s_c (plane
      // strain 1/(1 - nu)), the sigma_n of a bond along a uniaxial stress at stretch s_c.
      const double E =
          dimension_ == 3 ? 9.0 * K_ * G_ / (3.0 * K_ + G_) : 4.0 * kappa_ * G_ / (kappa_ + G_);
      stress_s0_ = s0_ * E / (2.0 * G_);
    }
  }
}

namespace {

// This file is compiled with -ffp-contract=off (src/CMakeLists.txt): the lengths |xi| and |y|
// that decide a bond's failure are spelled out with explicit fmas, so the vector path, the
// scalar path and the re-computation where a bond breaks give bitwise the same numbers, and both
// ends of a bond (e at j is exactly -e at i) decide alike.
using simd::madd;

using ordinary::Bond;
using ordinary::bond;

using lps_detail::Args;
using lps_detail::bond_at;
using lps_detail::break_bonds;

// Options are template parameters so that the common case (one block, constant influence, no
// thermal load) carries no per-bond test: Mixed (several blocks), Scaled (bond weights),
// Thermal (temperature change).
template <bool Mixed, bool Scaled, bool Thermal>
void dilatation_pass(const Args& g, std::size_t begin, std::size_t end) {
#pragma omp parallel for schedule(static)
  for (std::size_t i = begin; i < end; ++i) {
    double sum = 0;
    int any_break = 0, lost = 0;
    const std::uint64_t k0 = g.off[i], k1 = g.off[i + 1];
    const std::uint32_t* nb = g.nb;
    const std::uint8_t* intact = g.intact;
    const double *X = g.X, *U = g.U, *V = g.V;
    const float* S = g.S;
    const double xi = X[3 * i], yi = X[3 * i + 1], zi = X[3 * i + 2];
    const double ui = U[3 * i], vi = U[3 * i + 1], wi = U[3 * i + 2];
    // The sums are vectorised (omp simd): their order is fixed by the build, not the thread
    // count, so results stay identical for any number of threads.
#pragma omp simd reduction(+ : sum) reduction(| : any_break, lost)
    for (std::uint64_t k = k0; k < k1; ++k) {
      // Written out (no Bond aggregate, no short-circuit, pointers hoisted) so that the loop
      // vectorises.
      const std::size_t j = nb[k];
      double s0 = g.s0, same = 1.0;
      if constexpr (Mixed) {
        const std::size_t bj = g.bk[j];
        same = (bj == g.own || g.pairs->state_based[bj]) ? 1.0 : 0.0;
        s0 = g.pairs->s0_of(g.own, bj);
      }
      const double dx = X[3 * j] - xi, dy = X[3 * j + 1] - yi, dz = X[3 * j + 2] - zi;
      const double ex = dx + (U[3 * j] - ui), ey = dy + (U[3 * j + 1] - vi),
                   ez = dz + (U[3 * j + 2] - wi);
      const double r0 = std::sqrt(madd(dz, dz, madd(dx, dx, dy * dy)));
      const double r = std::sqrt(madd(ez, ez, madd(ex, ex, ey * ey)));
      const double e = (r - r0) - thermal_strain<Mixed, Thermal>(g, i, j) * r0;
      const double w = Scaled ? S[k] : 1.0;
      const int was = intact[k];
      const double lim = Mixed ? s0 * r0 : hold_limit(g, s0, r0, i, j);
      const int holds = (e <= lim ? 1 : 0) | (was >> 1);  // kBondNoFail (3) always holds
      any_break |= was & (1 - holds);
      lost |= 1 - (was & holds);
      sum += static_cast<double>(was & holds) * same * w * r0 * e * V[j];
    }
    if (any_break) break_bonds<Mixed, Scaled, Thermal>(g, i);
    const double theta = g.theta_factor * sum * g.inv_m[i];
    g.theta[i] = theta;
    g.sig[g.sig_stride * i] = lps_detail::sigma_after<Mixed, Scaled>(g, i, theta, lost != 0);
  }
}

template <bool Mixed, bool Scaled, bool Thermal, bool Energy>
void force_pass(const Args& g, std::size_t begin, std::size_t end) {
#pragma omp parallel for schedule(static)
  for (std::size_t i = begin; i < end; ++i) {
    double fx = 0, fy = 0, fz = 0, dev = 0, spring = 0;
    const double inv_mi = g.inv_m[i], ti = g.theta[i], qi = ti * inv_mi;
    const double si = g.sig[g.sig_stride * i];
#pragma omp simd reduction(+ : fx, fy, fz, dev, spring)
    for (std::uint64_t k = g.off[i]; k < g.off[i + 1]; ++k) {
      const double live = g.intact[k] ? 1.0 : 0.0;  // broken bonds add exactly nothing
      const std::size_t j = g.nb[k];
      const Bond b = bond_at<Mixed, Thermal>(g, i, j);
      const double w = live * (Scaled ? g.S[k] : 1.0);
      const double inv_mj = g.inv_m[j];
      double t;
      bool state = true;
      if constexpr (Mixed) {
        const std::size_t bj = g.bk[j];
        if (bj == g.own) {
          t = w * (g.a * b.r0 * (qi + g.theta[j] * inv_mj) +
                   (g.b * b.e * (inv_mi + inv_mj) - b.r0 * (si + g.sig[g.sig_stride * j])));
        } else if (g.pairs->state_based[bj]) {
          // (Node j's own sigma term, its material's, is left out.)
          t = w *
              (g.a * b.r0 * qi + (g.b * b.e * inv_mi - b.r0 * si) +
               (g.pairs->state_a[bj] * b.r0 * g.theta[j] + g.pairs->state_b[bj] * b.e) * inv_mj);
        } else {
          const double c = g.pairs->c_of(g.own, bj), s = b.e / b.r0;
          t = c * w * s;
          state = false;
          if constexpr (Energy) spring += 0.25 * c * w * s * s * b.r0 * g.V[j];
        }
      } else {
        t = w * (g.a * b.r0 * (qi + g.theta[j] * inv_mj) +
                 (g.b * b.e * (inv_mi + inv_mj) - b.r0 * (si + g.sig[g.sig_stride * j])));
      }
      if constexpr (Energy) {
        if (state) {
          const double ed = b.e - ti * b.r0 / g.theta_factor;
          dev += w * ed * ed * g.V[j];
        }
      }
      const double h = t * g.V[j] / b.r;
      fx += h * b.ex;
      fy += h * b.ey;
      fz += h * b.ez;
    }
    g.F[3 * i] = fx;
    g.F[3 * i + 1] = fy;
    g.F[3 * i + 2] = fz;
    if constexpr (Energy) g.W[i] = 0.5 * g.kappa * ti * ti + 0.5 * g.b * inv_mi * dev + spring;
  }
}

template <bool Mixed, bool Scaled, bool Thermal>
void run_pass(const Args& g, std::size_t begin, std::size_t end, int pass, bool energy) {
  if constexpr (!Mixed && !Thermal) {
    if (g.rows && lps_detail::vector_pass(g, begin, end, pass, Scaled, energy)) return;
  }
  if (pass == 0)
    dilatation_pass<Mixed, Scaled, Thermal>(g, begin, end);
  else if (energy)
    force_pass<Mixed, Scaled, Thermal, true>(g, begin, end);
  else
    force_pass<Mixed, Scaled, Thermal, false>(g, begin, end);
}

}  // namespace

void LpsMaterial::setup(const Model& m, const BondPairs& pairs, std::size_t block) {
  // criterion: stress reads s0 |xi| on the Mixed paths: refused there.
  if (by_stress_ && pairs.mixed(block)) {
    throw std::invalid_argument(
        "model 'lps' with criterion: stress needs a block whose bonds stay within it (this "
        "block bonds to another block)");
  }
  // The rows exist from setup on every rank (exchange_scratch is a collective), for a block
  // whose bonds stay within it (BondPairs::isolated: the same on every rank).
  // The scalar passes keep sigma in the rows' 4th column where the rows exist, else in sigma_.
#if defined(PERIDOT_SIMD_AVX512) || defined(PERIDOT_SIMD_AVX2)
  if (!pairs.mixed(block)) rows_.assign(4 * m.num_local(), 0.0);
#else
  (void)pairs, (void)block;
#endif
  if (rows_.empty()) sigma_.assign(m.num_local(), 0.0);
}

void LpsMaterial::exchange_scratch(const par::Halo& halo, int after_pass) const {
  if (after_pass == 0 && !rows_.empty()) halo.exchange(rows_, 4);
  if (after_pass == 0 && !sigma_.empty()) halo.exchange(sigma_, 1);
}

void LpsMaterial::compute_forces(Model& m, const BlockInfo& blk, const BondPairs& pairs,
                                 const ForceCall& call, int pass) const {
  const bool energy = call.energy;
  // The block's index (blk is an entry of m.blocks; it may hold no node on this rank).
  const std::size_t own = static_cast<std::size_t>(&blk - m.blocks.data());
  Args g{m.x.data(),
         m.u.data(),
         m.volume.data(),
         m.v.data(),
         m.step_dt,
         m.families.offset.data(),
         m.families.neighbor.data(),
         m.block.data(),
         m.intact.data(),
         m.bond_scale.empty() ? nullptr : m.bond_scale.data(),
         m.temperature_change.empty() ? nullptr : m.temperature_change.data(),
         m.inverse_weighted_volume.data(),
         m.dilatation.data(),
         m.f.data(),
         m.strain_energy_density.data(),
         m.dissipated.data(),
         nullptr,
         &pairs,
         own,
         a_,
         b_,
         kappa_,
         theta_factor_,
         call.hold_bonds ? kNoFailure : s0_,
         alpha_,
         nullptr,
         1,
         analytic_m_};
  if (by_stress_ && !call.hold_bonds) {
    // criterion: stress reads the dilatations of the previous evaluation (m.dilatation, its
    // ghosts exchanged after that evaluation's first pass), copied before this pass overwrites
    // them; the scalar passes only.
    if (pass == 0) theta_prev_ = m.dilatation;
    g.theta_prev = theta_prev_.data();
    g.half_beta = 0.5 * stress_beta_;
    g.s0 = stress_s0_;
  }
  const bool mixed = pairs.mixed(own), scaled = g.S != nullptr, thermal = g.dT != nullptr;
#if defined(PERIDOT_SIMD_AVX512) || defined(PERIDOT_SIMD_AVX2)
  // The vector path (one block, no thermal load) gathers with signed 32-bit indices and hands
  // pass 1 each node's theta/m, 1/m and V as a row of rows_, written by pass 0.
  if (!mixed && !thermal &&
      m.num_local() <= static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max())) {
    if (pass == 0 && rows_.size() != 4 * m.num_local()) rows_.assign(4 * m.num_local(), 0.0);
    if (rows_.size() == 4 * m.num_local() && !g.theta_prev) g.rows = rows_.data();
  }
#endif
  if (rows_.size() == 4 * m.num_local()) {
    g.sig = rows_.data() + 3;
    g.sig_stride = 4;
  } else {
    if (pass == 0 && sigma_.size() != m.num_local()) sigma_.assign(m.num_local(), 0.0);
    g.sig = sigma_.data();
  }
  const int key = (mixed ? 4 : 0) + (scaled ? 2 : 0) + (thermal ? 1 : 0);
  switch (key) {
    case 0:
      run_pass<false, false, false>(g, blk.begin, blk.end, pass, energy);
      break;
    case 1:
      run_pass<false, false, true>(g, blk.begin, blk.end, pass, energy);
      break;
    case 2:
      run_pass<false, true, false>(g, blk.begin, blk.end, pass, energy);
      break;
    case 3:
      run_pass<false, true, true>(g, blk.begin, blk.end, pass, energy);
      break;
    case 4:
      run_pass<true, false, false>(g, blk.begin, blk.end, pass, energy);
      break;
    case 5:
      run_pass<true, false, true>(g, blk.begin, blk.end, pass, energy);
      break;
    case 6:
      run_pass<true, true, false>(g, blk.begin, blk.end, pass, energy);
      break;
    default:
      run_pass<true, true, true>(g, blk.begin, blk.end, pass, energy);
      break;
  }
}

}  // namespace peridot
