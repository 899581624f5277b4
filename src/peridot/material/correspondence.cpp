#include "peridot/material/correspondence.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <limits>
#include <stdexcept>

#include "peridot/material/correspondence_sums.hpp"
#include "peridot/material/drucker_prager.hpp"
#include "peridot/material/jh2.hpp"
#include "peridot/material/ordinary_state.hpp"
#include "peridot/parallel/comm.hpp"

namespace peridot {

using classical::Mat3;

std::vector<ParamSpec> CorrespondenceMaterial::parameters() {
  using R = ParamSpec::Range;
  std::vector<ParamSpec> p = density_and_moduli_params();
  p.push_back(table_param(
      "classical",
      {choice_param("model", {"linear_elastic", "j2_plastic", "drucker_prager", "jh2"},
                    "linear_elastic",
                    "St. Venant–Kirchhoff, finite-strain J2 plasticity (Simo), Drucker–Prager, "
                    "or the Johnson–Holmquist ceramic (JH-2)."),
       number_param("yield_stress", "Pa", R::Positive,
                    "`j2_plastic` (required): the initial uniaxial yield stress Y."),
       number_param("hardening_modulus", "Pa", R::NonNegative,
                    "`j2_plastic`: H, linear isotropic hardening Y + H ε_p (0 when absent)."),
       number_param("compressive_strength", "Pa", R::Positive,
                    "`drucker_prager` (required): the uniaxial compressive strength f_c."),
       number_param("friction_angle", "degrees", R::NonNegative,
                    "`drucker_prager` (required): the friction angle φ, below 90."),
       number_param("dilation_angle", "degrees", R::NonNegative,
                    "`drucker_prager`: the dilation angle ψ ≤ φ (0 when absent)."),
       flag_param("tension_cutoff", false,
                  "`drucker_prager`: no plastic flow under mean tension; bonds fail there."),
       number_param("hugoniot_elastic_limit", "Pa", R::Positive,
                    "`jh2` (required): the Hugoniot elastic limit HEL, above P_HEL."),
       number_param("hel_pressure", "Pa", R::Positive,
                    "`jh2` (required): P_HEL, the pressure at the HEL."),
       number_param("hydrostatic_tensile_strength", "Pa", R::Positive,
                    "`jh2` (required): T, the hydrostatic tensile strength."),
       number_param("intact_coefficient", "–", R::Positive,
                    "`jh2` (required): A of the intact strength A (P* + T*)^N."),
       number_param("intact_exponent", "–", R::Positive,
                    "`jh2` (required): N of the intact strength A (P* + T*)^N."),
       number_param("fractured_coefficient", "–", R::NonNegative,
                    "`jh2` (required): B of the fractured strength B P*^M."),
       number_param("fractured_exponent", "–", R::Positive,
                    "`jh2` (required): M of the fractured strength B P*^M."),
       number_param("fractured_strength_max", "–", R::Positive,
                    "`jh2` (required): SFMAX, the cap on the fractured strength (of σ_HEL)."),
       number_param("damage_coefficient", "–", R::Positive,
                    "`jh2` (required): D1 of the fracture strain D1 (P* + T*)^D2."),
       number_param("damage_exponent", "–", R::NonNegative,
                    "`jh2` (required): D2 of the fracture strain D1 (P* + T*)^D2.")},
      "The classical constitutive model. Without it, `linear_elastic`."));
  p.push_back(table_param(
      "zero_energy_control",
      {choice_param("form", {"silling", "peridigm", "none"}, "silling",
                    "Silling's control force k z, Peridigm's hourglass force, or none."),
       number_param("coefficient", "–", R::NonNegative,
                    "`silling`: C (default 0.5); `peridigm`: C_HG in 1/m (required).")},
      "The control of the zero-energy modes. Without it, `form: silling` with C = 0.5."));
  p.push_back(failure_param(
      {"stretch"},
      {number_param("weibull_modulus", "–", R::Positive,
                    "Statistical strength: each node's s0 is Weibull with this modulus."),
       number_param("strength_seed", "–", R::NonNegative,
                    "The seed of the statistical strength (a whole number; 0 when absent).")}));
  return p;
}

CorrespondenceMaterial::CorrespondenceMaterial(const MaterialParams& p, const MaterialContext& ctx)
    : density_(p.density), dimension_(ctx.dimension) {
  const ordinary::Elastic el = ordinary::elastic_constants(p, ctx);
  K_ = el.K;
  G_ = el.G;
  lambda_ = K_ - 2.0 * G_ / 3.0;
  kappa_ = el.kappa;
  c_ = el.c;
  s0_ = el.s0;
  plane_ = ctx.dimension == 3 ? classical::Plane::None
           : ctx.plane_strain ? classical::Plane::Strain
                              : classical::Plane::Stress;
  p_modulus_ = plane_ == classical::Plane::Stress ? 4.0 * G_ * (lambda_ + G_) / (lambda_ + 2.0 * G_)
                                                  : lambda_ + 2.0 * G_;
  svk_ = {lambda_, G_};

  if (p.values.has("classical")) {
    const ParamValues& t = p.values.table("classical");
    const std::string& name = t.choice("model");
    plastic_ = name != "linear_elastic";
    dp_ = name == "drucker_prager";
    jh2_ = name == "jh2";
    struct Owned {
      const char *key, *owner;
    };
    for (const Owned& o : std::initializer_list<Owned>{{"yield_stress", "j2_plastic"},
                                                       {"hardening_modulus", "j2_plastic"},
                                                       {"compressive_strength", "drucker_prager"},
                                                       {"friction_angle", "drucker_prager"},
                                                       {"dilation_angle", "drucker_prager"},
                                                       {"hugoniot_elastic_limit", "jh2"},
                                                       {"hel_pressure", "jh2"},
                                                       {"hydrostatic_tensile_strength", "jh2"},
                                                       {"intact_coefficient", "jh2"},
                                                       {"intact_exponent", "jh2"},
                                                       {"fractured_coefficient", "jh2"},
                                                       {"fractured_exponent", "jh2"},
                                                       {"fractured_strength_max", "jh2"},
                                                       {"damage_coefficient", "jh2"},
                                                       {"damage_exponent", "jh2"}})
      if (t.has(o.key) && name != o.owner)
        t.fail(o.key,
               fmt::format("{} applies to classical model {}, not {}", o.key, o.owner, name));
    if (!dp_ && t.given("tension_cutoff"))
      t.fail("tension_cutoff",
             "tension_cutoff applies to classical model drucker_prager, not " + name);
    if (name == "j2_plastic") {
      if (!t.has("yield_stress"))
        t.fail("yield_stress",
               "required key is missing: classical model j2_plastic needs yield_stress (the "
               "uniaxial yield stress Y, Pa)");
      j2_ = {K_, G_, t.number("yield_stress"),
             t.optional_number("hardening_modulus").value_or(0.0)};
    }
    if (dp_) dp_p_ = classical::dp_from_deck(t, K_, G_, plane_);
    if (jh2_) jh2_p_ = classical::jh2_from_deck(t, K_, G_, plane_);
  }

  if (p.values.has("failure")) {
    const ParamValues& f = p.values.table("failure");
    weibull_ = f.optional_number("weibull_modulus").value_or(0.0);
    const double seed = f.optional_number("strength_seed").value_or(0.0);
    if (seed != std::floor(seed) || seed > 9007199254740992.0)
      f.fail("strength_seed", fmt::format("expected a whole number from 0 to 2^53, got {}", seed));
    if (f.has("strength_seed") && weibull_ <= 0)
      f.fail("strength_seed", "strength_seed seeds the statistical strength: give weibull_modulus");
    strength_seed_ = static_cast<std::uint64_t>(seed);
  }

  double C = 0.5;
  if (p.values.has("zero_energy_control")) {
    const ParamValues& t = p.values.table("zero_energy_control");
    const std::string& form = t.choice("form");
    control_ = form == "peridigm" ? Control::Peridigm
               : form == "none"   ? Control::None
                                  : Control::Silling;
    if (control_ == Control::Peridigm && !t.has("coefficient"))
      t.fail("coefficient",
             "required key is missing: form peridigm needs coefficient (Peridigm's hourglass "
             "coefficient C_HG, 1/m; its examples use 0.02)");
    if (control_ == Control::None && t.has("coefficient"))
      t.fail("coefficient", "form none takes no coefficient");
    if (t.has("coefficient")) C = t.number("coefficient");
  }
  k_zem_ = control_ == Control::Silling    ? C * c_ / ctx.horizon
           : control_ == Control::Peridigm ? C * c_
                                           : 0.0;
}

std::vector<StateField> CorrespondenceMaterial::state_fields() const {
  using K = StateField::Kind;
  StateField failure = node_state("node_failure", K::History, "–",
                                  "why the node's bonds were all broken: 0 not, 1 singular shape "
                                  "tensor, 2 F not admissible, 3 damage above 0.85, 4 its "
                                  "family's stable time step below the time step");
  failure.output = true;
  failure.exchange = 0;
  StateField shape = node_state(
      "shape_inverse", K::Scratch, "–",
      "K^-1 (9), H = F - I (9) and 1 where K is invertible (pass 0; pass 1 where bonds broke)", 19);
  StateField force = node_state("force_tensor", K::Scratch, "Pa/m^5",
                                "B = P K^-1 - k H (silling), P K^-1 (otherwise), pass 1", 9);
  force.exchange = 1;
  StateField stress = node_state("stress", K::Scratch, "Pa",
                                 "Cauchy stress of the classical model at F (xx, yy, zz, xy, yz, "
                                 "xz), on energy steps",
                                 6);
  stress.output = true;
  StateField vm = node_state("von_mises_stress", K::Scratch, "Pa",
                             "von Mises equivalent of the Cauchy stress, on energy steps");
  vm.output = true;
  std::vector<StateField> out = {failure, shape, force, stress, vm};
  if (control_ == Control::Peridigm) {
    StateField F = node_state("displacement_gradient", K::Scratch, "–", "H = F - I (pass 1)", 9);
    F.exchange = 1;
    out.push_back(F);
  }
  if (plastic_) {
    StateField pd =
        node_state("plastic_deformation", K::History, "–",
                   jh2_         ? "E_p then dev(E) - E_p (xx, yy, zz, xy, yz, xz): Green "
                                  "plastic strain (a deviator), elastic deviator at the last "
                                  "committed step"
                   : additive() ? "E_p then E_e (xx, yy, zz, xy, yz, xz): Green plastic "
                                  "strain, elastic strain at the last committed step"
                                : "C_p^-1 - I (xx, yy, zz, xy, yz, xz): inverse plastic "
                                  "right Cauchy-Green tensor",
                   additive() ? 12 : 6);
    if (dp_) pd.exchange = 1;  // the bonds' plastic stretch reads both ends' E_p
    out.push_back(pd);
    StateField eqps = node_state("plastic_strain", K::History, "–",
                                 "equivalent plastic strain (plastic work over the current yield "
                                 "stress)");
    eqps.output = true;
    out.push_back(eqps);
    StateField work = node_state("plastic_work", K::History, "J/m^3",
                                 "plastic work per unit volume (counted in dissipated_energy)");
    work.dissipation = true;
    out.push_back(work);
    if (plane_ == classical::Plane::Stress)
      out.push_back(node_state("thickness_stretch", K::History, "–",
                               "plane stress: F_zz - 1 at the last committed step"));
    if (jh2_) {
      StateField dm = node_state("jh2_damage", K::History, "–",
                                 "JH-2 damage D: 0 intact, 1 fractured (the strength's, not the "
                                 "bonds')");
      dm.output = true;
      out.push_back(dm);
    }
  }
  return out;
}

using namespace correspondence;

struct CorrespondenceMaterial::Eval {
  ordinary::Block g;
  bool hold;
  const double* failure;      // this evaluation's (next)
  const double* failure_now;  // the committed one
  double tau;                 // the time step (Model::step_dt; 0: no stability test)
  const double* vel;          // the mid-step velocity
  double* shape;
  double* force;
  double* defgrad;  // peridigm: H of every node, exchanged after pass 1
  const double *cp_now, *eq_now, *wk_now, *sz_now, *dm_now;
  double *cp_next, *eq_next, *wk_next, *sz_next, *dm_next;
};

bool CorrespondenceMaterial::respond(const Eval& e, std::size_t i, const Mat3& H,
                                     classical::Response& r, bool commit) const {
  if (!plastic_) return classical::svk(svk_, plane_, H, r);
  classical::PlasticState now, next;
  const int w = additive() ? 12 : 6;  // the width of plastic_deformation
  for (int c = 0; c < w; ++c) now.t[c] = e.cp_now[w * i + c];
  now.alpha = e.eq_now[i];
  now.work = e.wk_now[i];
  now.stretch_z = e.sz_now ? e.sz_now[i] : 0.0;
  now.damage = e.dm_now ? e.dm_now[i] : 0.0;
  const bool ok = dp_    ? classical::dp(dp_p_, plane_, H, now, next, r)
                  : jh2_ ? classical::jh2(jh2_p_, plane_, H, now, next, r)
                         : classical::j2(j2_, plane_, H, now, next, r);
  if (!commit) return ok;
  const classical::PlasticState& keep = ok ? next : now;
  for (int c = 0; c < w; ++c) e.cp_next[w * i + c] = keep.t[c];
  e.eq_next[i] = keep.alpha;
  e.wk_next[i] = keep.work;
  if (e.sz_next) e.sz_next[i] = keep.stretch_z;
  if (e.dm_next) e.dm_next[i] = keep.damage;
  return ok;
}

namespace {
// c w V_j / |xi| of a bond to another block: its share of the stable time step's spring term.
double spring_stiffness(const ordinary::Block& g, std::size_t j, double w,
                        const ordinary::Bond& b) {
  return g.pairs->c_of(g.own, g.bk[j]) * w * g.V[j] / b.r0;
}
}  // namespace

CorrespondenceMaterial::NodeEnergy CorrespondenceMaterial::node_energy(const Eval& e, std::size_t i,
                                                                       bool with_marked) const {
  const ordinary::Block& g = e.g;
  // The step's displacement increment of bond i -> j, tau (v_j - v_i) (v the mid-step velocity
  // during a force evaluation; tau = 0 at the first).
  auto increment = [&](std::size_t j, double* d) {
    for (int c = 0; c < 3; ++c) d[c] = e.tau * (e.vel[3 * j + c] - e.vel[3 * i + c]);
  };
  Sums s;
  double dN[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0};  // sum q d (x) xi
  NodeEnergy out;
  double all = 0, kept = 0, stiff = 0;
  auto in_set = [&](std::uint64_t k) { return g.intact[k] && (with_marked || g.intact[k] != 2); };
  for (std::uint64_t k = g.off[i]; k < g.off[i + 1]; ++k) {
    const std::size_t j = g.nb[k];
    all += g.V[j];
    if (!in_set(k)) continue;
    kept += g.V[j];
    const double w = g.weight(k);
    if (!g.same(j)) {
      const ordinary::Bond b = g.at(i, j);
      out.W += ordinary::spring_energy(g, j, w, b);
      out.dW += 0.5 * ordinary::spring_force(g, j, w, b) *
                ordinary::extension_increment(e.vel, e.tau, i, j, b) * g.V[j];
      stiff += spring_stiffness(g, j, w, b);
      continue;
    }
    double xi[3], eta[3], d[3];
    bond_vectors(g.X, g.U, i, j, xi, eta);
    s.add(w * g.V[j], xi, eta);
    increment(j, d);
    const double q = w * g.V[j];
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) dN[3 * r + c] += q * d[r] * xi[c];
  }
  Mat3 Kinv, H;
  classical::Response r;
  // The family before this evaluation's breaks had the committed failure, the one after has
  // this evaluation's: a failed node carries no classical stress.
  const bool failed = with_marked ? e.failure_now[i] != 0 : e.failure[i] != 0;
  if (unstressed(s, all, kept, stiff, e.tau, Kinv, H) == 0 && !failed &&
      respond(e, i, H, r, false)) {
    out.W += r.W;
    // P : dH, dH = dN K^-1: the work of the node's classical force over the increment.
    const Mat3 dH =
        classical::mul(Mat3{{dN[0], dN[1], dN[2], dN[3], dN[4], dN[5], dN[6], dN[7], dN[8]}}, Kinv);
    for (int c = 0; c < 9; ++c) out.dW += r.P.a[c] * dH.a[c];
  } else {
    H = Mat3{{0, 0, 0, 0, 0, 0, 0, 0, 0}};  // as pass 1 takes it
  }
  double zem = 0, dzem = 0;
  if (control_ != Control::None)
    for (std::uint64_t k = g.off[i]; k < g.off[i + 1]; ++k) {
      if (!in_set(k) || !g.same(g.nb[k])) continue;
      const std::size_t j = g.nb[k];
      double xi[3], eta[3], d[3];
      bond_vectors(g.X, g.U, i, j, xi, eta);
      increment(j, d);
      double z[3] = {eta[0], eta[1], eta[2]};
      matvec_add(H.a, xi, -1.0, z);
      const double q = g.weight(k) * g.V[j];
      if (control_ == Control::Silling) {
        // d(q |z|^2 / 2) = q z . d: F is the least-squares fit, sum q z (x) xi = 0.
        zem += q * dot3(z, z);
        dzem += q * dot3(z, d);
      } else {
        // The work of the node's share of the hourglass force, q k (z . y)/(|xi||y|) y.
        const double y[3] = {xi[0] + eta[0], xi[1] + eta[1], xi[2] + eta[2]};
        const double zy = dot3(z, y), ry = std::sqrt(dot3(xi, xi) * dot3(y, y));
        zem += q * zy * zy / ry;
        dzem += q * zy * dot3(y, d) / ry;
      }
    }
  out.W += 0.5 * k_zem_ * zem;
  out.dW += k_zem_ * dzem;
  return out;
}

