// JH-2, the Johnson-Holmquist ceramic model (material/jh2.hpp), at a material point and in a
// correspondence body, with the AD995 set of shared/REFERENCE.md (T = 262 MPa is not in that
// set: the value recalled for CoorsTek's AD-995 tensile strength, not confirmed here): under a
// pressure P the deviatoric stress saturates at the intact curve sigma_HEL A (P* + T*)^N; damage
// grows as the plastic strain over D1 (P* + T*)^D2; once D = 1 the fractured curve sigma_HEL min(B
// P*^M, SFMAX) holds; with P* + T* <= 0 the material carries its pressure and no deviatoric stress;
// in a correspondence body driven along the same path the stress follows the curve and the work of
// the forces is the stored energy plus the plastic work; the same bits on one and two threads.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "../support.hpp"
#include "peridot/material/jh2.hpp"
#include "peridot/solver/explicit.hpp"

using namespace peridot;
using classical::Mat3;

namespace {

// AD995 (REFERENCE.md, "JH-2 for AD995"): G 152 GPa, K1 220.24 GPa, HEL 19 GPa as printed.
constexpr double kK = 220.24e9, kG = 152e9, kHel = 19e9, kPhel = 1.46e9, kT = 0.262e9;
constexpr double kA = 0.93, kN = 0.6, kB = 0.31, kM = 0.6, kSfmax = 0.2, kD1 = 0.005, kD2 = 1;
constexpr double kSigmaHel = 1.5 * (kHel - kPhel);

classical::Jh2Params ad995() {
  return {kK, kG, kSigmaHel, kPhel, kA, kN, kB, kM, kSfmax, kD1, kD2, kT};
}

// The curves written out here, apart from the model's code.
double intact(double P) {
  const double x = P / kPhel + kT / kPhel;
  return x > 0 ? kSigmaHel * kA * std::pow(x, kN) : 0.0;
}
double fractured(double P) {
  return P > 0 ? kSigmaHel * std::min(kB * std::pow(P / kPhel, kM), kSfmax) : 0.0;
}
double fracture_strain(double P) {
  return kD1 * std::pow(P / kPhel + kT / kPhel, kD2);
}

// J at the EOS pressure P = K1 (1/J - 1).
double volume_at(double P) {
  return 1 / (1 + P / kK);
}

// F = J^(1/3) diag(e^d, e^(-d/2), e^(-d/2)), J = volume_at(P): the pressure P throughout, and
// the deviator q_elastic(P, d) while elastic (E_p deviatoric).
Mat3 path(double P, double d) {
  const double c = std::cbrt(volume_at(P));
  return {
      {c * std::exp(d) - 1, 0, 0, 0, c * std::exp(-d / 2) - 1, 0, 0, 0, c * std::exp(-d / 2) - 1}};
}
double q_elastic(double P, double d) {
  // s = 2 G dev(E), E_xx - E_yy = J^(2/3) (e^(2d) - e^(-d))/2.
  return kG * std::pow(volume_at(P), 2.0 / 3.0) * (std::exp(2 * d) - std::exp(-d));
}

// The model's q (of s = S - K1 (J - 1) C^-1, S = F^-1 P) and p = K1 (1/J - 1).
void q_and_p(const Mat3& H, const classical::Response& r, double& q, double& p) {
  Mat3 F = H;
  for (int d = 0; d < 3; ++d) F(d, d) += 1;
  const double J = classical::det(F);
  const Mat3 Fi = classical::inverse(F, J);
  Mat3 S = classical::mul(Fi, r.P);
  const Mat3 Ci = classical::mul_t(Fi, Fi);
  for (int k = 0; k < 9; ++k) S.a[k] -= kK * (J - 1) * Ci.a[k];
  p = kK * (1 / J - 1);
  const double a = S(0, 0) - S(1, 1), b = S(1, 1) - S(2, 2), c = S(2, 2) - S(0, 0);
  q = std::sqrt(0.5 * (a * a + b * b + c * c) +
                3 * (S(0, 1) * S(0, 1) + S(1, 2) * S(1, 2) + S(0, 2) * S(0, 2)));
  EXPECT_LT(std::abs(S(0, 0) + S(1, 1) + S(2, 2)), 1e-9 * (q + kT));  // s is a deviator
}

}  // namespace

