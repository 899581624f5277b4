#pragma once
// JH-2, the Johnson-Holmquist ceramic model (Johnson & Holmquist 1994, "An improved
// computational constitutive model for brittle materials", AIP Conf. Proc. 309, 981), for the
// correspondence material (material/correspondence.hpp): a pressure-dependent strength that
// falls from an intact to a fractured curve as damage D grows with plastic strain.
//
// Kinematics: the pressure is JH-2's equation of state in J alone, the deviator an additive
// split of the Green strain's deviator (E_p traceless, in the reference configuration, as
// drucker_prager's E_p):
//   W = U(J) + mu e:e,  U = K1 (J - 1 - ln J),  e = dev(E) - E_p,  E = (F^T F - I)/2,
//   S = dW/dE = K1 (J - 1) C^-1 + s,  s = 2 mu e,  P = F S,  sigma = F S F^T / J,
// so that the Cauchy stress is -p I + F s F^T / J with p = K1 mu_v, mu_v = rho/rho0 - 1 =
// 1/J - 1 (JH-2's P = K1 mu + K2 mu^2 + K3 mu^3 with K2 = K3 = 0, AD995's set), exact at any
// volume change, and plastic flow (deviatoric) changes no volume, also at large strain (a
// traceless E_p in E = E_e + E_p would give an isochoric shear gamma a spurious
// tr(E_e) = gamma^2/2, a tension K gamma^2/2). K1 is the material's bulk modulus.
//
// Strength, with q = sqrt(3/2 s:s), P* = p/P_HEL, T* = T/P_HEL and
// sigma_HEL = 3/2 (HEL - P_HEL) (the deviatoric stress at the HEL in uniaxial strain):
//   intact      sigma*_i = A (P* + T*)^N              (0 where P* + T* <= 0)
//   fractured   sigma*_f = min(B P*^M, SFMAX)         (0 where P* <= 0)
//   flow stress sigma_y  = sigma_HEL [sigma*_i - D (sigma*_i - sigma*_f)]
// (q of s, p of J). Return, from the trial s_tr = 2 mu (dev(E) - E_p,n), at the pressure of J
// (the flow is J2's, deviatoric): if q_tr > sigma_y(p, D_n),
//   dgamma = (q_tr - sigma_y)/(3 mu),  s = s_tr sigma_y/q_tr,  dE_p = dgamma 3/2 s_tr/q_tr,
//   D_{n+1} = min(1, D_n + dgamma / eps_f),  eps_f = D1 (P* + T*)^D2
// (D explicit: the strength of the step is that of D_n, as in the usual explicit codes; where
// eps_f <= 0, i.e. P* + T* <= 0, any plastic strain makes D = 1). In tension with
// P* + T* <= 0 the flow stress is 0: the material keeps its pressure and no deviatoric stress.
// Equivalent plastic strain alpha += dgamma; plastic work (-dW/dE_p : dE_p = s : dE_p) +=
// (s_n + s_{n+1})/2 : dE_p.
//
// Left out: the rate term (1 + C ln rate*) (C = 0 for AD995), bulking (beta: the pressure
// that damage adds), K2 and K3, the hydrostatic tension limit p >= -T(1 - D) (the tile's bonds
// break in tension first: the critical stretch s0 gives 3 K s0, below T), and the caps on
// the intact strength (SIMAX) and on eps_f (EFMIN) that some codes add.
//
// Bonds of a jh2 block break on their total stretch (not drucker_prager's elastic stretch:
// docs/theory.md, jh2). 2D: plane strain only (E_zz = 0, the 3D model); plane stress is
// refused at input.
#include "peridot/material/classical.hpp"
#include "peridot/material/parameters.hpp"

namespace peridot::classical {

struct Jh2Params {
  double K, mu;        // bulk and shear moduli (K is JH-2's K1)
  double sigma_hel;    // 3/2 (HEL - P_HEL), Pa
  double p_hel;        // P_HEL, Pa
  double A, N;         // intact strength
  double B, M, sfmax;  // fractured strength and its cap (normalised)
  double D1, D2;       // plastic strain to fracture D1 (P* + T*)^D2
  double T;            // hydrostatic tensile strength, Pa
};

// The normalised strengths at P* = p/P_HEL.
double jh2_intact(const Jh2Params& p, double pstar);
double jh2_fractured(const Jh2Params& p, double pstar);
// The flow stress sigma_y (Pa) at pressure pr (Pa, compression positive) and damage D.
double jh2_flow_stress(const Jh2Params& p, double pr, double D);
// The plastic strain to fracture eps_f at pressure pr (Pa).
double jh2_fracture_strain(const Jh2Params& p, double pr);

// The parameters of a deck's `classical` table (model jh2), checked: every key given (the
// table's ranges), HEL > P_HEL, not plane stress. Errors name the key (ParamValues::fail).
Jh2Params jh2_from_deck(const ParamValues& t, double K, double mu, Plane plane);

// Advances now to next at F = I + H (PlasticState.t holds E_p then e = dev(E) - E_p; damage
// D in PlasticState.damage); false when F is not admissible (j2_admissible).
bool jh2(const Jh2Params& p, Plane plane, const Mat3& H, const PlasticState& now,
         PlasticState& next, Response& out);

}  // namespace peridot::classical
