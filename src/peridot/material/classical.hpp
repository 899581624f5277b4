#pragma once
// Classical (local) constitutive models for the correspondence material
// (material/correspondence.hpp): the first Piola-Kirchhoff stress P, the Cauchy stress and the
// elastic energy per unit reference volume of a deformation gradient F = I + H, objective at
// finite strain and equal to isotropic linear elasticity (Lame lambda, mu) at small strain. The
// models take the displacement gradient H and form every strain measure from it without
// subtracting I (E = (H + H^T + H^T H)/2, J - 1 from the invariants of H), so that small strains
// keep their relative precision and H = 0 gives exactly zero stress.
//
//   linear_elastic: St. Venant-Kirchhoff. E = (F^T F - I)/2, S = lambda tr(E) I + 2 mu E,
//     P = F S, W = lambda/2 tr(E)^2 + mu E:E, sigma = F S F^T / J.
//   j2_plastic: Simo's finite-strain J2 plasticity (Simo & Hughes 1998, Box 9.1): multiplicative
//     split, isochoric elastic left Cauchy-Green b^e_bar, linear isotropic hardening, radial
//     return on the Kirchhoff deviator. State: C_p^{-1} (inverse plastic right Cauchy-Green,
//     det 1; b^e_bar = F_bar C_p^{-1} F_bar^T) and the equivalent plastic strain alpha.
//       F_bar = J^{-1/3} F,  b_tr = F_bar C_p^{-1}_n F_bar^T,  I_e = tr(b_tr)/3,
//       s_tr = mu dev(b_tr),  f = |s_tr| - sqrt(2/3) (Y + H alpha_n);
//       f > 0:  mu_bar = mu I_e,  dgamma = f / (2 mu_bar + 2H/3),  s = s_tr - 2 mu_bar dgamma n,
//               alpha += sqrt(2/3) dgamma,  plastic work += |s| dgamma;
//       b^e_bar = s/mu + x I (x = I_e, or after a return the x that makes det b^e_bar = 1, the
//       volume-preserving correction of Simo & Hughes' remark to Box 9.1), C_p^{-1} =
//       F_bar^{-1} b^e_bar F_bar^{-T};
//       tau = K/2 (J^2 - 1) I + s (Kirchhoff),  P = tau F^{-T},  sigma = tau / J,
//       W = K/2 ((J^2 - 1)/2 - ln J) + mu/2 (tr b^e_bar - 3)   (elastic part).
//     At small strain: s = 2 mu dev(eps - eps_p), von Mises yield at Y, the classical radial
//     return dgamma = f/(2 mu + 2H/3).
//
// 2D (H in the x-y plane: its z row and column are 0 on entry):
//   plane strain: F_zz = 1, the 3D model;
//   plane stress: F_zz such that the out-of-plane stress vanishes. St. Venant-Kirchhoff in
//     closed form: E_zz = -lambda tr(E_2)/(lambda + 2 mu), which is the 2D model with
//     lambda' = 2 lambda mu/(lambda + 2 mu); J2 by a secant iteration on ln F_zz, tau_zz = 0,
//     from the last committed F_zz.
// The forces use the in-plane block of P.
#include <cstddef>

namespace peridot::classical {

// 3x3 matrix, row-major: a[3 r + c].
struct Mat3 {
  double a[9];
  double& operator()(int r, int c) { return a[3 * r + c]; }
  double operator()(int r, int c) const { return a[3 * r + c]; }
};
Mat3 identity();
Mat3 mul(const Mat3& A, const Mat3& B);    // A B
Mat3 mul_t(const Mat3& A, const Mat3& B);  // A B^T
double det(const Mat3& A);
// A^{-1} given det(A) != 0.
Mat3 inverse(const Mat3& A, double det_a);
// Whether every entry is finite.
bool finite(const Mat3& A);

enum class Plane { None, Strain, Stress };  // 3D, plane strain, plane stress

// Symmetric 3x3 stored as (xx, yy, zz, xy, yz, xz), VTK's order.
struct Sym6 {
  double v[6];
};
// von Mises equivalent of a symmetric stress.
double von_mises(const Sym6& s);

// What a model returns for F = I + H.
struct Response {
  Mat3 P;        // first Piola-Kirchhoff stress (Pa)
  Sym6 sigma;    // Cauchy stress (Pa)
  double W = 0;  // elastic energy per unit reference volume (J/m^3)
};

struct SvkParams {
  double lambda, mu;
};
// False when F = I + H is not admissible (svk_admissible).
bool svk(const SvkParams& p, Plane plane, const Mat3& H, Response& out);
// H finite, det F > 0 and, in plane stress, a real F_zz (1 + 2 E_zz > 0).
bool svk_admissible(const SvkParams& p, Plane plane, const Mat3& H);

struct J2Params {
  double K, mu, Y, H;  // bulk and shear moduli, initial yield stress, hardening modulus
};
// The history of one node of a plastic model. Stored as deviations so that the zero-initialised
// state arrays are the virgin state: t is C_p^{-1} - I for j2 (6 entries), E_p then the elastic
// strain E_e of the last committed step for drucker_prager (material/drucker_prager.hpp; 12)
// and jh2 (material/jh2.hpp), each (xx, yy, zz, xy, yz, xz); F_zz - 1 (plane stress).
struct PlasticState {
  double t[12] = {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
  double alpha = 0;      // equivalent plastic strain
  double work = 0;       // plastic work per unit reference volume (J/m^3)
  double stretch_z = 0;  // plane stress: F_zz - 1 at the last committed step
  double damage = 0;     // jh2: the damage D, 0 intact to 1 fractured
};
// Advances now to next at F = I + H; false when F is not admissible (j2_admissible, or the
// plane-stress iteration does not stay finite).
bool j2(const J2Params& p, Plane plane, const Mat3& H, const PlasticState& now, PlasticState& next,
        Response& out);
// H finite and det F > 0 (in 2D, of the in-plane block).
bool j2_admissible(Plane plane, const Mat3& H);

// Smallest eigenvalue of a symmetric k (xx, yy, zz, xy, yz, xz); d = 2: of its in-plane block.
double smallest_eigenvalue(const double* k, int d);

// det(I + H) - 1 = tr H + (tr(H)^2 - tr(H^2))/2 + det H, without cancellation.
double det_minus_one(const Mat3& H);

}  // namespace peridot::classical
