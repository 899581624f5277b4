#pragma once
// Viscoelastic ordinary state-based solid, a standard linear solid in shear (Mitchell 2011;
// Peridigm "Viscoelastic", LAMMPS peri/ves), 3D and 2D, constant influence. Notation of
// material/ordinary_state.hpp; lambda the relaxation fraction, tau the relaxation time.
//
//   t^d = (1 - lambda) alpha e^d + lambda alpha (e^d - e^b),  e^b the bond's back extension
//   over a step dt (Peridigm's update, exact when e^d is linear in time over the step):
//     decay = exp(-dt/tau),  beta = 1 - (tau/dt)(1 - decay)   (dt = 0: decay 1, beta 0)
//     e^b(n+1) = e^d(n) (1 - decay) + e^b(n) decay + beta (e^d(n+1) - e^d(n))
//   e^d(n) from the bond's extension and the node's dilatation at the last committed step.
//   W = k theta^2/2 + (alpha/2) sum [(1 - lambda)(e^d)^2 + lambda (e^d - e^b)^2] w V;
//   the force state is dW/de at fixed e^b: t = w (pc theta/m |xi| + t^d - alpha |xi| S/m), S =
//   sum w (e^d - lambda e^b) |xi| V, which is 0 for a whole family (e^b a sum of past e^d) and
//   is kept (scratch `viscous_sigma`, pass 0) only where the family has lost bonds;
//   dissipated: lambda alpha sum (e^d - e^b)_mid (e^b(n+1) - e^b(n)) w V per step (the midpoint
//   of the step's two states, so that the dashpot's work balances the spring's energy exactly).
// Continuum: the shear relaxation modulus mu(t) = mu [(1 - lambda) + lambda exp(-t/tau)]; the
// bulk response is elastic. lambda = 0 is LPS (constant influence).
//
// State: per bond its back extension, the mirror of the other end's, and its extension at the
// last committed step (the same at both ends); per node the dilatation at that step (the ghosts'
// exchanged before each evaluation) and the viscous dissipation; output `stress`
// (material/ordinary_state.hpp, add_stress) on energy steps. Passes: 0 dilatation and
// failure; 1 forces. No tangent (quasi-static: method relaxation; dt is the load step's).
#include <vector>

#include "peridot/material/material.hpp"

namespace peridot {

class ViscoelasticMaterial final : public Material {
 public:
  ViscoelasticMaterial(const MaterialParams& p, const MaterialContext& ctx);
  static std::vector<ParamSpec> parameters();
  const char* model_name() const override { return "viscoelastic"; }
  double density() const override { return density_; }
  double bulk_modulus() const override { return K_; }
  double micromodulus() const override { return c_; }
  double critical_stretch() const override { return s0_; }
  Influence influence_function() const override { return Influence::Constant; }
  double thermal_expansion() const override { return alpha_; }
  bool own_weighted_volume() const override { return true; }
  int passes() const override { return 2; }
  std::vector<StateField> state_fields() const override;
  void bind(MaterialState& state, std::size_t block) override;
  void compute_forces(Model& m, const BlockInfo& blk, const BondPairs& pairs, const ForceCall& call,
                      int pass) const override;

 private:
  double density_, K_, G_, kappa_, c_, s0_, alpha_, lambda_, tau_;
  double dev_;  // alpha m: 15G (3D), 8G (2D)
  StateArray *eb_ = nullptr, *mirror_ = nullptr, *e_prev_ = nullptr, *theta_prev_ = nullptr,
             *work_ = nullptr, *stress_ = nullptr, *sigma_ = nullptr;
};

}  // namespace peridot
