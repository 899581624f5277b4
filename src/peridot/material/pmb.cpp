#include "peridot/material/pmb.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

#include "peridot/core/simd.hpp"
#include "peridot/material/pmb_kernels.hpp"
#include "peridot/material/pmb_law.hpp"

namespace peridot {

std::vector<ParamSpec> PmbMaterial::parameters() {
  using R = ParamSpec::Range;
  std::vector<ParamSpec> p = density_and_moduli_params();
  p.push_back(failure_param(
      {"stretch", "energy"},
      {with_default(number_param("alpha", "–", R::NonNegative,
                                 "Silling-Askari: s0_i = s0 - alpha s_min,i (LAMMPS peri/pmb)."),
                    0.0),
       flag_param("force_on_breaking_step", false,
                  "LAMMPS PERI's order: a failing bond still acts in the evaluation that breaks "
                  "it."),
       number_param("weibull_modulus", "–", R::Positive,
                    "Statistical strength: each node's s0 is Weibull with this modulus."),
       number_param("strength_seed", "–", R::NonNegative,
                    "The seed of the statistical strength (a whole number; 0 when absent).")}));
  p.push_back(influence_param());
  p.push_back(thermal_expansion_param());
  p.push_back(number_param("yield_stress", "Pa", R::Positive,
                           "Micro-plastic bonds: the uniaxial stress at which they flow."));
  p.push_back(number_param("damping_time", "s", R::Positive,
                           "Visco-micro-elastic bonds: f = c (s + τ ṡ) along the bond."));
  return p;
}

PmbMaterial::PmbMaterial(const MaterialParams& p, const MaterialContext& ctx)
    : density_(p.density),
      horizon_(ctx.horizon),
      alpha_(p.thermal_expansion),
      influence_(p.influence) {
  // Bond-based: Poisson's ratio is fixed, 1/4 in 3D and plane strain, 1/3 in plane stress.
  const double nu = ctx.dimension == 2 && !ctx.plane_strain ? 1.0 / 3.0 : 0.25;
  if (p.shear_modulus)
    p.values.fail("shear_modulus", fmt::format("model 'pmb' takes no shear_modulus (its Poisson "
                                               "ratio is fixed at {:.4g}); give bulk_modulus or "
                                               "youngs_modulus",
                                               nu));
  if (p.poissons_ratio && std::abs(*p.poissons_ratio - nu) > 1e-12)
    p.values.fail("poissons_ratio", fmt::format("model 'pmb' fixes poissons_ratio at {:.4g} here, "
                                                "got {}",
                                                nu, *p.poissons_ratio));
  if (p.bulk_modulus && p.youngs_modulus)
    throw InputError(p.loc, "give either bulk_modulus or youngs_modulus for model 'pmb', not both");
  double E = 0;
  if (p.youngs_modulus)
    E = *p.youngs_modulus;
  else if (p.bulk_modulus)
    E = 3.0 * *p.bulk_modulus * (1.0 - 2.0 * nu);
  else
    throw InputError(p.loc, "model 'pmb' needs bulk_modulus or youngs_modulus");
  bulk_ = E / (3.0 * (1.0 - 2.0 * nu));
  const double G = E / (2.0 * (1.0 + nu));
  c_ = pmb_micromodulus(plane_bulk_modulus(bulk_, G, ctx), influence_, ctx);
  s0_ = critical_stretch_of(p.failure, c_, influence_, ctx);
  if (p.failure.energy_criterion) wc_ = critical_bond_energy(p.failure.value, ctx);
  sa_alpha_ = p.failure.alpha;
  force_on_break_ = p.failure.force_on_breaking_step;
  if (p.values.has("failure")) {
    const ParamValues& f = p.values.table("failure");
    if (const auto k = f.optional_number("weibull_modulus")) {
      if (p.failure.energy_criterion)
        f.fail("weibull_modulus",
               "the statistical strength scales the critical stretch: it takes the stretch "
               "criterion, not criterion: energy");
      weibull_ = *k;
    }
    const double seed = f.optional_number("strength_seed").value_or(0.0);
    if (seed != std::floor(seed) || seed > 9007199254740992.0)
      f.fail("strength_seed", fmt::format("expected a whole number from 0 to 2^53, got {}", seed));
    if (f.has("strength_seed") && weibull_ <= 0)
      f.fail("strength_seed", "strength_seed seeds the statistical strength: give weibull_modulus");
    strength_seed_ = static_cast<std::uint64_t>(seed);
  }

  // EMU's inelastic bonds (pmb_inelastic.cpp).
  const auto sigma_y = p.values.optional_number("yield_stress");
  const auto tau = p.values.optional_number("damping_time");
  for (const char* key : {"yield_stress", "damping_time"}) {
    if (!p.values.has(key)) continue;
    if (p.failure.energy_criterion || p.failure.alpha > 0 || p.failure.force_on_breaking_step)
      p.values.fail(key, fmt::format("{} takes the stretch criterion with a fixed critical "
                                     "stretch (weibull_modulus may scatter it): leave out "
                                     "criterion: energy, alpha and force_on_breaking_step",
                                     key));
  }
  if (sigma_y) {
    s_yield_ = micro_plastic_yield_stretch(*sigma_y, plane_bulk_modulus(bulk_, G, ctx), ctx);
    // With G0: the stretch at which the work to break every bond across a plane, each bond
    // elastic to s_Y and then flowing at c s_Y, is G0 (the elastic s0 when s_Y >= it).
    if (p.failure.kind == FailureParams::Kind::FractureEnergy && s_yield_ < s0_)
      s0_ = 0.5 * (s0_ * s0_ + s_yield_ * s_yield_) / s_yield_;
  }
  if (tau) damping_time_ = *tau;
}

double micro_plastic_yield_stretch(double sigma_y, double kappa, const MaterialContext& ctx) {
  // Fully yielded bonds (every bond at +-s_Y) under uniaxial stress: the bonds within a cone
  // about the axis stretch, the others shorten, the cone's half-angle such that the lateral
  // stress vanishes. 3D: cos^3 - 3 cos + 1 = 0 (cos = 2 cos(4 pi/9)), sigma = 3 K s_Y (1 - 2
  // cos^3); 2D: th - sin th cos th = pi/4, sigma = 2 k2 s_Y (8 th/pi - 2). (Isotropic stretch
  // of yielded bonds gives the mean stress 3 K s_Y, 2 k2 s_Y.)
  double factor = 0;
  if (ctx.dimension == 3) {
    const double c0 = 2.0 * std::cos(4.0 * std::numbers::pi / 9.0);
    factor = 3.0 * (1.0 - 2.0 * c0 * c0 * c0);
  } else {
    double th = 1.15;
    for (int it = 0; it < 50; ++it)
      th -= (th - std::sin(th) * std::cos(th) - std::numbers::pi / 4) / (1.0 - std::cos(2.0 * th));
    factor = 2.0 * (8.0 * th / std::numbers::pi - 2.0);
  }
  return sigma_y / (factor * kappa);
}

std::vector<StateField> PmbMaterial::state_fields() const {
  using K = StateField::Kind;
  std::vector<StateField> out;
  if (std::isfinite(s_yield_)) {
    out.push_back(
        bond_state("plastic_stretch", "–", "micro-plastic bonds: the bond's plastic stretch s_p"));
    StateField w = node_state("plastic_work", K::History, "J/m^3",
                              "plastic work per unit volume (counted in dissipated_energy)");
    w.dissipation = true;
    out.push_back(w);
  }
  if (damping_time_ > 0) {
    out.push_back(bond_state("stretch_previous", "–",
                             "visco-micro-elastic bonds: the bond's stretch at the last step"));
    StateField w = node_state("viscous_dissipation", K::History, "J/m^3",
                              "energy per unit volume dissipated by the dashpots (counted in "
                              "dissipated_energy)");
    w.dissipation = true;
    out.push_back(w);
  }
  return out;
}

void PmbMaterial::bind(MaterialState& state, std::size_t block) {
  if (std::isfinite(s_yield_)) {
    plastic_ = &state.at("plastic_stretch", block);
    plastic_work_ = &state.at("plastic_work", block);
  }
  if (damping_time_ > 0) {
    stretch_prev_ = &state.at("stretch_previous", block);
    viscous_work_ = &state.at("viscous_dissipation", block);
  }
}

double PmbMaterial::stable_time_step(double elastic_bound) const {
  // Velocity Verlet with a damping force from the half-step velocity: dt <= (2/w)(sqrt(1 + z^2)
  // - z), z = tau w/2 the damping ratio of the highest mode, w = 2/dt_elastic.
  if (damping_time_ <= 0) return elastic_bound;
  const double z = damping_time_ / elastic_bound;
  return elastic_bound * (std::sqrt(1.0 + z * z) - z);
}

void PmbMaterial::compute_forces(Model& m, const BlockInfo& blk, const BondPairs& pairs,
                                 const ForceCall& call, int pass) const {
  const bool energy = call.energy;
  if (pass != 0) return;
  // A block with no bond to another block computes as a one-block model (BondPairs::isolated).
  const auto own = static_cast<std::size_t>(&blk - m.blocks.data());
  const BondPairs* mixed = pairs.mixed(own) ? &pairs : nullptr;
  // Quasi-static equilibrium iterations hold every bond (no failure law).
  const double s0 = call.hold_bonds ? kNoFailure : s0_;
  if (plastic_ || stretch_prev_) {
    InelasticBonds in;
    in.s_yield = s_yield_;
    in.tau = damping_time_;
    in.plastic = plastic_;
    in.plastic_work = plastic_work_;
    in.stretch_prev = stretch_prev_;
    in.viscous_work = viscous_work_;
    if (weibull_ > 0 && !call.hold_bonds) {
      // The statistical strength, each node's s0 w_n, in size_per_node's layout.
      size_per_node(m, blk);
      in.strength = strength_.data();
      in.strength_base = m.halo && !m.halo->empty() ? 0 : blk.begin;
    }
    pmb_forces_inelastic(m, blk.begin, blk.end, c_, s0, alpha_, mixed, energy, in);
    return;
  }
  const double wc = call.hold_bonds ? 0.0 : wc_;
  if (per_node_s0() && !call.hold_bonds) {
    // Silling-Askari: s0 per node from the previous evaluation (s00 before the first). A
    // distributed run keeps it for every local node, so that the ghosts' come by the exchange.
    const bool ghosts = m.halo && !m.halo->empty();
    const std::size_t size = ghosts ? m.num_local() : blk.size();
    const std::size_t base = ghosts ? 0 : blk.begin;
    size_per_node(m, blk);
    if (ghosts) m.halo->exchange(sa_prev_, 1);
    const SillingAskari sa{s0_,
                           sa_alpha_,
                           base,
                           sa_prev_.data(),
                           sa_next_.data(),
                           force_on_break_,
                           size,
                           strength_.empty() ? nullptr : strength_.data()};
    pmb_forces_general(m, blk.begin, blk.end, c_, s0, alpha_, mixed, energy,
                       {wc, influence_, horizon_}, &sa, &rows_);
    sa_prev_.swap(sa_next_);
  } else if (!m.bond_scale.empty() || !m.temperature_change.empty() || wc_ > 0)
    pmb_forces_general(m, blk.begin, blk.end, c_, s0, alpha_, mixed, energy,
                       {wc, influence_, horizon_}, nullptr, &rows_);
  else
    pmb_forces(m, blk.begin, blk.end, c_, s0, mixed, energy, &rows_);
}

void PmbMaterial::size_per_node(const Model& m, const BlockInfo& blk) const {
  // The layout compute_forces uses: the block's nodes, or every local node in a distributed
  // run (so that the ghosts' values come by the exchange).
  const bool ghosts = m.halo && !m.halo->empty();
  const std::size_t size = ghosts ? m.num_local() : blk.size();
  const std::size_t base = ghosts ? 0 : blk.begin;
  if (weibull_ > 0 && strength_.size() != size) {
    strength_.resize(size);
    for (std::size_t k = 0; k < size; ++k) {
      const std::size_t i = base + k;
      const std::uint64_t serial = m.global_index.empty() ? i : m.global_index[i];
      strength_[k] = s0_ * weibull_strength(strength_seed_, serial, weibull_);
    }
  }
  if (sa_prev_.size() != size) {
    if (strength_.empty()) {
      sa_prev_.assign(size, s0_);
    } else {
      sa_prev_ = strength_;
    }
    sa_next_ = sa_prev_;
  }
}

std::vector<Material::KeptValues> PmbMaterial::kept_values(const Model& m, const BlockInfo& blk) {
  if (!per_node_s0()) return {};
  size_per_node(m, blk);
  const bool ghosts = m.halo && !m.halo->empty();
  return {{"silling_askari_s0", &sa_prev_, ghosts ? 0 : blk.begin}};
}

double weibull_strength(std::uint64_t seed, std::uint64_t node, double k) {
  // splitmix64 of the pair: two rounds, so that neighbouring seeds and nodes decorrelate.
  auto mix = [](std::uint64_t z) {
    z += 0x9e3779b97f4a7c15ULL;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  };
  const std::uint64_t h = mix(mix(seed) ^ node);
  const double u = (static_cast<double>(h >> 11) + 0.5) * 0x1.0p-53;  // in (0, 1)
  const double scale = std::pow(2.0, 1.0 / k) / std::tgamma(1.0 + 1.0 / k);
  return scale * std::pow(-std::log(u), 1.0 / k);
}

namespace {

// The arithmetic of one directed bond i->j, spelled out: this file is compiled with
// -ffp-contract=off (src/CMakeLists.txt), so the compiler fuses nothing on its own and the
// vector and scalar paths below give bitwise the same numbers. Where FMA is fast (FP_FAST_FMA),
// fma(a, b, c) is one rounding; without it a*b + c, so builds without FMA hardware round
// differently, but each build is still deterministic and symmetric.
//   xi = X_j - X_i;  e = xi + (U_j - U_i)          (e at j is exactly -e at i)
//   |xi| = sqrt(fma(xi_z, xi_z, fma(xi_x, xi_x, xi_y xi_y))), |y| likewise from e
//   s = (|y| - |xi|) / |xi|;  intact iff it was intact and s <= s0
//   t = ((c s) / |y|) V_j;  f_i = fma(t, e, f_i) over the family in order (0 for broken bonds)
//   energy: W_i = fma(((c/4 s) s) |xi|, V_j, W_i) over intact bonds in order
//   a bond that breaks adds (((((c/4) s) s) |xi|) V_j) s(n)/s(n+1) to D_i, in family order
//   (previous_stretch_ratio below)
// Both ends of a bond compute the same s from the same operands, so i->j breaks iff j->i does.
// The force, energy and bond-state operations are those GCC 12 emitted for the earlier
// single-loop kernel at -O3 -march=native (same bits; tests/unit/material/test_pmb.cpp checks both
// paths against this recipe).
using simd::madd;

using pmb_detail::KernelArgs;
using pmb_detail::LaneBuffer;
using pmb_detail::previous_stretch_ratio;

KernelArgs kernel_args(Model& m, double c, double s0, const BondPairs* pairs) {
  return {m.x.data(),
          m.u.data(),
          m.volume.data(),
          m.families.offset.data(),
          m.families.neighbor.data(),
          m.block.data(),
          m.intact.data(),
          m.f.data(),
          m.strain_energy_density.data(),
          m.dissipated.data(),
          m.v.data(),
          m.step_dt,
          c,
          s0,
          pairs};
}

// Portable path: one node at a time, in family order.
template <bool Energy, bool Mixed>
void pmb_scalar(const KernelArgs& a, std::size_t begin, std::size_t end) {
  const double* __restrict X = a.X;
  const double* __restrict U = a.U;
  const double* __restrict V = a.V;
#pragma omp parallel for schedule(static)
  for (std::size_t i = begin; i < end; ++i) {
    const double xi = X[3 * i], yi = X[3 * i + 1], zi = X[3 * i + 2];
    const double ui = U[3 * i], vi = U[3 * i + 1], wi = U[3 * i + 2];
    double fx = 0, fy = 0, fz = 0, w = 0, lost = 0;
    const std::size_t bi = a.blk[i];
    for (std::uint64_t k = a.off[i]; k < a.off[i + 1]; ++k) {
      if (!a.intact[k]) continue;  // a broken bond adds exactly nothing
      const std::size_t j = a.nb[k];
      const double dx = X[3 * j] - xi, dy = X[3 * j + 1] - yi, dz = X[3 * j + 2] - zi;
      const double ex = dx + (U[3 * j] - ui), ey = dy + (U[3 * j + 1] - vi),
                   ez = dz + (U[3 * j + 2] - wi);
      const double r0 = std::sqrt(madd(dz, dz, madd(dx, dx, dy * dy)));
      const double r = std::sqrt(madd(ez, ez, madd(ex, ex, ey * ey)));
      const double s = pmb_law::stretch(r, r0);
      double c = a.c, s0 = a.s0;
      if constexpr (Mixed) {
        c = a.pairs->c_of(bi, a.blk[j]);
        s0 = a.pairs->s0_of(bi, a.blk[j]);
      }
      const double q = pmb_law::energy(c, s, r0);
      if (!(s <= s0) && a.intact[k] != kBondNoFail) {
        a.intact[k] = 0;
        lost += q * V[j] * previous_stretch_ratio(a, i, j, ex, ey, ez, r, r0);
        continue;
      }
      const double t = pmb_law::force(c, s, r, V[j]);
      fx = madd(t, ex, fx);
      fy = madd(t, ey, fy);
      fz = madd(t, ez, fz);
      if constexpr (Energy) w = madd(q, V[j], w);
    }
    a.F[3 * i] = fx;
    a.F[3 * i + 1] = fy;
    a.F[3 * i + 2] = fz;
    if constexpr (Energy) a.W[i] = w;
    a.D[i] += lost;
  }
}

#ifdef PERIDOT_SIMD_AVX512
// GCC 12 flags the _mm512_undefined_pd() inside some intrinsics as maybe-uninitialized.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

using simd::load_columns4;

// Nodes are taken kGroup at a time. Pass 1, per node: 8 bonds per step in AVX-512 lanes
// (stretch, failure, force scalar t), writing t and e (and the energy terms) per bond to a
// buffer; the state update touches m.intact only where a bond breaks. Pass 2: the in-order
// sums of the kGroup nodes interleaved, so that the additions of one node (a chain of
// dependent fmas, latency bound) overlap those of the others.
constexpr int kGroup = 4;

// XV, US: the PmbRows (pack_pmb_rows), the neighbours' (x, y, z, V) and (u, v, w, -) rows.
template <bool Energy, bool Mixed>
void pmb_avx512(const KernelArgs& a, const double* __restrict XV, const double* __restrict US,
                std::size_t begin, std::size_t end) {
  const std::size_t stride = LaneBuffer<8>::stride(a.off, begin, end);  // doubles per array
  constexpr int kArrays = Energy ? 6 : 4;  // t, ex, ey, ez [, q masked, V_j]
  const std::size_t groups = (end - begin + kGroup - 1) / kGroup;
  const __m512d c_all = _mm512_set1_pd(a.c), s0_all = _mm512_set1_pd(a.s0);
  const double* __restrict X = a.X;
  const double* __restrict U = a.U;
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
        if constexpr (Mixed) {
          crow = a.pairs->c.data() + a.blk[i] * a.pairs->num_blocks;
          s0row = a.pairs->s0.data() + a.blk[i] * a.pairs->num_blocks;
        }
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
          __m512d xj, yj, zj, Vj, uj, vj, wj, unused;
          load_columns4(XV, jj, xj, yj, zj, Vj);
          load_columns4(US, jj, uj, vj, wj, unused);
          __m512d c = c_all, s0 = s0_all;
          if constexpr (Mixed) {
            alignas(32) std::int32_t bj[8];
            for (int b = 0; b < 8; ++b) bj[b] = a.blk[jj[b]];
            const __m256i bv = _mm256_load_si256(reinterpret_cast<const __m256i*>(bj));
            c = _mm512_i32gather_pd(bv, crow, 8);
            s0 = _mm512_i32gather_pd(bv, s0row, 8);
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
          const __m512d s = pmb_law::stretch<simd::Vec8>(r, r0);
          const __m128i state = _mm_maskz_loadu_epi8(lanes, a.intact + k);
          const __mmask8 was = static_cast<__mmask8>(_mm_test_epi8_mask(state, state));
          const __mmask8 keep = static_cast<__mmask8>(
              _mm_mask_cmpeq_epi8_mask(lanes, state, _mm_set1_epi8(kBondNoFail)));
          const __mmask8 ok = was & (_mm512_cmp_pd_mask(s, s0, _CMP_LE_OQ) | keep);
          const __mmask8 breaks = was & ~ok;
          _mm512_store_pd(tb + q, _mm512_maskz_mov_pd(ok, pmb_law::force<simd::Vec8>(c, s, r, Vj)));
          _mm512_store_pd(xb + q, ex);
          _mm512_store_pd(yb + q, ey);
          _mm512_store_pd(zb + q, ez);
          if (Energy || breaks) {
            const __m512d qv = pmb_law::energy<simd::Vec8>(c, s, r0);
            if constexpr (Energy) {
              _mm512_store_pd(zb + stride + q, _mm512_maskz_mov_pd(ok, qv));
              _mm512_store_pd(zb + 2 * stride + q, Vj);
            }
            if (breaks) {
              alignas(64) double e[8], rr[8], rr0[8];
              _mm512_store_pd(e, _mm512_mul_pd(qv, Vj));
              _mm512_store_pd(rr, r);
              _mm512_store_pd(rr0, r0);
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
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif
#endif

template <bool Energy, bool Mixed>
void pmb_kernel(Model& m, std::size_t begin, std::size_t end, double c, double s0,
                const BondPairs* pairs, [[maybe_unused]] PmbRows* scratch) {
  const KernelArgs a = kernel_args(m, c, s0, pairs);
#ifdef PERIDOT_SIMD_AVX512
  PmbRows own;
  PmbRows& xvus = scratch ? *scratch : own;
  pack_pmb_rows(m, nullptr, xvus);
  const double* rows = xvus.data();
  pmb_avx512<Energy, Mixed>(a, rows, rows + 4 * m.num_local(), begin, end);
#elif defined(PERIDOT_SIMD_AVX2)
  PmbRows own;
  PmbRows& xvus = scratch ? *scratch : own;
  pack_pmb_rows(m, nullptr, xvus);
  const double* rows = xvus.data();
  pmb_detail::pmb_avx2(a, rows, rows + 4 * m.num_local(), begin, end, Energy);
#else
  pmb_scalar<Energy, Mixed>(a, begin, end);
#endif
}

}  // namespace

void pmb_forces(Model& m, std::size_t begin, std::size_t end, double c, double s0,
                const BondPairs* pairs, bool energy, PmbRows* rows) {
  if (pairs) {
    if (energy)
      pmb_kernel<true, true>(m, begin, end, c, s0, pairs, rows);
    else
      pmb_kernel<false, true>(m, begin, end, c, s0, pairs, rows);
  } else {
    if (energy)
      pmb_kernel<true, false>(m, begin, end, c, s0, pairs, rows);
    else
      pmb_kernel<false, false>(m, begin, end, c, s0, pairs, rows);
  }
}

}  // namespace peridot
