// Elastic constants and the calibration of bond constants, shared by the material models.
#include <fmt/format.h>

#include <cmath>
#include <numbers>

#include "peridot/material/material.hpp"

namespace peridot {

double plane_bulk_modulus(double K, double G, const MaterialContext& ctx) {
  if (ctx.dimension == 3) return K;
  return ctx.plane_strain ? K + G / 3.0 : 9.0 * K * G / (3.0 * K + 4.0 * G);
}

double pmb_micromodulus(double kappa, Influence w, const MaterialContext& ctx) {
  if (ctx.dimension == 3)
    return 18.0 * kappa / (4.0 * std::numbers::pi * influence_moment(w, 3, ctx.horizon));
  return 8.0 * kappa /
         (2.0 * std::numbers::pi * ctx.thickness * influence_moment(w, 2, ctx.horizon));
}

double pmb_critical_stretch(double G0, double c, Influence w, const MaterialContext& ctx) {
  if (ctx.dimension == 3)
    return std::sqrt(2.0 * G0 / (std::numbers::pi * c * influence_moment(w, 4, ctx.horizon)));
  return std::sqrt(G0 / (ctx.thickness * c * influence_moment(w, 3, ctx.horizon)));
}

double critical_bond_energy(double G0, const MaterialContext& ctx) {
  if (ctx.dimension == 3) return 4.0 * G0 / (std::numbers::pi * std::pow(ctx.horizon, 4));
  return 1.5 * G0 / (ctx.thickness * std::pow(ctx.horizon, 3));
}

double critical_stretch_of(const FailureParams& failure, double c, Influence w,
                           const MaterialContext& ctx) {
  switch (failure.kind) {
    case FailureParams::Kind::None:
      return kNoFailure;
    case FailureParams::Kind::CriticalStretch:
      return failure.value;
    case FailureParams::Kind::FractureEnergy:
      return pmb_critical_stretch(failure.value, c, w, ctx);
  }
  return kNoFailure;
}

double analytic_weighted_volume(Influence w, const MaterialContext& ctx) {
  if (ctx.dimension == 3) return 4.0 * std::numbers::pi * influence_moment(w, 4, ctx.horizon);
  return ctx.thickness * 2.0 * std::numbers::pi * influence_moment(w, 3, ctx.horizon);
}

IsotropicModuli isotropic_moduli(const MaterialParams& p) {
  const int given = (p.bulk_modulus ? 1 : 0) + (p.shear_modulus ? 1 : 0) +
                    (p.youngs_modulus ? 1 : 0) + (p.poissons_ratio ? 1 : 0);
  if (given != 2)
    throw InputError(p.loc, fmt::format("model '{}' needs exactly two of bulk_modulus, "
                                        "shear_modulus, youngs_modulus and poissons_ratio (got {})",
                                        p.model, given));
  double K = 0, G = 0;
  if (p.bulk_modulus && p.shear_modulus) {
    K = *p.bulk_modulus;
    G = *p.shear_modulus;
  } else if (p.youngs_modulus && p.poissons_ratio) {
    const double E = *p.youngs_modulus, nu = *p.poissons_ratio;
    K = E / (3 * (1 - 2 * nu));
    G = E / (2 * (1 + nu));
  } else if (p.bulk_modulus && p.poissons_ratio) {
    K = *p.bulk_modulus;
    const double nu = *p.poissons_ratio;
    G = 3 * K * (1 - 2 * nu) / (2 * (1 + nu));
  } else if (p.youngs_modulus && p.shear_modulus) {
    const double E = *p.youngs_modulus;
    G = *p.shear_modulus;
    K = E * G / (3 * (3 * G - E));
  } else if (p.bulk_modulus && p.youngs_modulus) {
    K = *p.bulk_modulus;
    const double E = *p.youngs_modulus;
    G = 3 * K * E / (9 * K - E);
  } else {  // shear_modulus and poissons_ratio
    G = *p.shear_modulus;
    const double nu = *p.poissons_ratio;
    K = 2 * G * (1 + nu) / (3 * (1 - 2 * nu));
  }
  if (!(K > 0) || !(G > 0) || !std::isfinite(K) || !std::isfinite(G))
    throw InputError(p.loc, fmt::format("the elastic constants give K = {:.4g}, G = {:.4g}: both "
                                        "must be positive",
                                        K, G));
  return {K, G};
}

}  // namespace peridot
