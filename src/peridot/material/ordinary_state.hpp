#pragma once
// What the ordinary state-based models share: the bond geometry (LPS too), and for the models
// beyond LPS (elastic_plastic, viscoelastic) their elastic constants, the dilatation pass with
// bond failure, and the rule for bonds to other blocks.
// Notation as in shared/REFERENCE.md: zeta = |xi|, e = |y| - zeta (less alpha dT zeta), theta
// the dilatation, m the weighted volume over the block's own bonds (constant influence; the
// bond weight w of Model::bond_scale, partial volumes, multiplies the neighbour's volume),
//   3D: theta = (3/m) sum w zeta e V,  e^d = e - theta zeta/3,  t = (3K theta/m) zeta + t^d
//   2D: theta = (2/m) sum w zeta e V,  e^d = e - theta zeta/2,  t = (2 k2 theta/m) zeta + t^d
// with t^d the model's deviatoric force state (alpha e^d for the elastic solid, alpha = 15G/m in
// 3D, 8G/m in 2D). The bond force density is (t_i<xi> + t_j<-xi>) y/|y| w V_j.
//
// Each node sums its own family and writes only its own entries. A model whose deviatoric state
// is history-dependent keeps, at each end i of a bond, its own state of the bond and a mirror
// of the other end's, which it advances with the other end's per-node values (exchanged to the
// ghosts) by the same operations, so that both copies hold the same bits: no bond is looked up
// from its other end, and the answers do not depend on the number of threads or ranks.
//
// Files that include this header are compiled with -ffp-contract=off (src/CMakeLists.txt), so
// that the same expression gives the same bits wherever it is written.
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "peridot/core/simd.hpp"
#include "peridot/material/material.hpp"

namespace peridot::ordinary {

struct Bond {
  double ex, ey, ez, r0, r, e;  // deformed bond, lengths, extension (thermal part removed)
};

// Bond i -> j. Both ends compute the same r0, r and e from the negated vectors.
inline Bond bond(const double* X, const double* U, std::size_t i, std::size_t j, double strain0) {
  Bond b;
  const double dx = X[3 * j] - X[3 * i], dy = X[3 * j + 1] - X[3 * i + 1],
               dz = X[3 * j + 2] - X[3 * i + 2];
  b.ex = dx + (U[3 * j] - U[3 * i]);
  b.ey = dy + (U[3 * j + 1] - U[3 * i + 1]);
  b.ez = dz + (U[3 * j + 2] - U[3 * i + 2]);
  b.r0 = std::sqrt(simd::madd(dz, dz, simd::madd(dx, dx, dy * dy)));
  b.r = std::sqrt(simd::madd(b.ez, b.ez, simd::madd(b.ex, b.ex, b.ey * b.ey)));
  b.e = (b.r - b.r0) - strain0 * b.r0;
  return b;
}

// Bond (i, j)'s extension increment over the step, de = dt (v_j - v_i) . y/|y| with v the
// mid-step velocity during the force evaluation (dt = 0 at the first): the breaking-bond charge's
// half-kick share (LPS, viscoelastic, elastic_plastic).
inline double extension_increment(const double* Vel, double step_dt, std::size_t i, std::size_t j,
                                  const Bond& b) {
  return step_dt *
         ((Vel[3 * j] - Vel[3 * i]) * b.ex + (Vel[3 * j + 1] - Vel[3 * i + 1]) * b.ey +
          (Vel[3 * j + 2] - Vel[3 * i + 2]) * b.ez) /
         b.r;
}

// The elastic constants of an ordinary state-based model with constant influence: K, G, the
// bulk-like modulus (3D K, 2D k2), alpha m (15G in 3D, 8G in 2D), the PMB micromodulus of the
// bulk-like modulus (the time step, bonds to other blocks) and the critical stretch of the
// failure law (G0 through that micromodulus).
struct Elastic {
  double K, G, kappa, dev, c, s0;
};
inline Elastic elastic_constants(const MaterialParams& p, const MaterialContext& ctx) {
  const IsotropicModuli mod = isotropic_moduli(p);
  Elastic e;
  e.K = mod.K;
  e.G = mod.G;
  e.kappa = plane_bulk_modulus(e.K, e.G, ctx);
  e.dev = ctx.dimension == 3 ? 15.0 * e.G : 8.0 * e.G;
  e.c = pmb_micromodulus(e.kappa, Influence::Constant, ctx);
  e.s0 = critical_stretch_of(p.failure, e.c, Influence::Constant, ctx);
  return e;
}

// The pointers and constants of one block's evaluation.
struct Block {
  const double *X, *U, *V, *dT, *inv_m;
  const std::uint64_t* off;
  const std::uint32_t* nb;
  const std::uint16_t* bk;
  std::uint8_t* intact;
  const float* S;  // bond weights (null: all 1)
  double* theta;
  double *F, *W, *D;
  const BondPairs* pairs;
  std::size_t own, begin, end;
  double s0;             // the block's critical stretch (+infinity while bonds are held)
  double alpha;          // thermal expansion (1/K)
  double theta_factor;   // 3 (3D) or 2 (2D)
  double kappa;          // bulk-like modulus: K (3D), k2 (2D)
  double pressure_coef;  // 3K (3D), 2 k2 (2D): t = pressure_coef theta/m zeta + t^d
  // Per-bond extensions that the dilatation leaves out (entry k - offset_begin; null: none):
  // elastic_plastic's plastic extensions, so that theta is the elastic dilatation.
  const double* offset = nullptr;
  std::size_t offset_begin = 0;