TEST(Jh2, UnderPressureTheDeviatorSaturatesAtTheIntactCurve) {
  // D1 made huge, so that D stays ~0: q rises elastically (3 G d) to sigma_HEL A (P* + T*)^N
  // and stays there under further deviatoric strain, at the pressure of J.
  classical::Jh2Params p = ad995();
  p.D1 = 1e12;
  for (double P : {0.0, 0.5e9, 1.46e9, 3e9, 6e9}) {
    const double qi = intact(P), dd = qi / (3 * kG) / 50;
    classical::PlasticState st, next;
    classical::Response r;
    double q = 0, pr = 0, first = 0;
    for (int k = 1; k <= 100; ++k) {
      const Mat3 H = path(P, k * dd);
      ASSERT_TRUE(classical::jh2(p, classical::Plane::None, H, st, next, r));
      st = next;
      q_and_p(H, r, q, pr);
      if (q_elastic(P, k * dd) <= qi) {
        EXPECT_EQ(st.alpha, 0.0) << P << " " << k;  // elastic below the curve
        EXPECT_NEAR(q, q_elastic(P, k * dd), 1e-9 * qi);
      } else if (first == 0) {
        first = q;
      }
    }
    std::printf(
        "P %.4g GPa: q %.6g GPa at 2x the yield strain (intact curve %.6g), p %.6g GPa, "
        "alpha %.4g\n",
        P / 1e9, q / 1e9, qi / 1e9, pr / 1e9, st.alpha);
    EXPECT_NEAR(first / qi, 1.0, 1e-9) << P;
    EXPECT_NEAR(q / qi, 1.0, 1e-9) << P;
    EXPECT_NEAR(pr, P, 1e-9 * kK);
    EXPECT_GT(st.alpha, 0.9 * 50 * dd);
    EXPECT_LT(st.damage, 1e-9);
  }
  // The pressure dependence: stronger with pressure.
  EXPECT_GT(intact(3e9), 1.5 * intact(0.5e9));
}

TEST(Jh2, DamageGrowsWithPlasticStrainThenTheFracturedCurveHolds) {
  // At fixed pressure: D = alpha / (D1 (P* + T*)^D2) until 1; each step's q is the flow stress
  // at the previous step's D; once D = 1, q is the fractured curve: B P*^M below SFMAX
  // (P = 0.5 GPa), SFMAX above it (P = 3 GPa). With AD995's D1 = 0.005 the softening releases
  // more elastic strain than eps_f (sigma_HEL (sigma*_i - sigma*_f) > 3 mu eps_f), so D runs
  // to 1 within two steps of yield; with D1 = 0.1 it grows over tens of steps.
  for (double d1 : {kD1, 0.1}) {
    classical::Jh2Params p = ad995();
    p.D1 = d1;
    for (double P : {0.5e9, 3e9}) {
      const double qi = intact(P), qf = fractured(P);
      const double ef = fracture_strain(P) * d1 / kD1;
      const double dd = qi / (3 * kG) / 50;
      classical::PlasticState st, next;
      classical::Response r;
      double q = 0, pr = 0, worst = 0, worst_d = 0;
      int first = 0, steps_to_one = 0;
      for (int k = 1; k <= 300; ++k) {
        const Mat3 H = path(P, k * dd);
        const double d_before = st.damage;
        classical::jh2(p, classical::Plane::None, H, st, next, r);
        st = next;
        q_and_p(H, r, q, pr);
        if (st.alpha > 0) {
          if (first == 0) first = k;
          worst = std::max(worst, std::abs(q - (qi - d_before * (qi - qf))) / qi);
          worst_d = std::max(worst_d, std::abs(st.damage - std::min(1.0, st.alpha / ef)));
        }
        if (steps_to_one == 0 && st.damage == 1.0) steps_to_one = k;
      }
      std::printf(
          "D1 %g, P %.4g GPa: intact %.6g, fractured %.6g GPa (%s), eps_f %.4g; yield at "
          "step %d, D = 1 at step %d (alpha %.4g), final q %.6g GPa; worst |q - flow "
          "stress(D_n)| %.2e of intact, |D - alpha/eps_f| %.2e\n",
          d1, P / 1e9, qi / 1e9, qf / 1e9, P < 1e9 ? "B P*^M" : "SFMAX", ef, first, steps_to_one,
          st.alpha, q / 1e9, worst, worst_d);
      EXPECT_LT(worst, 1e-9);
      EXPECT_LT(worst_d, 1e-9);
      EXPECT_GT(q_elastic(P, first * dd), qi);  // first yield where the trial reaches the curve
      EXPECT_LE(q_elastic(P, (first - 1) * dd), qi);
      if (d1 == kD1) {
        EXPECT_LE(steps_to_one, first + 2);
      } else {
        EXPECT_GT(steps_to_one, first + 20);
      }
      EXPECT_EQ(st.damage, 1.0);
      EXPECT_NEAR(q / qf, 1.0, 1e-9) << P;
      EXPECT_NEAR(pr, P, 1e-9 * kK);
      EXPECT_LT(qf, 0.6 * qi);  // fracturing weakens it
      if (P < 1e9) {
        EXPECT_LT(qf, kSfmax * kSigmaHel);
      } else {
        EXPECT_EQ(qf, kSfmax * kSigmaHel);
      }
    }
  }
}

