// The PMB kernel with every option: per-bond weights (influence function, partial volumes,
// surface correction) and thermal strain. The plain kernel in pmb.cpp serves the default case
// (constant influence, no correction, no thermal load) at full speed.
#include <algorithm>
#include <cmath>
#include <limits>

#include "peridot/material/pmb.hpp"

namespace peridot {

void pmb_forces_general(Model& m, std::size_t begin, std::size_t end, double c_own, double s0_own,
                        double alpha_own, const BondPairs* pairs, bool energy,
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
      const double r0 = std::sqrt(dx * dx + dy * dy + dz * dz);
      const double r = std::sqrt(ex * ex + ey * ey + ez * ez);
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
      const double s = ((r - r0) - strain0 * r0) / r0;
      const double cw = S ? c * S[k] : c;
      const double q = 0.25 * cw * s * s * r0 * V[j];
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
        // Energy that leaves with the bond, consistent with velocity Verlet's trapezoidal work:
        // 1/4 c s(n) s(n+1) |xi| V_j, where s(n) comes from u(n) = u(n+1) - dt v(n+1/2).
        const double de = step_dt *
                          ((Vel[3 * j] - Vel[3 * i]) * ex + (Vel[3 * j + 1] - Vel[3 * i + 1]) * ey +
                           (Vel[3 * j + 2] - Vel[3 * i + 2]) * ez) /
                          r;
        lost += q * (s - de / r0) / s;
        if (!sa || !sa->force_on_breaking_step) continue;
      }
      const double t = cw * s / r * V[j];
      fx += t * ex;
      fy += t * ey;
      fz += t * ez;
      if (energy && intact[k]) w += q;
    }
    F[3 * i] = fx;
    F[3 * i + 1] = fy;
    F[3 * i + 2] = fz;
    if (energy) W[i] = w;
    D[i] += lost;
    if (sa)
      sa->s0_next[i - sa->base] =
          any ? sa->s00 - sa->alpha * smin : std::numeric_limits<double>::infinity();
  }
}

}  // namespace peridot
