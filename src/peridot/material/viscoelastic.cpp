#include "peridot/material/viscoelastic.hpp"

#include <cmath>
#include <cstdint>
#include <type_traits>
#include <utility>
#include <vector>

#include "peridot/material/ordinary_state.hpp"

namespace peridot {

std::vector<ParamSpec> ViscoelasticMaterial::parameters() {
  using R = ParamSpec::Range;
  std::vector<ParamSpec> p = density_and_moduli_params();
  p.push_back(required(number_param("relaxation_fraction", "–", R::Fraction,
                                    "λ: the fraction of the shear modulus that relaxes.")));
  p.push_back(
      required(number_param("relaxation_time", "s", R::Positive, "τ: the relaxation time.")));
  p.push_back(failure_param({"stretch"}));
  p.push_back(thermal_expansion_param());
  // The lattice sum only: the analytic m needs the surface term at every node, which LPS's force
  // states have and this model's have not.
  p.push_back(weighted_volume_param(false));
  return p;
}

ViscoelasticMaterial::ViscoelasticMaterial(const MaterialParams& p, const MaterialContext& ctx)
    : density_(p.density),
      alpha_(p.thermal_expansion),
      lambda_(p.values.number("relaxation_fraction")),
      tau_(p.values.number("relaxation_time")) {
  const ordinary::Elastic e = ordinary::elastic_constants(p, ctx);
  K_ = e.K;
  G_ = e.G;
  kappa_ = e.kappa;
  dev_ = e.dev;
  c_ = e.c;
  s0_ = e.s0;
}

std::vector<StateField> ViscoelasticMaterial::state_fields() const {
  using K = StateField::Kind;
  StateField th_prev = node_state("dilatation_previous", K::History, "–",
                                  "the node's dilatation at the last committed step");
  th_prev.exchange = StateField::kBeforeForces;
  StateField work = node_state("viscous_dissipation", K::History, "J/m^3",
                               "energy per unit volume dissipated by the dashpots (counted in "
                               "dissipated_energy)");
  work.dissipation = true;
  StateField stress = node_state("stress", K::Scratch, "Pa",
                                 "stress from the bond forces, 1/2 sum f (x) xi V (xx, yy, zz, xy, "
                                 "yz, xz), on energy steps",
                                 6);
  stress.output = true;
  StateField sigma = node_state("viscous_sigma", K::Scratch, "N/m^6",
                                "sigma = (alpha/m) S, S = sum w (e^d - lambda e^b) |xi| V, where "
                                "the family has lost bonds (else 0): the force state's -sigma |xi| "
                                "(pass 0)");
  sigma.exchange = 0;
  return {
      bond_state("back_extension", "m",
                 "back extension e^b of each bond, at the node that owns it"),
      bond_state("back_extension_mirror", "m",
                 "the other end's e^b of the bond, advanced with that end's dilatation"),
      bond_state("extension_previous", "m", "the bond's extension e at the last committed step"),
      th_prev,
      work,
      stress,
      sigma};
}

void ViscoelasticMaterial::bind(MaterialState& state, std::size_t block) {
  eb_ = &state.at("back_extension", block);
  mirror_ = &state.at("back_extension_mirror", block);
  e_prev_ = &state.at("extension_previous", block);
  theta_prev_ = &state.at("dilatation_previous", block);
  work_ = &state.at("viscous_dissipation", block);
  stress_ = &state.at("stress", block);
  sigma_ = &state.at("viscous_sigma", block);
}

void ViscoelasticMaterial::compute_forces(Model& m, const BlockInfo& blk, const BondPairs& pairs,
                                          const ForceCall& call, int pass) const {
  const bool energy = call.energy;
  const ordinary::Block g =
      ordinary::block_of(m, blk, pairs, call.hold_bonds ? kNoFailure : s0_, alpha_, kappa_,
                         m.dimension == 3 ? 3.0 * K_ : 2.0 * kappa_);
  const std::size_t b0 = eb_->bond_begin;
  const double* eb = eb_->read();
  const double* mir = mirror_->read();
  const double lam = lambda_, dev = dev_, tf = g.theta_factor;

  // The back extensions' update over the step: e^b(n+1) from e^d(n), e^d(n+1) and e^b(n).
  const double dt = m.history_dt;
  const double decay = dt > 0 ? std::exp(-dt / tau_) : 1.0;
  const double beta = dt > 0 ? 1.0 - (tau_ / dt) * (1.0 - decay) : 0.0;
  auto advance = [&](double ed0, double ed1, double b_old) {
    return ed0 * (1.0 - decay) + b_old * decay + beta * (ed1 - ed0);
  };
  const double* e_prev = e_prev_->read();
  const double* th_prev = theta_prev_->read();

  if (pass == 0) {
    // Energy that leaves with failing bonds, the back extensions as committed: the drop of the
    // node's energy at this configuration, W(with them) - W(without), less half the work that the
    // change of its force states does over the step's extension increments de = dt (v_j - v_i)
    // . y/|y| (v the mid-step velocity): velocity Verlet's second half-kick uses the forces after
    // the break (as LPS and PMB charge it).
    const double *Vel = m.v.data(), step_dt = m.step_dt, pc = g.pressure_coef;
    auto lost = [&](std::size_t i) {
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
        auto energy_of = [&](double th) {
          const double ed = b.e - th * b.r0 / tf, x = ed - eb[k - b0];
          return (1 - lam) * ed * ed + lam * x * x;
        };
        auto s_of = [&](double th) { return (b.e - th * b.r0 / tf - lam * eb[k - b0]) * b.r0; };
        d_old += w * energy_of(th_old) * g.V[j];
        s_old += w * s_of(th_old) * g.V[j];
        if (g.intact[k] != 2) {
          d_new += w * energy_of(th_new) * g.V[j];
          s_new += w * s_of(th_new) * g.V[j];
        }
      }
      // Node i's force state on a bond with dilatation th and sum S, t = w (pc th/m |xi| + a
      // ((1 - lam) e^d + lam (e^d - e^b)) - a S/m |xi|).
      auto force_state = [&](double w, const ordinary::Bond& b, std::uint64_t k, double th,
                             double S) {
        const double ed = b.e - th * b.r0 / tf;
        return w * ((pc * th * g.inv_m[i] - a * S * g.inv_m[i]) * b.r0 +
                    a * ((1 - lam) * ed + lam * (ed - eb[k - b0])));
      };
      const double work = ordinary::force_change_work(
          g, i, Vel, step_dt,
          [&](std::uint64_t k, const ordinary::Bond& b, double w) {
            return std::pair{force_state(w, b, k, th_old, s_old),
                             g.intact[k] == 2 ? 0.0 : force_state(w, b, k, th_new, s_new)};
          },
          [](std::uint64_t, const ordinary::Bond&, double, double) {});
      return 0.5 * g.kappa * (th_old * th_old - th_new * th_new) +
             0.5 * dev * g.inv_m[i] * (d_old - d_new) + spring - 0.5 * work;
    };
    // sigma = alpha S/m (alpha = dev/m), S = sum w (e^d - lam e^b(n+1)) |xi| V over the bonds
    // left, with e^b(n+1) as pass 1 advances it: the force state's term -w sigma |xi| that makes
    // it dW/de. S is 0 for a whole family (m the family's sum of w |xi|^2 V, e^b a sum of past
    // e^d), not once bonds have broken: there sigma, elsewhere exactly 0, which leaves the forces
    // of whole families their bits.
    double* sig = sigma_->write();
    auto sigma = [&](std::size_t i, bool whole) {
      double S = 0;
      if (!whole) {
        const double th_i = g.theta[i];
        for (std::uint64_t k = g.off[i]; k < g.off[i + 1]; ++k) {
          const std::size_t j = g.nb[k];
          if (!g.intact[k] || !g.same(j)) continue;
          const std::size_t kb = k - b0;
          const ordinary::Bond b = g.at(i, j);
          const double ed_i = b.e - th_i * b.r0 / tf, ed0_i = e_prev[kb] - th_prev[i] * b.r0 / tf;
          const double eb_i = advance(ed0_i, ed_i, eb[kb]);
          S += g.weight(k) * (ed_i - lam * eb_i) * b.r0 * g.V[j];
        }
      }
      sig[i] = whole ? 0.0 : dev * g.inv_m[i] * S * g.inv_m[i];
    };
    ordinary::dilatation_pass(g, lost, sigma);
    return;
  }