TEST(Jh2, TensionBeyondTCarriesNoDeviatoricStress) {
  // Hydrostatic tension beyond T (P* + T* < 0): any deviatoric strain is plastic, q = 0, D = 1
  // at once; the pressure stays the elastic K1 mu. Just inside T the strength is small and
  // positive.
  const classical::Jh2Params p = ad995();
  {
    const double J = volume_at(-1.5 * kT), U = kK * (J - 1 - std::log(J));
    classical::PlasticState st, next;
    classical::Response r;
    double q = 0, pr = 0;
    for (int k = 1; k <= 10; ++k) {
      const Mat3 H = path(-1.5 * kT, k * 1e-4);
      classical::jh2(p, classical::Plane::None, H, st, next, r);
      st = next;
      q_and_p(H, r, q, pr);
      EXPECT_LT(q, 1e-9 * kT) << k;
    }
    std::printf(
        "p = -1.5 T: q %.3g Pa, p %.6g MPa, D %g, alpha %.4g, W %.4g J/m^3 (K1 (J - 1 - ln J) "
        "%.4g)\n",
        q, pr / 1e6, st.damage, st.alpha, r.W, U);
    EXPECT_EQ(st.damage, 1.0);
    EXPECT_NEAR(st.alpha, 10 * 1e-4, 1e-5);  // all of the deviatoric strain (its Green measure)
    EXPECT_NEAR(pr, -1.5 * kT, 1e-9 * kT);
    EXPECT_NEAR(r.W, U, 1e-9 * r.W);  // no deviatoric energy
  }
  {
    // p = -0.9 T: sigma_i = sigma_HEL A (0.1 T*)^N
    classical::PlasticState st, next;
    classical::Response r;
    double q = 0, pr = 0;
    const double qi = intact(-0.9 * kT);
    const Mat3 H = path(-0.9 * kT, 2 * qi / (3 * kG));
    classical::jh2(p, classical::Plane::None, H, st, next, r);
    q_and_p(H, r, q, pr);
    std::printf("p = -0.9 T: q %.6g MPa (intact curve %.6g MPa)\n", q / 1e6, qi / 1e6);
    EXPECT_GT(qi, 0.0);
    EXPECT_NEAR(q / qi, 1.0, 1e-9);
  }
}

