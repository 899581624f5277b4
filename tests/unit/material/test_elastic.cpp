// material/elastic.cpp: the elastic constants and the calibration of the bond constants that
// the models share, against hand calculations for the constant influence function (I_n =
// delta^(n+1) / (n+1)) and glass-like constants E = 72 GPa, nu = 1/3 (K = 72 GPa, G = 27 GPa).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "peridot/material/material.hpp"

using namespace peridot;

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kE = 72e9, kNu = 1.0 / 3.0, kK = 72e9, kG = 27e9;
constexpr double kDelta = 1e-3, kThickness = 2e-3;

// Equal within a few roundings of the operations in either expression.
void expect_close(double got, double want) {
  EXPECT_NEAR(got, want, 1e-13 * std::abs(want)) << "got " << got << ", want " << want;
}

MaterialContext three_d() {
  MaterialContext c;
  c.horizon = kDelta;
  c.spacing = kDelta / 3;
  return c;
}
MaterialContext two_d(bool plane_strain) {
  MaterialContext c = three_d();
  c.dimension = 2;
  c.thickness = kThickness;
  c.plane_strain = plane_strain;
  return c;
}

MaterialParams given(std::optional<double> K, std::optional<double> G, std::optional<double> E,
                     std::optional<double> nu) {
  MaterialParams p;
  p.name = "glass";
  p.model = "pmb";
  p.bulk_modulus = K;
  p.shear_modulus = G;
  p.youngs_modulus = E;
  p.poissons_ratio = nu;
  p.loc.file = "deck.yaml";
  p.loc.line = 7;
  p.loc.column = 5;
  p.loc.key = "materials.glass";
  return p;
}

std::string error_of(const MaterialParams& p) {
  try {
    isotropic_moduli(p);
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InputError";
  return "";
}

}  // namespace

TEST(MaterialElastic, PlaneBulkModulusIsKIn3DAndThePlaneModulusIn2D) {
  expect_close(plane_bulk_modulus(kK, kG, three_d()), kK);
  // Plane stress: 9KG / (3K + 4G) = E / (2 (1 - nu)) = 54 GPa.
  expect_close(plane_bulk_modulus(kK, kG, two_d(false)), kE / (2 * (1 - kNu)));
  expect_close(plane_bulk_modulus(kK, kG, two_d(false)), 54e9);
  // Plane strain: K + G/3 = E / (2 (1 + nu) (1 - 2 nu)) = 81 GPa.
  expect_close(plane_bulk_modulus(kK, kG, two_d(true)), kE / (2 * (1 + kNu) * (1 - 2 * kNu)));
  expect_close(plane_bulk_modulus(kK, kG, two_d(true)), 81e9);
}

TEST(MaterialElastic, PmbMicromodulusMatchesTheClassicalFormulas) {
  // 3D: c = 18K / (pi delta^4) (Silling & Askari 2005).
  expect_close(pmb_micromodulus(kK, Influence::Constant, three_d()),
               18 * kK / (kPi * std::pow(kDelta, 4)));
  // 2D plane stress, nu = 1/3: c = 9E / (pi h delta^3).
  const MaterialContext c2 = two_d(false);
  expect_close(pmb_micromodulus(plane_bulk_modulus(kK, kG, c2), Influence::Constant, c2),
               9 * kE / (kPi * kThickness * std::pow(kDelta, 3)));
}

TEST(MaterialElastic, CriticalStretchFromTheFractureEnergy) {
  const double G0 = 3.8;
  // 3D: s0 = sqrt(5 G0 / (9 K delta)).
  const MaterialContext c3 = three_d();
  const double c = pmb_micromodulus(kK, Influence::Constant, c3);
  expect_close(pmb_critical_stretch(G0, c, Influence::Constant, c3),
               std::sqrt(5 * G0 / (9 * kK * kDelta)));
  // 2D plane stress, nu = 1/3: s0 = sqrt(4 pi G0 / (9 E delta)).
  const MaterialContext c2 = two_d(false);
  const double c2d = pmb_micromodulus(plane_bulk_modulus(kK, kG, c2), Influence::Constant, c2);
  expect_close(pmb_critical_stretch(G0, c2d, Influence::Constant, c2),
               std::sqrt(4 * kPi * G0 / (9 * kE * kDelta)));
  // A failure law: none, a given stretch, or G0 through the formula above.
  FailureParams f;
  EXPECT_EQ(critical_stretch_of(f, c, Influence::Constant, c3), kNoFailure);
  f.kind = FailureParams::Kind::CriticalStretch;
  f.value = 0.0012;
  EXPECT_EQ(critical_stretch_of(f, c, Influence::Constant, c3), 0.0012);
  f.kind = FailureParams::Kind::FractureEnergy;
  f.value = G0;
  EXPECT_EQ(critical_stretch_of(f, c, Influence::Constant, c3),
            pmb_critical_stretch(G0, c, Influence::Constant, c3));
}

TEST(MaterialElastic, CriticalBondEnergyBreaksEveryBondAcrossAPlaneWithG0) {
  const double G0 = 3.8;
  expect_close(critical_bond_energy(G0, three_d()), 4 * G0 / (kPi * std::pow(kDelta, 4)));
  expect_close(critical_bond_energy(G0, two_d(false)),
               3 * G0 / (2 * kThickness * std::pow(kDelta, 3)));
}

TEST(MaterialElastic, AnalyticWeightedVolume) {
  // m = int omega |xi|^2 dV over the family: 3D 4 pi delta^5 / 5, 2D h pi delta^4 / 2.
  expect_close(analytic_weighted_volume(Influence::Constant, three_d()),
               4 * kPi * std::pow(kDelta, 5) / 5);
  expect_close(analytic_weighted_volume(Influence::Constant, two_d(false)),
               kThickness * kPi * std::pow(kDelta, 4) / 2);
}

TEST(MaterialElastic, IsotropicModuliFromEveryPairOfConstants) {
  const struct {
    const char* pair;
    MaterialParams p;
  } cases[] = {
      {"K, G", given(kK, kG, {}, {})},   {"E, nu", given({}, {}, kE, kNu)},
      {"K, nu", given(kK, {}, {}, kNu)}, {"E, G", given({}, kG, kE, {})},
      {"K, E", given(kK, {}, kE, {})},   {"G, nu", given({}, kG, {}, kNu)},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.pair);
    const IsotropicModuli m = isotropic_moduli(c.p);
    expect_close(m.K, kK);
    expect_close(m.G, kG);
  }
}

TEST(MaterialElastic, IsotropicModuliNeedExactlyTwoConstantsGivingPositiveModuli) {
  EXPECT_EQ(error_of(given({}, {}, kE, {})),
            "deck.yaml:7:5: error: 'materials.glass': model 'pmb' needs exactly two of "
            "bulk_modulus, shear_modulus, youngs_modulus and poissons_ratio (got 1)");
  EXPECT_EQ(error_of(given(kK, kG, kE, {})),
            "deck.yaml:7:5: error: 'materials.glass': model 'pmb' needs exactly two of "
            "bulk_modulus, shear_modulus, youngs_modulus and poissons_ratio (got 3)");
  // nu = 0.5 makes K infinite; E = 4G (nu = 1) makes it negative.
  EXPECT_NE(error_of(given({}, {}, kE, 0.5)).find("both must be positive"), std::string::npos);
  EXPECT_EQ(error_of(given({}, kG, 4 * kG, {})),
            "deck.yaml:7:5: error: 'materials.glass': the elastic constants give K = -3.6e+10, "
            "G = 2.7e+10: both must be positive");
}
