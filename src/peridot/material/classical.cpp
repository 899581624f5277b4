#include "peridot/material/classical.hpp"

#include <cmath>

namespace peridot::classical {

Mat3 identity() {
  return {{1, 0, 0, 0, 1, 0, 0, 0, 1}};
}

Mat3 mul(const Mat3& A, const Mat3& B) {
  Mat3 C;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) C(r, c) = A(r, 0) * B(0, c) + A(r, 1) * B(1, c) + A(r, 2) * B(2, c);
  return C;
}

Mat3 mul_t(const Mat3& A, const Mat3& B) {
  Mat3 C;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) C(r, c) = A(r, 0) * B(c, 0) + A(r, 1) * B(c, 1) + A(r, 2) * B(c, 2);
  return C;
}

double det(const Mat3& A) {
  return A(0, 0) * (A(1, 1) * A(2, 2) - A(1, 2) * A(2, 1)) -
         A(0, 1) * (A(1, 0) * A(2, 2) - A(1, 2) * A(2, 0)) +
         A(0, 2) * (A(1, 0) * A(2, 1) - A(1, 1) * A(2, 0));
}

Mat3 inverse(const Mat3& A, double d) {
  const double s = 1.0 / d;
  Mat3 B;
  B(0, 0) = s * (A(1, 1) * A(2, 2) - A(1, 2) * A(2, 1));
  B(0, 1) = s * (A(0, 2) * A(2, 1) - A(0, 1) * A(2, 2));
  B(0, 2) = s * (A(0, 1) * A(1, 2) - A(0, 2) * A(1, 1));
  B(1, 0) = s * (A(1, 2) * A(2, 0) - A(1, 0) * A(2, 2));
  B(1, 1) = s * (A(0, 0) * A(2, 2) - A(0, 2) * A(2, 0));
  B(1, 2) = s * (A(0, 2) * A(1, 0) - A(0, 0) * A(1, 2));
  B(2, 0) = s * (A(1, 0) * A(2, 1) - A(1, 1) * A(2, 0));
  B(2, 1) = s * (A(0, 1) * A(2, 0) - A(0, 0) * A(2, 1));
  B(2, 2) = s * (A(0, 0) * A(1, 1) - A(0, 1) * A(1, 0));
  return B;
}

bool finite(const Mat3& A) {
  for (double v : A.a)
    if (!std::isfinite(v)) return false;
  return true;
}

double von_mises(const Sym6& s) {
  const double* v = s.v;
  const double a = v[0] - v[1], b = v[1] - v[2], c = v[2] - v[0];
  return std::sqrt(0.5 * (a * a + b * b + c * c) + 3.0 * (v[3] * v[3] + v[4] * v[4] + v[5] * v[5]));
}

namespace {

// The symmetric part of A in (xx, yy, zz, xy, yz, xz), times s.
Sym6 sym6(const Mat3& A, double s) {
  return {{s * A(0, 0), s * A(1, 1), s * A(2, 2), s * 0.5 * (A(0, 1) + A(1, 0)),
           s * 0.5 * (A(1, 2) + A(2, 1)), s * 0.5 * (A(0, 2) + A(2, 0))}};
}

Mat3 from_sym6(const double* v) {
  return {{v[0], v[3], v[5], v[3], v[1], v[4], v[5], v[4], v[2]}};
}

}  // namespace

bool svk_admissible(const SvkParams& p, Plane plane, const Mat3& F_in) {
  Mat3 F = F_in;
  if (plane != Plane::None) F(2, 2) = 1.0;
  if (!finite(F) || !(det(F) > 0)) return false;
  if (plane != Plane::Stress) return true;
  const double exx = 0.5 * (F(0, 0) * F(0, 0) + F(1, 0) * F(1, 0) - 1.0),
               eyy = 0.5 * (F(0, 1) * F(0, 1) + F(1, 1) * F(1, 1) - 1.0);
  return 1.0 - 2.0 * p.lambda * (exx + eyy) / (p.lambda + 2.0 * p.mu) > 0;
}