TEST(Jh2, CorrespondenceBodyFollowsTheCurveAndItsWorkIsEnergyPlusPlasticWork) {
  // A correspondence block (6^3 nodes) of AD995 (jh2) driven through the affine path above:
  // compression to P = 2 GPa, then a deviatoric strain to 3 times the intact yield strain, in 100
  // and 200 committed steps. Every node's F is the path's (exact on affine motion). The
  // nodes' S (from the stress output and F) follow the model's curve at each node's D: the intact
  // curve at first yield, the fractured one at the end; and the work of the internal forces
  // (trapezoidal) equals the strain energy plus the plastic work, to the rule's second order.
  const std::string deck = fmt::format(
      "discretization: {{spacing: 1.0e-3, horizon_factor: 3.015}}\n"
      "blocks: [{{name: b, material: m, shape: {{box: {{min: [0, 0, 0], max: [0.006, 0.006, "
      "0.006]}}}}}}]\n"
      "materials: {{m: {{model: correspondence, density: 3900, bulk_modulus: {}, shear_modulus: "
      "{}, classical: {{model: jh2, hugoniot_elastic_limit: {}, hel_pressure: {}, "
      "hydrostatic_tensile_strength: {}, intact_coefficient: {}, intact_exponent: {}, "
      "fractured_coefficient: {}, fractured_exponent: {}, fractured_strength_max: {}, "
      "damage_coefficient: {}, damage_exponent: {}}}}}}}\n"
      "solver: {{final_time: 1.0e-6}}\n",
      kK, kG, kHel, kPhel, kT, kA, kN, kB, kM, kSfmax, kD1, kD2);
  const double P = 2e9, d_max = 3 * intact(P) / (3 * kG);
  double err[2], work_total = 0, wp_total = 0;
  for (int fine = 0; fine < 2; ++fine) {
    auto prob = test::problem_from_yaml(deck);
    Model& m = prob->model;
    const std::size_t n = m.num_nodes;
    const int steps = 100 * (1 + fine);
    auto H_at = [&](int k) {
      // The first fifth of the steps compresses, the rest adds the deviator.
      const double s = static_cast<double>(k) / steps;
      return s < 0.2 ? path(P * s / 0.2, 0) : path(P, d_max * (s - 0.2) / 0.8);
    };
    std::vector<double> f_old(3 * n, 0.0), u_old(3 * n, 0.0);
    double work = 0, q_first = 0, d_first = -1;
    Mat3 H;
    for (int k = 1; k <= steps; ++k) {
      H = H_at(k);
      for (std::size_t i = 0; i < n; ++i)
        for (int r = 0; r < 3; ++r)
          m.u[3 * i + r] =
              H(r, 0) * m.x[3 * i] + H(r, 1) * m.x[3 * i + 1] + H(r, 2) * m.x[3 * i + 2];
      prob->compute_forces(true, nullptr);
      for (std::size_t i = 0; i < 3 * n; ++i)
        work -= 0.5 * (f_old[i] + m.f[i]) * m.volume[i / 3] * (m.u[i] - u_old[i]);
      f_old = m.f;
      u_old = m.u;
      const double d_before = m.state.find("jh2_damage", 0)->read()[0];
      m.state.commit();
      const double* eq = m.state.find("plastic_strain", 0)->read();
      if (d_first < 0 && eq[0] > 0) {
        // The first plastic step (committed): q = the intact curve (D was 0 before it).
        const double* sg = m.state.find("stress", 0)->read();
        classical::Response r;
        Mat3 F = H;
        for (int d = 0; d < 3; ++d) F(d, d) += 1;
        const double J = classical::det(F);
        const Mat3 sig = {{sg[0], sg[3], sg[5], sg[3], sg[1], sg[4], sg[5], sg[4], sg[2]}};
        const Mat3 Finv = classical::inverse(F, J);
        // P = J sigma F^-T.
        const Mat3 Pk = classical::mul_t(sig, Finv);
        for (int c = 0; c < 9; ++c) r.P.a[c] = J * Pk.a[c];
        double pr = 0;
        q_and_p(H, r, q_first, pr);
        d_first = d_before;
      }
    }
    const double* dm = m.state.find("jh2_damage", 0)->read();
    const double* sg = m.state.find("stress", 0)->read();
    Mat3 F = H;
    for (int d = 0; d < 3; ++d) F(d, d) += 1;
    const double J = classical::det(F);
    const Mat3 Finv = classical::inverse(F, J);
    double worst_end = 0, dmin = 1;
    for (std::size_t i = 0; i < n; ++i) {
      const double* s = sg + 6 * i;
      const Mat3 sig = {{s[0], s[3], s[5], s[3], s[1], s[4], s[5], s[4], s[2]}};
      classical::Response r;
      const Mat3 Pk = classical::mul_t(sig, Finv);
      for (int c = 0; c < 9; ++c) r.P.a[c] = J * Pk.a[c];
      double q = 0, pr = 0;
      q_and_p(H, r, q, pr);
      worst_end = std::max(worst_end, std::abs(q - fractured(pr)) / fractured(P));
      dmin = std::min(dmin, dm[i]);
    }
    const double stored = strain_energy(m), wp = dissipated_energy(m);
    err[fine] = std::abs(work - stored - wp) / work;
    work_total = work;
    wp_total = wp;
    std::printf(
        "%d steps: first yield q %.6g GPa (intact curve %.6g, D %g); at the end D >= %g, "
        "worst |q - fractured curve| %.2e of it; work %.6e J = strain %.6e + plastic "
        "%.6e J (relative error %.2e)\n",
        steps, q_first / 1e9, intact(P) / 1e9, d_first, dmin, worst_end, work, stored, wp,
        err[fine]);
    EXPECT_EQ(d_first, 0.0);
    EXPECT_NEAR(q_first / intact(P), 1.0, 1e-9);
    EXPECT_EQ(dmin, 1.0);
    EXPECT_LT(worst_end, 1e-6);
  }
  EXPECT_GT(wp_total, 0.3 * work_total);
  EXPECT_LT(err[1], 2e-3);
  EXPECT_GT(err[0] / err[1], 3.0);  // second order
}