  // Pass 1: back extensions at both ends of each bond (own and mirror), forces.
  const double* sgm = sigma_->read();
  const double* wk_now = work_->read();
  double* eb_next = eb_->write();
  double* mir_next = mirror_->write();
  double* e_prev_next = e_prev_->write();
  double* th_prev_next = theta_prev_->write();
  double* wk_next = work_->write();
  double* stress = stress_->write();
  const double* inv_m = g.inv_m;
  if (!energy && !g.dT && !pairs.mixed(g.own)) {
    // The common case (no energy, no thermal strain, every bond inside the block) in two loops
    // per node: the first computes each bond's terms and back extensions, independently of the
    // other bonds, so that the compiler vectorises it; the second adds the terms in the
    // family's order and keeps the committed state of broken bonds. The operations and their
    // order per bond are those of the loop below, so the numbers are its bits.
    auto forces = [&](auto weighted) {
      constexpr bool kWeighted = decltype(weighted)::value;
      const double *X = g.X, *U = g.U, *V = g.V, *theta = g.theta;
      const std::uint64_t* off = g.off;
      const std::uint32_t* nb = g.nb;
      const std::uint8_t* intact = g.intact;
      const float* S = g.S;
      const double pc = g.pressure_coef;
#pragma omp parallel
      {
        std::vector<double> terms;
#pragma omp for schedule(static)
        for (std::size_t i = g.begin; i < g.end; ++i) {
          const double th_i = theta[i], a_i = dev * inv_m[i];
          const double p_i = pc * th_i * inv_m[i];
          const double thp_i = th_prev[i], s_i = sgm[i];
          const std::uint64_t k0 = off[i], nk = off[i + 1] - k0;
          if (terms.size() < 4 * nk) terms.resize(4 * nk);
          double* hx = terms.data();
          double* hy = hx + nk;
          double* hz = hy + nk;
          double* hd = hz + nk;
#pragma omp simd
          for (std::uint64_t q = 0; q < nk; ++q) {
            const std::uint64_t k = k0 + q;
            const std::size_t kb = k - b0;
            const std::size_t j = nb[k];
            const ordinary::Bond b = ordinary::bond(X, U, i, j, 0.0);
            double w = 1.0;
            if constexpr (kWeighted) w = static_cast<double>(S[k]);
            const double ed_i = b.e - th_i * b.r0 / tf, ed0_i = e_prev[kb] - thp_i * b.r0 / tf;
            const double eb_i = advance(ed0_i, ed_i, eb[kb]);
            const double td_i = a_i * ((1 - lam) * ed_i + lam * (ed_i - eb_i));
            const double th_j = theta[j], a_j = dev * inv_m[j];
            const double ed_j = b.e - th_j * b.r0 / tf, ed0_j = e_prev[kb] - th_prev[j] * b.r0 / tf;
            const double eb_j = advance(ed0_j, ed_j, mir[kb]);
            const double td_j = a_j * ((1 - lam) * ed_j + lam * (ed_j - eb_j));
            eb_next[kb] = eb_i;
            mir_next[kb] = eb_j;
            e_prev_next[kb] = b.e;
            const double t =
                w * ((p_i + pc * th_j * inv_m[j]) * b.r0 + td_i + td_j - b.r0 * (s_i + sgm[j]));
            hd[q] = w * lam * 0.5 * ((ed0_i - eb[kb]) + (ed_i - eb_i)) * (eb_i - eb[kb]) * V[j];
            const double h = t * V[j] / b.r;
            hx[q] = h * b.ex;
            hy[q] = h * b.ey;
            hz[q] = h * b.ez;
          }
          double fx = 0, fy = 0, fz = 0, dissipated = 0;
          for (std::uint64_t q = 0; q < nk; ++q) {
            if (!intact[k0 + q]) {
              const std::size_t kb = k0 + q - b0;
              eb_next[kb] = eb[kb];
              mir_next[kb] = mir[kb];
              e_prev_next[kb] = e_prev[kb];
              continue;
            }
            dissipated += hd[q];
            fx += hx[q];
            fy += hy[q];
            fz += hz[q];
          }
          g.F[3 * i] = fx;
          g.F[3 * i + 1] = fy;
          g.F[3 * i + 2] = fz;
          th_prev_next[i] = th_i;
          wk_next[i] = wk_now[i] + a_i * dissipated;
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
    const double p_i = g.pressure_coef * th_i * inv_m[i];
    double fx = 0, fy = 0, fz = 0, dev_energy = 0, spring = 0, dissipated = 0;
    double sig[6] = {0, 0, 0, 0, 0, 0};
    for (std::uint64_t k = g.off[i]; k < g.off[i + 1]; ++k) {
      const std::size_t kb = k - b0;
      const std::size_t j = g.nb[k];
      if (!g.intact[k] || !g.same(j)) {
        eb_next[kb] = eb[kb];
        mir_next[kb] = mir[kb];
        e_prev_next[kb] = e_prev[kb];
        if (!g.intact[k]) continue;
      }
      const ordinary::Bond b = g.at(i, j);
      const double w = g.weight(k);
      double t;
      if (g.same(j)) {
        const double ed_i = b.e - th_i * b.r0 / tf, ed0_i = e_prev[kb] - th_prev[i] * b.r0 / tf;
        const double eb_i = advance(ed0_i, ed_i, eb[kb]);
        const double td_i = a_i * ((1 - lam) * ed_i + lam * (ed_i - eb_i));
        // The other end's back extension, advanced with its own dilatations: the bits it computes.
        const double th_j = g.theta[j], a_j = dev * inv_m[j];
        const double ed_j = b.e - th_j * b.r0 / tf, ed0_j = e_prev[kb] - th_prev[j] * b.r0 / tf;
        const double eb_j = advance(ed0_j, ed_j, mir[kb]);
        const double td_j = a_j * ((1 - lam) * ed_j + lam * (ed_j - eb_j));
        eb_next[kb] = eb_i;
        mir_next[kb] = eb_j;
        e_prev_next[kb] = b.e;
        t = w * ((p_i + g.pressure_coef * th_j * inv_m[j]) * b.r0 + td_i + td_j -
                 b.r0 * (sgm[i] + sgm[j]));
        dissipated += w * lam * 0.5 * ((ed0_i - eb[kb]) + (ed_i - eb_i)) * (eb_i - eb[kb]) * g.V[j];
        if (energy) {
          const double x = ed_i - eb_i;
          dev_energy += w * ((1 - lam) * ed_i * ed_i + lam * x * x) * g.V[j];
        }
      } else {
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
    th_prev_next[i] = th_i;
    wk_next[i] = wk_now[i] + a_i * dissipated;
    if (energy) {
      g.W[i] = 0.5 * g.kappa * th_i * th_i + 0.5 * a_i * dev_energy + spring;
      for (int c = 0; c < 6; ++c) stress[6 * i + c] = sig[c];
    }
  }
}

}  // namespace peridot