void CorrespondenceMaterial::compute_forces(Model& m, const BlockInfo& blk, const BondPairs& pairs,
                                            const ForceCall& call, int pass) const {
  const bool energy = call.energy;
  Eval e;
  e.g = ordinary::block_of(m, blk, pairs, call.hold_bonds ? kNoFailure : s0_, 0.0, kappa_, 0.0);
  const ordinary::Block& g = e.g;
  e.hold = call.hold_bonds;
  e.failure = failure_->next.data();
  e.failure_now = failure_->read();
  e.tau = m.step_dt;
  e.vel = m.v.data();
  e.shape = shape_->now.data();
  e.force = force_->now.data();
  e.defgrad = defgrad_ ? defgrad_->now.data() : nullptr;
  e.cp_now = cp_ ? cp_->read() : nullptr;
  e.eq_now = eqps_ ? eqps_->read() : nullptr;
  e.wk_now = work_ ? work_->read() : nullptr;
  e.sz_now = stretch_z_ ? stretch_z_->read() : nullptr;
  e.dm_now = jh2_damage_ ? jh2_damage_->read() : nullptr;
  e.cp_next = cp_ ? cp_->write() : nullptr;
  e.eq_next = eqps_ ? eqps_->write() : nullptr;
  e.wk_next = work_ ? work_->write() : nullptr;
  e.sz_next = stretch_z_ ? stretch_z_->write() : nullptr;
  e.dm_next = jh2_damage_ ? jh2_damage_->write() : nullptr;

  if (pass == 0) {
    // Bonds past their critical stretch are marked 2 (broken in pass 1, where their energy is
    // counted); K^-1 and H over the rest; the node's failure.
    const bool stretch_test = std::isfinite(g.s0) || pairs.mixed(g.own);
    const double* fail_now = failure_->read();
    double* fail_next = failure_->write();
#pragma omp parallel for schedule(static)
    for (std::size_t i = g.begin; i < g.end; ++i) {
      Sums s;
      double all = 0, kept = 0, stiff = 0;
      for (std::uint64_t k = g.off[i]; k < g.off[i + 1]; ++k) {
        const std::size_t j = g.nb[k];
        all += g.V[j];
        if (!g.intact[k]) continue;
        if (stretch_test && g.intact[k] != kBondNoFail) {
          const ordinary::Bond b = g.at(i, j);
          const double s0 =
              strength_.empty() || !g.same(j)
                  ? g.s0_to(j)
                  : g.s0 * std::min(strength_[i - strength_base_], strength_[j - strength_base_]);
          const double ep =
              dp_ && g.same(j) ? classical::dp_plastic_stretch(e.cp_now, i, j, g.X) : 0;
          if (!(b.e - ep * b.r0 <= s0 * b.r0)) {
            g.intact[k] = 2;
            continue;
          }
        }
        kept += g.V[j];
        if (!g.same(j)) {
          stiff += spring_stiffness(g, j, g.weight(k), g.at(i, j));
          continue;
        }
        double xi[3], eta[3];
        bond_vectors(g.X, g.U, i, j, xi, eta);
        s.add(g.weight(k) * g.V[j], xi, eta);
      }
      Mat3 Kinv, H;
      const int why = unstressed(s, all, kept, stiff, e.tau, Kinv, H);
      double reason = fail_now[i];
      if (reason == 0 && !e.hold) {
        const bool admissible = plastic_ ? classical::j2_admissible(plane_, H)
                                         : classical::svk_admissible(svk_, plane_, H);
        if (why == 1)
          reason = 1;
        else if (!admissible)
          reason = 2;
        else if (why != 0)
          reason = why;
      }
      fail_next[i] = reason;
      double* sh = e.shape + 19 * i;
      for (int c = 0; c < 9; ++c) {
        sh[c] = Kinv.a[c];
        sh[9 + c] = H.a[c];
      }
      sh[18] = why == 0 ? 1.0 : 0.0;
    }
    return;
  }

  if (pass == 1) {
    double* stress = stress_->write();
    double* vm = von_mises_->write();
#pragma omp parallel for schedule(static)
    for (std::size_t i = g.begin; i < g.end; ++i) {
      const bool fails = e.failure[i] != 0;
      bool any = false;
      for (std::uint64_t k = g.off[i]; k < g.off[i + 1]; ++k) {
        if (!g.intact[k]) continue;
        if (g.intact[k] == 2) {
          any = true;
          continue;
        }
        const std::size_t j = g.nb[k];
        if (g.intact[k] == kBondIntact && !e.hold && g.same(j) && (fails || e.failure[j] != 0)) {
          g.intact[k] = 2;
          any = true;
        }
      }
      double* sh = e.shape + 19 * i;
      if (any) {
        // W with the broken bonds less W without them, less half the work that the change of
        // the node's forces does over the step's increments (velocity Verlet's second half-kick
        // takes the forces without them; docs/theory.md).
        const NodeEnergy before = node_energy(e, i, true), after = node_energy(e, i, false);
        g.D[i] += before.W - after.W - 0.5 * (before.dW - after.dW);
        Sums s;
        double all = 0, kept = 0, stiff = 0;
        for (std::uint64_t k = g.off[i]; k < g.off[i + 1]; ++k) {
          if (g.intact[k] == 2) g.intact[k] = kBondBroken;
          const std::size_t j = g.nb[k];
          all += g.V[j];
          if (!g.intact[k]) continue;
          kept += g.V[j];
          if (!g.same(j)) {
            stiff += spring_stiffness(g, j, g.weight(k), g.at(i, j));
            continue;
          }
          double xi[3], eta[3];
          bond_vectors(g.X, g.U, i, j, xi, eta);
          s.add(g.weight(k) * g.V[j], xi, eta);
        }
        Mat3 Kinv, H;
        const bool ok = unstressed(s, all, kept, stiff, e.tau, Kinv, H) == 0;
        for (int c = 0; c < 9; ++c) {
          sh[c] = Kinv.a[c];
          sh[9 + c] = H.a[c];
        }
        sh[18] = ok ? 1.0 : 0.0;
      }
      Mat3 Kinv, H;
      for (int c = 0; c < 9; ++c) {
        Kinv.a[c] = sh[c];
        H.a[c] = sh[9 + c];
      }
      classical::Response r;
      const bool ok = sh[18] != 0 && !fails && respond(e, i, H, r, true);
      if (!ok) {
        // No classical stress; the control (of bonds that stay: no-fail, or held) sees F = I.
        for (int c = 0; c < 9; ++c) H.a[c] = sh[9 + c] = 0.0;
        if (plastic_) {
          for (int c = 0, w = additive() ? 12 : 6; c < w; ++c)
            e.cp_next[w * i + c] = e.cp_now[w * i + c];
          e.eq_next[i] = e.eq_now[i];
          e.wk_next[i] = e.wk_now[i];
          if (e.sz_next) e.sz_next[i] = e.sz_now[i];
          if (e.dm_next) e.dm_next[i] = e.dm_now[i];
        }
      }
      double* B = e.force + 9 * i;
      if (ok) {
        const Mat3 A = classical::mul(r.P, Kinv);
        for (int c = 0; c < 9; ++c) B[c] = A.a[c];
      } else {
        for (int c = 0; c < 9; ++c) B[c] = 0;
      }
      if (control_ == Control::Silling)
        for (int c = 0; c < 9; ++c) B[c] -= k_zem_ * H.a[c];
      if (e.defgrad)
        for (int c = 0; c < 9; ++c) e.defgrad[9 * i + c] = H.a[c];
      if (energy) {
        g.W[i] = ok ? r.W : 0.0;
        for (int c = 0; c < 6; ++c) stress[6 * i + c] = ok ? r.sigma.v[c] : 0.0;
        vm[i] = ok ? classical::von_mises(r.sigma) : 0.0;
      }
    }
    return;
  }

  // Pass 2: forces. Silling: f_i = B_i sum q xi + sum_j q B_j xi + 2k sum q eta (B = A - k H,
  // z = eta - H xi); otherwise f_i = A_i sum q xi + sum_j q A_j xi (+ Peridigm's hourglass force).
  const double* Bt = e.force;
  const double two_k = control_ == Control::Silling ? 2.0 * k_zem_ : 0.0;
#pragma omp parallel for schedule(static)
  for (std::size_t i = g.begin; i < g.end; ++i) {
    double f[3] = {0, 0, 0}, sxi[3] = {0, 0, 0}, seta[3] = {0, 0, 0};
    double zem = 0, springs = 0;
    const double* Hi = e.shape + 19 * i + 9;
    for (std::uint64_t k = g.off[i]; k < g.off[i + 1]; ++k) {
      if (!g.intact[k]) continue;
      const std::size_t j = g.nb[k];
      const double w = g.weight(k);
      if (!g.same(j)) {
        const ordinary::Bond b = g.at(i, j);
        const double h = ordinary::spring_force(g, j, w, b) * g.V[j] / b.r;
        f[0] += h * b.ex;
        f[1] += h * b.ey;
        f[2] += h * b.ez;
        if (energy) springs += ordinary::spring_energy(g, j, w, b);
        continue;
      }
      double xi[3], eta[3];
      bond_vectors(g.X, g.U, i, j, xi, eta);
      const double q = w * g.V[j];
      matvec_add(Bt + 9 * j, xi, q, f);
      for (int d = 0; d < 3; ++d) {
        sxi[d] += q * xi[d];
        seta[d] += q * eta[d];
      }
      if (control_ == Control::Peridigm) {
        // T^hg_ij - T^hg_ji = k [((z_i + z_j) . y)/(|xi| |y|)] y, z_i + z_j = 2 eta - (H_i + H_j)
        // xi.
        const double y[3] = {xi[0] + eta[0], xi[1] + eta[1], xi[2] + eta[2]};
        double z2[3] = {2.0 * eta[0], 2.0 * eta[1], 2.0 * eta[2]};
        matvec_add(Hi, xi, -1.0, z2);
        matvec_add(e.defgrad + 9 * j, xi, -1.0, z2);
        const double ry = std::sqrt(dot3(xi, xi) * dot3(y, y));
        const double h = q * k_zem_ * dot3(z2, y) / ry;
        for (int d = 0; d < 3; ++d) f[d] += h * y[d];
        if (energy) {
          double z[3] = {eta[0], eta[1], eta[2]};
          matvec_add(Hi, xi, -1.0, z);
          const double zy = dot3(z, y);
          zem += q * zy * zy / ry;
        }
      } else if (energy && control_ == Control::Silling) {
        double z[3] = {eta[0], eta[1], eta[2]};
        matvec_add(Hi, xi, -1.0, z);
        zem += q * dot3(z, z);
      }
    }
    matvec_add(Bt + 9 * i, sxi, 1.0, f);
    for (int d = 0; d < 3; ++d) g.F[3 * i + d] = f[d] + two_k * seta[d];
    if (energy) g.W[i] += 0.5 * k_zem_ * zem + springs;
  }
}

}  // namespace peridot