TEST(Jh2, SameBitsOnOneAndTwoThreads) {
  // The free plate of the material-interface tests (3D), a jh2 correspondence block with a low
  // HEL (sigma_HEL 0.3 GPa, so that it yields, fractures and flows at the plate's speeds), bonds
  // breaking at a critical stretch of 1e-3 and a pre-crack: 40 steps on 1 and 2 threads give
  // the same bits in u, v, f, the bonds and every state array (jh2_damage included).
  const std::string deck =
      test::free_plate_deck(
          fmt::format("{{model: correspondence, density: 3900, bulk_modulus: {}, shear_modulus: "
                      "{}, classical: {{model: jh2, hugoniot_elastic_limit: 0.3e9, hel_pressure: "
                      "0.1e9, hydrostatic_tensile_strength: 0.05e9, intact_coefficient: {}, "
                      "intact_exponent: {}, fractured_coefficient: {}, fractured_exponent: {}, "
                      "fractured_strength_max: {}, damage_coefficient: {}, damage_exponent: {}}}, "
                      "failure: {{critical_stretch: 1.0e-3}}}}",
                      kK, kG, kA, kN, kB, kM, kSfmax, kD1, kD2),
          4, 3) +
      "precracks: [{rectangle: {corner: [0.012, 0.004, -1], edge1: [0.006, 0, 0], edge2: "
      "[0, 0, 3]}}]\n";
  const std::vector<Model> runs = test::explicit_runs_on_threads(deck, {1, 2}, 40);
  const Model &a = runs[0], &b = runs[1];
  auto same = [](const auto& x, const auto& y) {
    return x.size() == y.size() && std::memcmp(x.data(), y.data(), x.size() * sizeof(x[0])) == 0;
  };
  std::size_t broken = 0, yielded = 0, damaged = 0;
  for (std::size_t k = 0; k < a.num_bonds(); ++k) broken += !a.intact[k];
  const double* eq = a.state.find("plastic_strain", 0)->read();
  const double* dm = a.state.find("jh2_damage", 0)->read();
  for (std::size_t i = 0; i < a.num_nodes; ++i) {
    yielded += eq[i] > 0;
    damaged += dm[i] > 0.5;
  }
  std::printf("broken bonds %zu, nodes yielded %zu, with D > 0.5 %zu of %zu\n", broken, yielded,
              damaged, a.num_nodes);
  EXPECT_GT(broken, a.precracked_bonds);
  EXPECT_GT(yielded, 10u);
  EXPECT_GT(damaged, 0u);
  EXPECT_TRUE(same(a.u, b.u));
  EXPECT_TRUE(same(a.v, b.v));
  EXPECT_TRUE(same(a.f, b.f));
  EXPECT_TRUE(same(a.intact, b.intact));
  EXPECT_TRUE(same(a.dissipated, b.dissipated));
  ASSERT_EQ(a.state.size(), b.state.size());
  for (std::size_t k = 0; k < a.state.size(); ++k)
    EXPECT_TRUE(same(a.state[k].now, b.state[k].now)) << a.state[k].field.name;
}