bool j2_admissible(Plane plane, const Mat3& F_in) {
  Mat3 F = F_in;
  if (plane != Plane::None) F(2, 2) = 1.0;
  return finite(F) && det(F) > 0;
}

bool svk(const SvkParams& p, Plane plane, const Mat3& F_in, Response& out) {
  Mat3 F = F_in;
  if (plane != Plane::None) F(2, 2) = 1.0;
  if (!finite(F)) return false;
  // E = (F^T F - I)/2.
  Mat3 E;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      E(r, c) = 0.5 * (F(0, r) * F(0, c) + F(1, r) * F(1, c) + F(2, r) * F(2, c) - (r == c));
  double lambda = p.lambda;
  if (plane == Plane::Stress) {
    // S_zz = 0: E_zz = -lambda tr(E_2)/(lambda + 2 mu); the in-plane law takes lambda'.
    const double ezz = -p.lambda * (E(0, 0) + E(1, 1)) / (p.lambda + 2.0 * p.mu);
    const double fzz2 = 1.0 + 2.0 * ezz;
    if (!(fzz2 > 0)) return false;
    F(2, 2) = std::sqrt(fzz2);
    E(2, 2) = 0;  // the in-plane law below; S_zz is 0
    lambda = 2.0 * p.lambda * p.mu / (p.lambda + 2.0 * p.mu);
  }
  const double J = det(F);
  if (!(J > 0)) return false;
  const double tr = E(0, 0) + E(1, 1) + E(2, 2);
  Mat3 S;
  double ee = 0;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) {
      S(r, c) = 2.0 * p.mu * E(r, c) + (r == c ? lambda * tr : 0.0);
      ee += E(r, c) * E(r, c);
    }
  if (plane == Plane::Stress) S(2, 2) = 0;
  out.P = mul(F, S);
  out.sigma = sym6(mul_t(out.P, F), 1.0 / J);
  out.W = 0.5 * lambda * tr * tr + p.mu * ee;
  return true;
}

