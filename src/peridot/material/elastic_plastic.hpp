#pragma once
// Elastic-plastic ordinary state-based solid (Mitchell 2011, "A nonlocal, ordinary, state-based
// plasticity model for peridynamics"; Peridigm "Elastic Plastic" and "Elastic Plastic
// Hardening"), 3D and 2D, constant influence. Notation of material/ordinary_state.hpp.
//
//   trial t^d = alpha (e^d - e^dp),  e^dp the bond's deviatoric plastic extension (history)
//   T = ||t^d_trial|| = (sum_j (t^d_trial)^2 w V_j)^(1/2) over the node's bonds in the block
//   yield when T^2/2 > psi0 = k^2 Y^2 / 2:  3D psi0 = 5 Y^2/(2m) (= 25 Y^2/(8 pi delta^5) with the
//   continuum m; in the continuum limit this is von Mises), 2D psi0 = Y^2/m (the in-plane
//   deviator, calibrated so that uniaxial in-plane stress yields at Y: docs/theory.md)
//   linear isotropic hardening Y = Y0 + H eps_p, eps_p the equivalent plastic strain; backward
//   Euler:  dlambda = (T - k Y_n) / (alpha k Y_n + H k^2 T),  t^d = t^d_trial / (1 + alpha
//   dlambda), e^dp += dlambda t^d,  eps_p += k^2 Y_{n+1} dlambda  (the plastic work over Y_{n+1}:
//   Y d eps_p = sum t^d de^dp w V = dlambda ||t^d||^2),  Y_{n+1} = T / (k (1 + alpha dlambda))
//   (H = 0: the radial return t^d = sqrt(2 psi0) t^d_trial / T of shared/REFERENCE.md)
//   W = k theta^2 / 2 + sum (t^d)^2 w V / (2 alpha)   (elastic);  dissipated: the plastic work,
//   per step dlambda (||t^d(n)|| + ||t^d(n+1)||)/2 ||t^d(n+1)|| (the trapezoidal rule of velocity
//   Verlet's work, the flow direction taken as constant over the step; ||t^d(n)|| over the bonds
//   left where bonds broke in the step)
//   force state t = dW/de = w (3K theta/m |xi| + t^d - alpha |xi| S/m), S = sum w (e^d - e^dp)
//   |xi| V: S = 0 in a whole family, not once bonds have broken (docs/theory.md)
//   a failing bond takes the drop of W with it less half the work of the change of the node's
//   force states over the step (velocity Verlet's half-kick, as LPS)
//
// State: per bond its plastic extension and the mirror of the other end's; per node eps_p
// (output `plastic_strain`) and the plastic work (counted in dissipated_energy); output `stress`
// (material/ordinary_state.hpp, add_stress) on energy steps. Passes:
// 0 dilatation and failure; 1 each node's yield (1/(1 + alpha dlambda), dlambda, alpha S/m),
// exchanged to the ghosts; 2 forces. No tangent (quasi-static: method relaxation).
#include <vector>

#include "peridot/material/material.hpp"

namespace peridot {

class ElasticPlasticMaterial final : public Material {
 public:
  ElasticPlasticMaterial(const MaterialParams& p, const MaterialContext& ctx);
  static std::vector<ParamSpec> parameters();
  const char* model_name() const override { return "elastic_plastic"; }
  double density() const override { return density_; }
  double bulk_modulus() const override { return K_; }
  double micromodulus() const override { return c_; }
  double critical_stretch() const override { return s0_; }
  Influence influence_function() const override { return Influence::Constant; }
  double thermal_expansion() const override { return alpha_; }
  bool own_weighted_volume() const override { return true; }
  int passes() const override { return 3; }
  std::vector<StateField> state_fields() const override;
  void bind(MaterialState& state, std::size_t block) override;
  void compute_forces(Model& m, const BlockInfo& blk, const BondPairs& pairs, const ForceCall& call,
                      int pass) const override;

  double yield_stress() const { return Y_; }

 private:
  double density_, K_, G_, kappa_, c_, s0_, alpha_, Y_, H_;
  double dev_;         // alpha m: 15G (3D), 8G (2D)
  double psi_factor_;  // psi0 m / Y^2: 5/2 (3D), 1 (2D)
  StateArray *edp_ = nullptr, *mirror_ = nullptr, *eqps_ = nullptr, *work_ = nullptr,
             *yield_ = nullptr, *stress_ = nullptr, *norm_ = nullptr;
};

}  // namespace peridot
