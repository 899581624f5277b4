#include "peridot/material/elastic_plastic.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <type_traits>
#include <utility>
#include <vector>

#include "peridot/material/ordinary_state.hpp"

namespace peridot {

std::vector<ParamSpec> ElasticPlasticMaterial::parameters() {
  using R = ParamSpec::Range;
  std::vector<ParamSpec> p = density_and_moduli_params();
  p.push_back(required(number_param("yield_stress", "Pa", R::Positive,
                                    "The uniaxial yield stress Y (initial, with hardening).")));
  p.push_back(with_default(number_param("hardening_modulus", "Pa", R::NonNegative,
                                        "H: linear isotropic hardening, Y = Y0 + H ε_p."),
                           0.0));
  p.push_back(failure_param({"stretch"}));
  p.push_back(thermal_expansion_param());
  // The lattice sum only: the analytic m needs the surface term at every node, which LPS's force
  // states have and this model's have not.
  p.push_back(weighted_volume_param(false));
  return p;
}

ElasticPlasticMaterial::ElasticPlasticMaterial(const MaterialParams& p, const MaterialContext& ctx)
    : density_(p.density),
      alpha_(p.thermal_expansion),
      Y_(p.values.number("yield_stress")),
      H_(p.values.number("hardening_modulus")) {
  const ordinary::Elastic e = ordinary::elastic_constants(p, ctx);
  K_ = e.K;
  G_ = e.G;
  kappa_ = e.kappa;
  dev_ = e.dev;
  c_ = e.c;
  s0_ = e.s0;
  psi_factor_ = ctx.dimension == 3 ? 2.5 : 1.0;
}

std::vector<StateField> ElasticPlasticMaterial::state_fields() const {
  using K = StateField::Kind;
  StateField eqps = node_state("plastic_strain", K::History, "–",
                               "equivalent plastic strain (plastic work over the current yield "
                               "stress)");
  eqps.output = true;
  StateField work = node_state("plastic_work", K::History, "J/m^3",
                               "plastic work per unit volume (counted in dissipated_energy)");
  work.dissipation = true;
  StateField yield =
      node_state("yield_factor", K::Scratch, "–",
                 "1/(1 + alpha dlambda), dlambda and alpha S/m of the node's return (pass 1; S "
                 "= sum w (e^d - e^dp) |xi| V); ||t^d(n)|| over the bonds left where bonds broke "
                 "(pass 0, else 0)",
                 4);
  yield.exchange = 1;
  StateField norm = node_state("deviatoric_norm", K::History, "N/m^5",
                               "||t^d|| of the node's deviatoric force state");
  StateField stress = node_state("stress", K::Scratch, "Pa",
                                 "stress from the bond forces, 1/2 sum f (x) xi V (xx, yy, zz, xy, "
                                 "yz, xz), on energy steps",
                                 6);
  stress.output = true;
  return {bond_state("plastic_extension", "m",
                     "deviatoric plastic extension e^dp of each bond, at the node that owns it"),
          bond_state("plastic_extension_mirror", "m",
                     "the other end's e^dp of the bond, advanced with that end's yield"),
          eqps,
          work,
          norm,
          yield,
          stress};
}

void ElasticPlasticMaterial::bind(MaterialState& state, std::size_t block) {
  edp_ = &state.at("plastic_extension", block);
  mirror_ = &state.at("plastic_extension_mirror", block);
  eqps_ = &state.at("plastic_strain", block);
  work_ = &state.at("plastic_work", block);
  yield_ = &state.at("yield_factor", block);
  norm_ = &state.at("deviatoric_norm", block);
  stress_ = &state.at("stress", block);
}

namespace {

// The bond's deviatoric extension at the node with dilatation theta.
inline double deviatoric(const ordinary::Block& g, const ordinary::Bond& b, double theta) {
  return b.e - theta * b.r0 / g.theta_factor;
}

// Node i's force state on a bond (its share of the bond's force density, w times), the
// derivative of its elastic energy W = kappa theta^2/2 + alpha/2 sum w x^2 V (x = e^d - e^dp) with
// respect to the bond's extension:
//   t = w (pressure_coef theta/m |xi| + alpha x - alpha |xi| S/m),  S = sum_j w x_j |xi_j| V_j.
// S vanishes for a whole family with m its lattice sum (e^dp stays deviatoric); it does not once
// bonds have broken (the family's sum of w |xi|^2 V is less than m, and the broken bonds took
// their e^dp with them) or with the analytic m, and without it the force would not be the
// gradient of W: the energy balance would not close.
inline double force_state(const ordinary::Block& g, std::size_t i, double w,
                          const ordinary::Bond& b, double theta, double edp, double a, double S) {
  return w * ((g.pressure_coef * theta * g.inv_m[i] - a * S * g.inv_m[i]) * b.r0 +
              a * (deviatoric(g, b, theta) - edp));
}

}  // namespace

void ElasticPlasticMaterial::compute_forces(Model& m, const BlockInfo& blk, const BondPairs& pairs,
                                            const ForceCall& call, int pass) const {
  const bool energy = call.energy;
  ordinary::Block g = ordinary::block_of(m, blk, pairs, call.hold_bonds ? kNoFailure : s0_, alpha_,
                                         kappa_, m.dimension == 3 ? 3.0 * K_ : 2.0 * kappa_);
  const std::size_t b0 = edp_->bond_begin;
  const double* edp = edp_->read();
  // theta is the elastic dilatation, (tf/m) sum w |xi| (e - e^dp) V with e^dp as committed: the
  // same as Mitchell's over a whole family (e^dp stays deviatoric there), but where a bond with a
  // large plastic extension fails it does not move by that extension, which would turn a
  // permanent stretch into a volumetric elastic strain (energy out of nothing at a compressed
  // node: the dissipated energy fell while a rod eroded).
  g.offset = edp;
  g.offset_begin = b0;
  const double* mir = mirror_->read();
  const double dev = dev_;

  if (pass == 0) {
    // Energy that leaves with failing bonds, its plastic state as committed: the drop of the
    // node's elastic energy at this configuration, W(with them) - W(without), less half the work
    // that the change of its force states does over the step's extension increments de = dt (v_j
    // - v_i) . y/|y| (v the mid-step velocity): velocity Verlet's second half-kick uses the
    // forces after the break (as LPS and PMB charge it).
    const double *Vel = m.v.data(), step_dt = m.step_dt;
    double* yield = yield_->write();
    ordinary::dilatation_pass(g, [&](std::size_t i) {
      const double th_old = ordinary::dilatation_with(g, i, true);
      const double th_new = ordinary::dilatation_with(g, i, false);
      const double a = dev * g.inv_m[i];
      double d_old = 0, d_new = 0, s_old = 0, s_new = 0, spring = 0;
      for (std::uint64_t k = g.off[i]; k < g.off[i + 1]; ++k) {
        if (!g.intact[k]) continue;
        const std::size_t j = g.nb[k];
        const ordinary::Bond b = g.at(i, j);
        const double w = g.weight(k);
        if (!g.same(j)) {
          if (g.intact[k] == 2) spring += ordinary::spring_energy(g, j, w, b);
          continue;
        }
        const double x_old = deviatoric(g, b, th_old) - edp[k - b0];
        d_old += w * x_old * x_old * g.V[j];
        s_old += w * x_old * b.r0 * g.V[j];
        if (g.intact[k] != 2) {
          const double x_new = deviatoric(g, b, th_new) - edp[k - b0];
          d_new += w * x_new * x_new * g.V[j];
          s_new += w * x_new * b.r0 * g.V[j];
        }
      }
      // With it, ||t^d(n)|| over the bonds left, for the trapezoidal rule of pass 1's plastic
      // work: the committed norm is over the old family (and its dilatation), which the break
      // changes at once. t^d(n) = alpha (x - de + dtheta |xi|/tf), dtheta the dilatation's
      // increment over the bonds left: sum w (y + c |xi|)^2 V with y = x - de, c = dtheta/tf.
      double yy = 0, yz = 0, zd = 0, zz = 0;
      const double work = ordinary::force_change_work(
          g, i, Vel, step_dt,
          [&](std::uint64_t k, const ordinary::Bond& b, double w) {
            return std::pair{
                force_state(g, i, w, b, th_old, edp[k - b0], a, s_old),
                g.intact[k] == 2 ? 0.0 : force_state(g, i, w, b, th_new, edp[k - b0], a, s_new)};
          },
          [&](std::uint64_t k, const ordinary::Bond& b, double w, double de) {
            if (g.intact[k] == 2) return;
            const std::size_t j = g.nb[k];
            const double y = deviatoric(g, b, th_new) - edp[k - b0] - de;
            yy += w * y * y * g.V[j];
            yz += w * y * b.r0 * g.V[j];
            zd += w * b.r0 * de * g.V[j];
            zz += w * b.r0 * b.r0 * g.V[j];
          });
      const double c = zd * g.inv_m[i];  // dtheta/tf = (tf sum w |xi| de V / m)/tf
      yield[4 * i + 3] = a * std::sqrt(std::max(0.0, yy + 2 * c * yz + c * c * zz));
      return 0.5 * g.kappa * (th_old * th_old - th_new * th_new) + 0.5 * a * (d_old - d_new) +
             spring - 0.5 * work;
    });
    return;
  }

  double* yield = yield_->write();
  if (pass == 1) {
    // Each node's return from its committed state: T = ||t^d_trial||.
    const double* eq_now = eqps_->read();
    const double* wk_now = work_->read();
    double* eq_next = eqps_->write();
    double* wk_next = work_->write();
    const double* tn_now = norm_->read();
    double* tn_next = norm_->write();
    // Without thermal strain and with every bond inside the block, each node's terms are
    // computed in a loop of their own, which the compiler vectorises, and then added in the
    // family's order: the same operations as the general loop, so the same bits.
    const bool split = !g.dT && !pairs.mixed(g.own);
    const double *X = g.X, *U = g.U, *V = g.V;
    const std::uint8_t* intact = g.intact;
    const std::uint32_t* nb = g.nb;
    const float* S = g.S;
    const double tf = g.theta_factor;
    auto yield_return = [&](std::size_t i, double t2, double s, double a) {
      const double T = std::sqrt(t2);
      const double kk = std::sqrt(2.0 * psi_factor_ * g.inv_m[i]);  // psi0 = k^2 Y^2 / 2
      const double Yn = Y_ + H_ * eq_now[i];
      const double tn = yield[4 * i + 3] > 0 ? yield[4 * i + 3] : tn_now[i];
      yield[4 * i + 3] = 0;
      double scale = 1.0, dlam = 0.0, eq = eq_now[i], wk = wk_now[i];
      if (T > kk * Yn) {
        dlam = (T - kk * Yn) / (a * kk * Yn + H_ * kk * kk * T);
        scale = 1.0 / (1.0 + a * dlam);
        const double Y1 = T * scale / kk, td = T * scale;
        eq += kk * kk * Y1 * dlam;
        // The plastic work of the step, sum t^d de^dp w V with de^dp = dlambda t^d(n+1), by the
        // trapezoidal rule that velocity Verlet's work follows: t^d(n) . t^d(n+1) taken as
        // ||t^d(n)|| ||t^d(n+1)|| (the flow direction changes little within a step).
        wk += dlam * 0.5 * (tn + td) * td;
        // With bonds lost, the flow is not orthogonal to |xi| over the bonds left (sum w |xi|
        // de^dp V = dlambda scale alpha S), and the isotropic part of the force state, which
        // the plastic extensions now enter through theta, works on it too: -dW/de^dp = t.
        wk += (g.pressure_coef * g.theta[i] * g.inv_m[i] - a * scale * s * g.inv_m[i]) * dlam *
              scale * a * s;
      }
      yield[4 * i] = scale;
      yield[4 * i + 1] = dlam;
      // The returned e^d - e^dp is the trial one times scale.
      yield[4 * i + 2] = a * (scale * s) * g.inv_m[i];
      eq_next[i] = eq;
      wk_next[i] = wk;
      tn_next[i] = T * scale;
    };
    auto norms = [&](auto weighted) {
      constexpr bool kWeighted = decltype(weighted)::value;
#pragma omp parallel
      {
        std::vector<double> terms;
#pragma omp for schedule(static)
        for (std::size_t i = g.begin; i < g.end; ++i) {
          const double a = dev * g.inv_m[i], th = g.theta[i];
          double t2 = 0, s = 0;
          if (split) {
            const std::uint64_t k0 = g.off[i], nk = g.off[i + 1] - k0;
            if (terms.size() < 2 * nk) terms.resize(2 * nk);
            double* c = terms.data();
            double* cs = c + nk;
#pragma omp simd
            for (std::uint64_t q = 0; q < nk; ++q) {
              const std::uint64_t k = k0 + q;
              const std::size_t j = nb[k];
              const ordinary::Bond b = ordinary::bond(X, U, i, j, 0.0);
              double w = 1.0;
              if constexpr (kWeighted) w = static_cast<double>(S[k]);
              const double x = (b.e - th * b.r0 / tf) - edp[k - b0], tr = a * x;
              c[q] = w * tr * tr * V[j];
              cs[q] = w * x * b.r0 * V[j];
            }
            for (std::uint64_t q = 0; q < nk; ++q)
              if (intact[k0 + q]) {
                t2 += c[q];
                s += cs[q];
              }
          } else {
            for (std::uint64_t k = g.off[i]; k < g.off[i + 1]; ++k) {
              const std::size_t j = g.nb[k];
              if (!g.intact[k] || !g.same(j)) continue;
              const ordinary::Bond b = g.at(i, j);
              const double w = g.weight(k);
              const double x = deviatoric(g, b, th) - edp[k - b0], tr = a * x;
              t2 += w * tr * tr * g.V[j];
              s += w * x * b.r0 * g.V[j];
            }
          }
          yield_return(i, t2, s, a);
        }
      }
    };
    if (S)
      norms(std::true_type{});
    else
      norms(std::false_type{});
    return;
  }

  // Pass 2: forces, and the bonds' plastic extensions at both ends (own and mirror).
  const double* yread = yield_->read();
  double* edp_next = edp_->write();
  double* mir_next = mirror_->write();
  double* stress = stress_->write();
  const double* inv_m = g.inv_m;
  if (!energy && !g.dT && !pairs.mixed(g.own)) {
    // The common case (no energy, no thermal strain, every bond inside the block) in two loops
    // per node: the first computes each bond's force term and plastic extensions, independently
    // of the other bonds, so that the compiler vectorises it; the second adds the terms in the
    // family's order. The operations and their order per bond are those of the loop below, so
    // the numbers are its bits.
    auto forces = [&](auto weighted) {
      constexpr bool kWeighted = decltype(weighted)::value;
      const double *X = g.X, *U = g.U, *V = g.V, *theta = g.theta;
      const std::uint64_t* off = g.off;
      const std::uint32_t* nb = g.nb;
      const std::uint8_t* intact = g.intact;
      const float* S = g.S;
      const double tf = g.theta_factor, pc = g.pressure_coef;
#pragma omp parallel
      {
        std::vector<double> terms;
#pragma omp for schedule(static)
        for (std::size_t i = g.begin; i < g.end; ++i) {
          const double th_i = theta[i], a_i = dev * inv_m[i];
          const double p_i = pc * th_i * inv_m[i] - yread[4 * i + 2];
          const double sc_i = yread[4 * i], dl_i = yread[4 * i + 1];
          const std::uint64_t k0 = off[i], nk = off[i + 1] - k0;
          if (terms.size() < 3 * nk) terms.resize(3 * nk);
          double* hx = terms.data();
          double* hy = hx + nk;
          double* hz = hy + nk;
#pragma omp simd
          for (std::uint64_t q = 0; q < nk; ++q) {
            const std::uint64_t k = k0 + q;
            const std::size_t kb = k - b0;
            const std::size_t j = nb[k];
            const ordinary::Bond b = ordinary::bond(X, U, i, j, 0.0);
            double w = 1.0;
            if constexpr (kWeighted) w = static_cast<double>(S[k]);
            const double td_i = sc_i * (a_i * ((b.e - th_i * b.r0 / tf) - edp[kb]));
            const double th_j = theta[j], a_j = dev * inv_m[j];
            const double td_j = yread[4 * j] * (a_j * ((b.e - th_j * b.r0 / tf) - mir[kb]));
            // Broken bonds keep their committed state: the second loop copies it back.
            edp_next[kb] = edp[kb] + dl_i * td_i;
            mir_next[kb] = mir[kb] + yread[4 * j + 1] * td_j;
            const double p_j = pc * th_j * inv_m[j] - yread[4 * j + 2];
            const double t = w * ((p_i + p_j) * b.r0 + td_i + td_j);
            const double h = t * V[j] / b.r;
            hx[q] = h * b.ex;
            hy[q] = h * b.ey;
            hz[q] = h * b.ez;
          }
          double fx = 0, fy = 0, fz = 0;
          for (std::uint64_t q = 0; q < nk; ++q) {
            if (!intact[k0 + q]) {
              const std::size_t kb = k0 + q - b0;
              edp_next[kb] = edp[kb];
              mir_next[kb] = mir[kb];
              continue;
            }
            fx += hx[q];
            fy += hy[q];
            fz += hz[q];
          }
          g.F[3 * i] = fx;
          g.F[3 * i + 1] = fy;
          g.F[3 * i + 2] = fz;
        }
      }
    };
    if (g.S)
      forces(std::true_type{});
    else
      forces(std::false_type{});
    return;
  }
#pragma omp parallel for schedule(static)
  for (std::size_t i = g.begin; i < g.end; ++i) {
    const double th_i = g.theta[i], a_i = dev * inv_m[i];
    const double p_i = g.pressure_coef * th_i * inv_m[i] - yread[4 * i + 2];
    const double sc_i = yread[4 * i], dl_i = yread[4 * i + 1];
    double fx = 0, fy = 0, fz = 0, dev_energy = 0, spring = 0, sig[6] = {0, 0, 0, 0, 0, 0};
    for (std::uint64_t k = g.off[i]; k < g.off[i + 1]; ++k) {
      const std::size_t kb = k - b0;
      if (!g.intact[k]) {
        edp_next[kb] = edp[kb];
        mir_next[kb] = mir[kb];
        continue;
      }
      const std::size_t j = g.nb[k];
      const ordinary::Bond b = g.at(i, j);
      const double w = g.weight(k);
      double t;
      if (g.same(j)) {
        const double td_i = sc_i * (a_i * (deviatoric(g, b, th_i) - edp[kb]));
        edp_next[kb] = edp[kb] + dl_i * td_i;
        // The other end's state, advanced with its own yield factors: the bits it computes.
        const double th_j = g.theta[j], a_j = dev * inv_m[j];
        const double td_j = yread[4 * j] * (a_j * (deviatoric(g, b, th_j) - mir[kb]));
        mir_next[kb] = mir[kb] + yread[4 * j + 1] * td_j;
        const double p_j = g.pressure_coef * th_j * inv_m[j] - yread[4 * j + 2];
        t = w * ((p_i + p_j) * b.r0 + td_i + td_j);
        if (energy) dev_energy += w * td_i * td_i * g.V[j];
      } else {
        edp_next[kb] = edp[kb];
        mir_next[kb] = mir[kb];
        t = ordinary::spring_force(g, j, w, b);
        if (energy) spring += ordinary::spring_energy(g, j, w, b);
      }
      const double h = t * g.V[j] / b.r;
      fx += h * b.ex;
      fy += h * b.ey;
      fz += h * b.ez;
      if (energy) ordinary::add_stress(sig, h, b, g.X, i, j);
    }
    g.F[3 * i] = fx;
    g.F[3 * i + 1] = fy;
    g.F[3 * i + 2] = fz;
    if (energy) {
      g.W[i] = 0.5 * g.kappa * th_i * th_i + 0.5 * dev_energy / a_i + spring;
      for (int c = 0; c < 6; ++c) stress[6 * i + c] = sig[c];
    }
  }
}

}  // namespace peridot