namespace {

// The 3D return mapping at F (F_zz included); returns tau_zz.
double j2_3d(const J2Params& p, const Mat3& F, double J, const J2State& now, J2State& next,
             Response& out, double& scale) {
  const double Jm13 = std::cbrt(1.0 / J);
  Mat3 Fb;
  for (int k = 0; k < 9; ++k) Fb.a[k] = Jm13 * F.a[k];
  Mat3 Cp = from_sym6(now.cp_inv);
  Cp(0, 0) += 1.0;
  Cp(1, 1) += 1.0;
  Cp(2, 2) += 1.0;
  const Mat3 b = mul_t(mul(Fb, Cp), Fb);
  const double Ie = (b(0, 0) + b(1, 1) + b(2, 2)) / 3.0;
  Mat3 s;
  double s2 = 0;
  for (int k = 0; k < 9; ++k) {
    s.a[k] = p.mu * (b.a[k] - (k % 4 == 0 ? Ie : 0.0));
    s2 += s.a[k] * s.a[k];
  }
  const double snorm = std::sqrt(s2), k23 = std::sqrt(2.0 / 3.0);
  const double f = snorm - k23 * (p.Y + p.H * now.alpha);
  next = now;
  if (f > 0) {
    const double mubar = p.mu * Ie;
    const double dg = f / (2.0 * mubar + 2.0 * p.H / 3.0);
    const double shrink = 1.0 - 2.0 * mubar * dg / snorm;
    for (double& v : s.a) v *= shrink;
    next.alpha = now.alpha + k23 * dg;
    next.work = now.work + snorm * shrink * dg;
  }
  // b^e_bar = s/mu + x I, with x = I_e when elastic; after a return, x such that
  // det b^e_bar = 1 (Newton on x^3 - x tr(D^2)/2 + det D = 1, D = s/mu, from I_e), so that the
  // stored energy mu/2 (tr b^e_bar - 3) drops with the deviator and C_p^{-1} keeps det 1.
  double x = Ie;
  if (f > 0) {
    Mat3 D;
    double a = 0;
    for (int k = 0; k < 9; ++k) {
      D.a[k] = s.a[k] / p.mu;
      a += 0.5 * D.a[k] * D.a[k];
    }
    const double d = det(D);
    for (int it = 0; it < 30; ++it) {
      const double dx = (x * x * x - a * x + d - 1.0) / (3.0 * x * x - a);
      x -= dx;
      if (!(std::abs(dx) > 1e-15 * x)) break;
    }
  }
  Mat3 be;
  for (int k = 0; k < 9; ++k) be.a[k] = s.a[k] / p.mu + (k % 4 == 0 ? x : 0.0);
  const Mat3 Finv = inverse(F, J);
  if (f > 0) {
    Mat3 Fbinv;
    const double J13 = 1.0 / Jm13;
    for (int k = 0; k < 9; ++k) Fbinv.a[k] = J13 * Finv.a[k];
    const Mat3 c = mul_t(mul(Fbinv, be), Fbinv);
    const Sym6 cs = sym6(c, 1.0);
    for (int k = 0; k < 6; ++k) next.cp_inv[k] = cs.v[k] - (k < 3 ? 1.0 : 0.0);
  }
  // Kirchhoff stress.
  Mat3 tau = s;
  const double pJ = 0.5 * p.K * (J * J - 1.0);
  tau(0, 0) += pJ;
  tau(1, 1) += pJ;
  tau(2, 2) += pJ;
  out.P = mul_t(tau, Finv);
  out.sigma = sym6(tau, 1.0 / J);
  out.W = 0.5 * p.K * (0.5 * (J * J - 1.0) - std::log(J)) +
          0.5 * p.mu * (be(0, 0) + be(1, 1) + be(2, 2) - 3.0);
  scale = std::abs(tau(0, 0)) + std::abs(tau(1, 1)) + std::abs(tau(0, 1)) + k23 * p.Y;
  return tau(2, 2);
}

}  // namespace

bool j2(const J2Params& p, Plane plane, const Mat3& F_in, const J2State& now, J2State& next,
        Response& out) {
  Mat3 F = F_in;
  if (plane != Plane::None) F(2, 2) = 1.0;
  if (!finite(F)) return false;
  double scale = 0;
  if (plane != Plane::Stress) {
    const double J = det(F);
    if (!(J > 0)) return false;
    j2_3d(p, F, J, now, next, out, scale);
    return true;
  }
  // Plane stress: tau_zz(x) = 0 for x = ln F_zz, by secant steps from the last committed F_zz
  // (the first step with the elastic slope K + 4 mu/3).
  const double J2d = det(F);  // F_zz = 1 here
  if (!(J2d > 0)) return false;
  auto eval = [&](double x) {
    F(2, 2) = std::exp(x);
    return j2_3d(p, F, J2d * F(2, 2), now, next, out, scale);
  };
  double xa = std::log1p(now.stretch_z), ga = eval(xa), x = xa;
  if (std::abs(ga) > 1e-13 * scale) {
    double xb = xa - ga / (p.K + 4.0 * p.mu / 3.0);
    for (int it = 0; it < 60; ++it) {
      const double gb = eval(xb);
      x = xb;  // next and out hold the evaluation at x
      if (std::abs(gb) <= 1e-13 * scale || gb == ga) break;
      const double xc = xb - gb * (xb - xa) / (gb - ga);
      if (!(xc != xb)) break;  // converged to the last bit, or not finite
      xa = xb;
      ga = gb;
      xb = xc;
    }
    if (!std::isfinite(x)) return false;
  }
  next.stretch_z = std::expm1(x);
  return true;
}

}  // namespace peridot::classical