  double weight(std::uint64_t k) const { return S ? static_cast<double>(S[k]) : 1.0; }
  bool same(std::size_t j) const { return bk[j] == own; }
  // Thermal strain of bond i-j: the mean expansion coefficient of the two blocks times the mean
  // temperature change (0 without thermal load).
  double strain0(std::size_t i, std::size_t j) const {
    if (!dT) return 0.0;
    return 0.5 * (alpha + pairs->alpha[bk[j]]) * (0.5 * (dT[i] + dT[j]));
  }
  Bond at(std::size_t i, std::size_t j) const { return bond(X, U, i, j, strain0(i, j)); }
  double s0_to(std::size_t j) const { return same(j) ? s0 : pairs->s0_of(own, bk[j]); }
  // The extension bond k adds to the dilatation.
  double dilating(std::uint64_t k, const Bond& b) const {
    return offset ? b.e - offset[k - offset_begin] : b.e;
  }
};

// s0: the block's critical stretch in this evaluation (+infinity while bonds are held).
inline Block block_of(Model& m, const BlockInfo& blk, const BondPairs& pairs, double s0,
                      double alpha, double kappa, double pressure_coef) {
  Block g{};
  g.X = m.x.data();
  g.U = m.u.data();
  g.V = m.volume.data();
  g.dT = m.temperature_change.empty() ? nullptr : m.temperature_change.data();
  g.inv_m = m.inverse_weighted_volume.data();
  g.off = m.families.offset.data();
  g.nb = m.families.neighbor.data();
  g.bk = m.block.data();
  g.intact = m.intact.data();
  g.S = m.bond_scale.empty() ? nullptr : m.bond_scale.data();
  g.theta = m.dilatation.data();
  g.F = m.f.data();
  g.W = m.strain_energy_density.data();
  g.D = m.dissipated.data();
  g.pairs = &pairs;
  g.own = static_cast<std::size_t>(&blk - m.blocks.data());
  g.begin = blk.begin;
  g.end = blk.end;
  g.s0 = s0;
  g.alpha = alpha;
  g.theta_factor = m.dimension == 3 ? 3.0 : 2.0;
  g.kappa = kappa;
  g.pressure_coef = pressure_coef;
  return g;
}

// Energy density of a bond to another block (a PMB bond of the pair's micromodulus), node i's
// share: 1/4 c w s^2 |xi| V_j; its force density along y/|y| is c w s V_j.
inline double spring_force(const Block& g, std::size_t j, double w, const Bond& b) {
  return g.pairs->c_of(g.own, g.bk[j]) * w * (b.e / b.r0);
}

// The work the change of node i's force states does over the step's extension increments: the
// half-kick share of a breaking bond's charge (viscoelastic, elastic_plastic). Over i's intact
// bonds, (t_old - t_new) de V_j for its own block's bonds, with force(k, b, w) giving {t_old,
// t_new} (t_new 0 for a failing bond), and 1/2 the spring force times de V_j for a failing bond
// to another block; visit(k, b, w, de) sees each own-block bond after its term.
template <class Force, class Visit>
double force_change_work(const Block& g, std::size_t i, const double* Vel, double step_dt,
                         Force&& force, Visit&& visit) {
  double work = 0;
  for (std::uint64_t k = g.off[i]; k < g.off[i + 1]; ++k) {
    if (!g.intact[k]) continue;
    const std::size_t j = g.nb[k];
    const Bond b = g.at(i, j);
    const double w = g.weight(k);
    const double de = extension_increment(Vel, step_dt, i, j, b);
    if (!g.same(j)) {
      if (g.intact[k] == 2) work += 0.5 * spring_force(g, j, w, b) * de * g.V[j];
      continue;
    }
    const auto [t_old, t_new] = force(k, b, w);
    work += (t_old - t_new) * de * g.V[j];
    visit(k, b, w, de);
  }
  return work;
}
inline double spring_energy(const Block& g, std::size_t j, double w, const Bond& b) {
  const double s = b.e / b.r0;
  return 0.25 * g.pairs->c_of(g.own, g.bk[j]) * w * s * s * b.r0 * g.V[j];
}

// The node's stress from its bond forces, sigma = 1/2 sum_j f_ij (x) xi_ij V_j (f_ij the bond's
// force density (t_i + t_j) y/|y| w), symmetrised: for a homogeneous deformation away from
// surfaces, the Cauchy stress. Accumulated per bond into 6 sums (xx, yy, zz, xy, yz, xz, VTK's
// order) from h = (t_i + t_j) w V_j / |y| (the factor of y in the force).
inline void add_stress(double* sig, double h, const Bond& b, const double* X, std::size_t i,
                       std::size_t j) {
  const double dx = X[3 * j] - X[3 * i], dy = X[3 * j + 1] - X[3 * i + 1],
               dz = X[3 * j + 2] - X[3 * i + 2];
  const double q = 0.5 * h;
  sig[0] += q * b.ex * dx;
  sig[1] += q * b.ey * dy;
  sig[2] += q * b.ez * dz;
  sig[3] += 0.5 * q * (b.ex * dy + b.ey * dx);
  sig[4] += 0.5 * q * (b.ey * dz + b.ez * dy);
  sig[5] += 0.5 * q * (b.ex * dz + b.ez * dx);
}

// Pass 0: the dilatation of every node of the block over its intact bonds within the block,
// after breaking the bonds whose stretch exceeds their critical stretch (kBondNoFail bonds never
// break). Where node i has bonds that fail, they are first marked 2 and lost(i) is called: it
// returns the energy density that leaves node i with them (its energy with the bonds marked 2
// less its energy without them, at this configuration); then they are broken. Then, with theta_i
// written, after(i, whole) (whole: no bond of the family broken, now or before).
struct NoAfter {
  void operator()(std::size_t, bool) const {}
};
template <class Lost, class After = NoAfter>
void dilatation_pass(const Block& g, Lost&& lost, After&& after = After{}) {
#pragma omp parallel for schedule(static)
  for (std::size_t i = g.begin; i < g.end; ++i) {
    double sum = 0;
    bool any_break = false, any_broken = false;
    for (std::uint64_t k = g.off[i]; k < g.off[i + 1]; ++k) {
      if (!g.intact[k]) {
        any_broken = true;
        continue;
      }
      const std::size_t j = g.nb[k];
      const Bond b = g.at(i, j);
      if (!(b.e <= g.s0_to(j) * b.r0) && g.intact[k] != kBondNoFail) {
        any_break = true;
        continue;
      }
      if (g.same(j)) sum += g.weight(k) * b.r0 * g.dilating(k, b) * g.V[j];
    }
    if (any_break) {
      for (std::uint64_t k = g.off[i]; k < g.off[i + 1]; ++k) {
        if (!g.intact[k] || g.intact[k] == kBondNoFail) continue;
        const std::size_t j = g.nb[k];
        const Bond b = g.at(i, j);
        if (!(b.e <= g.s0_to(j) * b.r0)) g.intact[k] = 2;
      }
      g.D[i] += lost(i);
      for (std::uint64_t k = g.off[i]; k < g.off[i + 1]; ++k)
        if (g.intact[k] == 2) g.intact[k] = kBondBroken;
    }
    g.theta[i] = g.theta_factor * sum * g.inv_m[i];
    after(i, !(any_break || any_broken));
  }
}

// The dilatation of node i with the bonds marked 2 counted (with = true) or not.
inline double dilatation_with(const Block& g, std::size_t i, bool with) {
  double sum = 0;
  for (std::uint64_t k = g.off[i]; k < g.off[i + 1]; ++k) {
    if (!g.intact[k] || (!with && g.intact[k] == 2)) continue;
    const std::size_t j = g.nb[k];
    if (!g.same(j)) continue;
    const Bond b = g.at(i, j);
    sum += g.weight(k) * b.r0 * g.dilating(k, b) * g.V[j];
  }
  return g.theta_factor * sum * g.inv_m[i];
}

}  // namespace peridot::ordinary
