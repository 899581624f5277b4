#include "peridot/material/jh2.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace peridot::classical {

double jh2_intact(const Jh2Params& p, double pstar) {
  const double x = pstar + p.T / p.p_hel;
  return x > 0 ? p.A * std::pow(x, p.N) : 0.0;
}

double jh2_fractured(const Jh2Params& p, double pstar) {
  return pstar > 0 ? std::min(p.B * std::pow(pstar, p.M), p.sfmax) : 0.0;
}

double jh2_flow_stress(const Jh2Params& p, double pr, double D) {
  const double ps = pr / p.p_hel;
  const double si = jh2_intact(p, ps);
  return p.sigma_hel * (si - D * (si - jh2_fractured(p, ps)));
}

double jh2_fracture_strain(const Jh2Params& p, double pr) {
  const double x = (pr + p.T) / p.p_hel;
  return x > 0 ? p.D1 * std::pow(x, p.D2) : 0.0;
}

namespace {

// The deck's keys with what each is, for the missing-key error.
struct Key {
  const char* name;
  const char* what;
};
constexpr Key kKeys[] = {
    {"hugoniot_elastic_limit", "the Hugoniot elastic limit HEL, Pa"},
    {"hel_pressure", "the pressure at the HEL, P_HEL, Pa"},
    {"hydrostatic_tensile_strength", "the hydrostatic tensile strength T, Pa"},
    {"intact_coefficient", "A of the intact strength A (P* + T*)^N"},
    {"intact_exponent", "N of the intact strength A (P* + T*)^N"},
    {"fractured_coefficient", "B of the fractured strength B P*^M"},
    {"fractured_exponent", "M of the fractured strength B P*^M"},
    {"fractured_strength_max", "SFMAX, the cap on the normalised fractured strength"},
    {"damage_coefficient", "D1 of the fracture strain D1 (P* + T*)^D2"},
    {"damage_exponent", "D2 of the fracture strain D1 (P* + T*)^D2"},
};

}  // namespace

Jh2Params jh2_from_deck(const ParamValues& t, double K, double mu, Plane plane) {
  for (const Key& k : kKeys)
    if (!t.has(k.name))
      t.fail(k.name, fmt::format("required key is missing: classical model jh2 needs {} ({})",
                                 k.name, k.what));
  if (plane == Plane::Stress)
    t.fail("model",
           "classical model jh2 is 3D or plane strain; this 2D deck is plane stress (set "
           "discretization.plane: strain)");
  const double hel = t.number("hugoniot_elastic_limit"), phel = t.number("hel_pressure");
  if (!(hel > phel))
    t.fail("hugoniot_elastic_limit",
           fmt::format("hugoniot_elastic_limit must exceed hel_pressure ({} Pa), got {} Pa: "
                       "sigma_HEL = 3/2 (HEL - P_HEL) would not be positive",
                       phel, hel));
  return {K,
          mu,
          1.5 * (hel - phel),
          phel,
          t.number("intact_coefficient"),
          t.number("intact_exponent"),
          t.number("fractured_coefficient"),
          t.number("fractured_exponent"),
          t.number("fractured_strength_max"),
          t.number("damage_coefficient"),
          t.number("damage_exponent"),
          t.number("hydrostatic_tensile_strength")};
}

