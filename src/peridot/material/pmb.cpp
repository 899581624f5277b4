#include "peridot/material/pmb.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>

namespace peridot {

PmbMaterial::PmbMaterial(const MaterialParams& p, double horizon)
    : density_(p.density), horizon_(horizon) {
  if (p.shear_modulus)
    throw InputError(p.loc,
                     "model 'pmb' takes no shear_modulus (its Poisson ratio is fixed at "
                     "1/4); give bulk_modulus or youngs_modulus");
  if (p.poissons_ratio && std::abs(*p.poissons_ratio - 0.25) > 1e-12)
    throw InputError(p.loc, fmt::format("model 'pmb' fixes poissons_ratio at 0.25 in 3D, got {}",
                                        *p.poissons_ratio));
  if (p.bulk_modulus && p.youngs_modulus)
    throw InputError(p.loc, "give either bulk_modulus or youngs_modulus for model 'pmb', not both");
  if (p.bulk_modulus)
    bulk_ = *p.bulk_modulus;
  else if (p.youngs_modulus)
    bulk_ = *p.youngs_modulus / (3.0 * (1.0 - 2.0 * 0.25));
  else
    throw InputError(p.loc, "model 'pmb' needs bulk_modulus or youngs_modulus");
  c_ = 18.0 * bulk_ / (std::numbers::pi * std::pow(horizon_, 4));
  switch (p.failure.kind) {
    case FailureParams::Kind::None:
      s0_ = kNoFailure;
      break;
    case FailureParams::Kind::CriticalStretch:
      s0_ = p.failure.value;
      break;
    case FailureParams::Kind::FractureEnergy:
      s0_ = std::sqrt(5.0 * p.failure.value / (9.0 * bulk_ * horizon_));
      break;
  }
}

void PmbMaterial::compute_forces(Model& m, const BlockInfo& blk, const BondPairs& pairs,
                                 bool energy) const {
  pmb_forces(m, blk.begin, blk.end, c_, s0_, pairs.num_blocks > 1 ? &pairs : nullptr, energy);
}

namespace {

template <bool Energy, bool Mixed>
void pmb_kernel(Model& m, std::size_t begin, std::size_t end, double c_own, double s0_own,
                const BondPairs* pairs) {
  const double* __restrict X = m.x.data();
  const double* __restrict U = m.u.data();
  const double* __restrict V = m.volume.data();
  const std::uint64_t* __restrict off = m.families.offset.data();
  const std::uint32_t* __restrict nb = m.families.neighbor.data();
  const std::uint16_t* __restrict blk = m.block.data();
  std::uint8_t* __restrict intact = m.intact.data();
  double* __restrict F = m.f.data();
  double* __restrict W = m.strain_energy_density.data();
  double* __restrict D = m.dissipated.data();

#pragma omp parallel for schedule(static)
  for (std::size_t i = begin; i < end; ++i) {
    const double xi = X[3 * i], yi = X[3 * i + 1], zi = X[3 * i + 2];
    const double ui = U[3 * i], vi = U[3 * i + 1], wi = U[3 * i + 2];
    double fx = 0, fy = 0, fz = 0, w = 0, lost = 0;
    const std::size_t bi = blk[i];
    for (std::uint64_t k = off[i]; k < off[i + 1]; ++k) {
      const std::uint32_t j = nb[k];
      const double dx = X[3 * j] - xi, dy = X[3 * j + 1] - yi, dz = X[3 * j + 2] - zi;
      const double ex = dx + (U[3 * j] - ui), ey = dy + (U[3 * j + 1] - vi),
                   ez = dz + (U[3 * j + 2] - wi);
      const double r0 = std::sqrt(dx * dx + dy * dy + dz * dz);
      const double r = std::sqrt(ex * ex + ey * ey + ez * ez);
      const double s = (r - r0) / r0;
      double c = c_own, s0 = s0_own;
      if constexpr (Mixed) {
        c = pairs->c_of(bi, blk[j]);
        s0 = pairs->s0_of(bi, blk[j]);
      }
      const bool was = intact[k] != 0;
      const bool ok = was && s <= s0;
      intact[k] = ok ? 1 : 0;
      const double t = ok ? c * s / r * V[j] : 0.0;
      fx += t * ex;
      fy += t * ey;
      fz += t * ez;
      // Bond energy per unit volume of i: (1/2) w V_j with micropotential w = c s^2 |xi| / 2.
      const double e = 0.25 * c * s * s * r0 * V[j];
      if constexpr (Energy) w += ok ? e : 0.0;
      lost += (was && !ok) ? e : 0.0;
    }
    F[3 * i] = fx;
    F[3 * i + 1] = fy;
    F[3 * i + 2] = fz;
    if constexpr (Energy) W[i] = w;
    D[i] += lost;
  }
}

}  // namespace

void pmb_forces(Model& m, std::size_t begin, std::size_t end, double c, double s0,
                const BondPairs* pairs, bool energy) {
  if (pairs) {
    if (energy)
      pmb_kernel<true, true>(m, begin, end, c, s0, pairs);
    else
      pmb_kernel<false, true>(m, begin, end, c, s0, pairs);
  } else {
    if (energy)
      pmb_kernel<true, false>(m, begin, end, c, s0, pairs);
    else
      pmb_kernel<false, false>(m, begin, end, c, s0, pairs);
  }
}

}  // namespace peridot