bool jh2(const Jh2Params& p, Plane plane, const Mat3& H_in, const PlasticState& now,
         PlasticState& next, Response& out) {
  Mat3 H = H_in;
  if (plane != Plane::None) H(0, 2) = H(1, 2) = H(2, 0) = H(2, 1) = H(2, 2) = 0.0;
  if (!j2_admissible(Plane::None, H)) return false;
  const double jm1 = det_minus_one(H), J = 1.0 + jm1;
  // e = dev(E) - E_p, as (xx, yy, zz, xy, yz, xz), E = (H + H^T + H^T H)/2.
  auto green = [&](int r, int c) {
    return 0.5 * (H(r, c) + H(c, r) + H(0, r) * H(0, c) + H(1, r) * H(1, c) + H(2, r) * H(2, c));
  };
  const int rr[6] = {0, 1, 2, 0, 1, 0}, cc[6] = {0, 1, 2, 1, 2, 2};
  double ee[6];
  for (int k = 0; k < 6; ++k) ee[k] = green(rr[k], cc[k]);
  const double tr = ee[0] + ee[1] + ee[2];
  for (int k = 0; k < 6; ++k) ee[k] -= (k < 3 ? tr / 3.0 : 0.0) + now.t[k];
  // Trial s = 2 mu e; the pressure p = K1 mu_v, mu_v = 1/J - 1, is that of J alone.
  double s[6];
  for (int k = 0; k < 6; ++k) s[k] = 2.0 * p.mu * ee[k];
  auto norm2 = [](const double* a) {
    return a[0] * a[0] + a[1] * a[1] + a[2] * a[2] +
           2.0 * (a[3] * a[3] + a[4] * a[4] + a[5] * a[5]);
  };
  const double q_tr = std::sqrt(1.5 * norm2(s));
  const double pr = -p.K * jm1 / J;
  next = now;
  const double sy = jh2_flow_stress(p, pr, now.damage);
  if (q_tr > sy) {
    // Radial return at fixed pressure: s keeps its direction n = 3/2 s_tr/q_tr.
    const double dg = (q_tr - sy) / (3.0 * p.mu);
    const double shrink = sy / q_tr;
    double dep[6];
    for (int k = 0; k < 6; ++k) {
      dep[k] = dg * 1.5 * s[k] / q_tr;
      s[k] *= shrink;
    }
    // Plastic work (the dissipation -dW/dE_p : dE_p = s : dE_p) by the midpoint rule,
    // (s_n + s_{n+1})/2 : dE_p, s_n = 2 mu e_n.
    const double* en = now.t + 6;
    double w = 0;
    for (int k = 0; k < 6; ++k) w += (k < 3 ? 0.5 : 1.0) * (2.0 * p.mu * en[k] + s[k]) * dep[k];
    next.work = now.work + w;
    for (int k = 0; k < 6; ++k) {
      next.t[k] = now.t[k] + dep[k];
      ee[k] -= dep[k];
    }
    next.alpha = now.alpha + dg;
    const double ef = jh2_fracture_strain(p, pr);
    next.damage = ef > 0 ? std::min(1.0, now.damage + dg / ef) : 1.0;
  }
  for (int k = 0; k < 6; ++k) next.t[6 + k] = ee[k];
  // S = K1 (J - 1) C^-1 + s (K1 (J - 1) J C^-1 / J: dU/dE for U = K1 (J - 1 - ln J)),
  // P = F S, sigma = F S F^T / J = -p I + F s F^T / J, W = U + mu e:e.
  Mat3 F = H;
  F(0, 0) += 1.0;
  F(1, 1) += 1.0;
  F(2, 2) += 1.0;
  const Mat3 Finv = inverse(F, J);
  Mat3 S = mul_t(Finv, Finv);  // F^-1 F^-T = C^-1
  for (double& v : S.a) v *= p.K * jm1;
  const Mat3 sd = {{s[0], s[3], s[5], s[3], s[1], s[4], s[5], s[4], s[2]}};
  for (int k = 0; k < 9; ++k) S.a[k] += sd.a[k];
  out.P = mul(F, S);
  const Mat3 sig = mul_t(out.P, F);
  const double inv_j = 1.0 / J;
  out.sigma = {{inv_j * sig(0, 0), inv_j * sig(1, 1), inv_j * sig(2, 2), inv_j * sig(0, 1),
                inv_j * sig(1, 2), inv_j * sig(0, 2)}};
  // J - 1 - ln J = x - log1p(x), x = J - 1, by its series where it would cancel.
  const double x = jm1;
  const double u = std::abs(x) < 1e-3
                       ? x * x * (0.5 - x * (1.0 / 3.0 - x * (0.25 - x * (0.2 - x / 6.0))))
                       : x - std::log1p(x);
  out.W = p.K * u + p.mu * norm2(ee);
  return true;
}

}  // namespace peridot::classical
