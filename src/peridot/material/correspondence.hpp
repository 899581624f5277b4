#pragma once
// Non-ordinary state-based correspondence solid (Silling et al. 2007 "Peridynamic states and
// constitutive modeling"; Peridigm "Elastic Correspondence"), 3D and 2D, constant influence,
// with a classical constitutive model (material/classical.hpp) and zero-energy control.
//
// At node i, over its intact bonds within the block (q = w V_j, w the bond weight of
// Model::bond_scale, xi = x_j - x_i, y = xi + u_j - u_i):
//   K_i = sum q xi (x) xi   (shape tensor),   F_i = (sum q y (x) xi) K_i^-1,
//   P_i = P(F_i) from the classical model,   A_i = P_i K_i^-1,
//   force state T_ij = A_i xi + T^zem_ij,   f_i = sum_j (T_ij - T_ji) q_ij
// (T_ji is j's force state on the bond seen from j: -T_ji = A_j xi + ..., from j's exchanged
// per-node values; i never writes to j). Zero-energy control, z_ij = y - F_i xi:
//   silling:  T^zem_ij = k z_ij, k = C c / delta   (shared/REFERENCE.md: Silling 2017 as
//             Peridynamics.jl codes it; c the PMB micromodulus 18K/(pi delta^4) in 3D, its 2D
//             value in 2D). It derives from the energy k/2 sum q |z|^2 (F_i is the
//             least-squares fit of the bonds, so z does not vary with F_i to first order), so the
//             model stays hyperelastic. With H = F - I and eta = y - xi, z = eta - H xi and
//             f_i = B_i sum q xi + sum_j q B_j xi + 2k sum q eta, B = A - k H: one 3x3 tensor per
//             node is exchanged.
//   peridigm: T^hg_ij = C c [(z_ij . y)/(|xi| |y|)] y (Peridigm's hourglass force; C in 1/m).
//   none:     no control.
// Energy per unit volume: W = W_classical(F_i) + k/2 sum q |z|^2 (peridigm: k/2 sum q (z.y)^2 /
// (|xi||y|), the work of the linearised force) + the PMB springs to other blocks.
//
// Failure: bonds break at the critical stretch (given, or from G0 by the PMB relation); bonds to
// other blocks are PMB springs of the pair's micromodulus and critical stretch. A node whose
// shape tensor is singular, whose F is not admissible (not finite, det F <= 0), whose damage
// (1 - intact V / all V over its family) exceeds 0.85 (Peridynamics.jl's rule), or (explicit
// runs) whose family has lost bonds and has a stable time step (setup's bound over the bonds
// left) below the time step has every breakable bond within its block broken, at both ends in
// the same evaluation; the node is reported in the output `node_failure` (1, 2, 3, 4: the
// reason). A node that its neighbours' failure leaves so carries no classical stress in that
// evaluation and fails in the next. The energy that leaves goes to `dissipated`: W with the bonds
// less W without them, less half the work that the change of the node's forces does over the
// step's increments (consistent with velocity Verlet, as for LPS).
//
// Passes: 0 breaks nothing yet: marks the bonds past their critical stretch, computes K^-1 and
// F, decides the node's failure (exchanged); 1 breaks the marked bonds and those of failing
// nodes (energy: W with and without them), runs the classical model, B (exchanged); 2 forces.
// Setup: a node whose shape tensor over its bonds in the block is singular is an input error
// (the block is too thin); the stable time step is computed from the shape tensors. No tangent.
#include <cstdint>
#include <vector>

#include "peridot/material/classical.hpp"
#include "peridot/material/correspondence_sums.hpp"
#include "peridot/material/drucker_prager.hpp"
#include "peridot/material/jh2.hpp"
#include "peridot/material/material.hpp"

namespace peridot {

class CorrespondenceMaterial final : public Material {
 public:
  enum class Control { Silling, Peridigm, None };

  CorrespondenceMaterial(const MaterialParams& p, const MaterialContext& ctx);
  static std::vector<ParamSpec> parameters();
  const char* model_name() const override { return "correspondence"; }
  double density() const override { return density_; }
  double bulk_modulus() const override { return K_; }
  double micromodulus() const override { return c_; }
  double critical_stretch() const override { return s0_; }
  Influence influence_function() const override { return Influence::Constant; }
  double thermal_expansion() const override { return 0.0; }
  int passes() const override { return 3; }
  std::vector<StateField> state_fields() const override;
  void bind(MaterialState& state, std::size_t block) override;
  void setup(const Model& m, const BondPairs& pairs, std::size_t block) override;
  double stable_time_step(double elastic_bound) const override;
  void compute_forces(Model& m, const BlockInfo& blk, const BondPairs& pairs, const ForceCall& call,
                      int pass) const override;

  bool plastic() const { return plastic_; }
  Control control() const { return control_; }
  double control_stiffness() const { return k_zem_; }  // k (silling) or C c (peridigm)

  // A damage above this breaks every bond of the node (Peridynamics.jl's maxdmg).
  static constexpr double kMaxDamage = 0.85;
  // A shape tensor is singular when det(K) / (tr(K)/d)^d falls below this (d the dimension).
  static constexpr double kSingular = correspondence::kSingular;
  // Damage 1 - kept / all (V over the node's family) past kMaxDamage.
  static bool past_max_damage(double all, double kept) {
    return all > 0 && 1.0 - kept / all > kMaxDamage;
  }

 private:
  struct Eval;
  // A node's energy density over a set of its bonds (with or without those marked to break in
  // this evaluation), and its derivative along the step's displacement increment tau v.
  struct NodeEnergy {
    double W = 0, dW = 0;
  };
  NodeEnergy node_energy(const Eval& e, std::size_t i, bool with_marked) const;
  // rho omega^2 of a family's stable time step 2/omega (setup's bound, also node_failure 4's):
  // springs is sum c w V/|xi| over its bonds to other blocks.
  double rho_omega2(const correspondence::Sums& s, double springs) const {
    return p_modulus_ * s.Q / classical::smallest_eigenvalue(s.K, dimension_) + 4.0 * k_zem_ * s.Q +
           2.0 * springs;
  }
  // Why a family (its sums, all and kept V, springs as above) carries no classical stress: 0 it
  // does; 1 K singular; 3 damage past kMaxDamage; 4 (tau > 0, the time step) a family that has
  // lost bonds and whose stable time step 2/omega is below tau: velocity Verlet cannot follow
  // it (docs/theory.md). K^-1 and H as shape_of gives them (0 where K is singular).
  int unstressed(const correspondence::Sums& s, double all, double kept, double springs, double tau,
                 classical::Mat3& Kinv, classical::Mat3& H) const {
    if (!correspondence::shape_of(s, dimension_, Kinv, H)) return 1;
    if (past_max_damage(all, kept)) return 3;
    if (tau > 0 && kept < all && rho_omega2(s, springs) * tau * tau > 4.0 * density_) return 4;
    return 0;
  }
  bool respond(const Eval& e, std::size_t i, const classical::Mat3& F, classical::Response& r,
               bool commit) const;

  double density_, K_, G_, lambda_, kappa_, c_, s0_;
  double p_modulus_;  // lambda + 2 mu (plane stress: 4 mu (lambda + mu)/(lambda + 2 mu))
  double k_zem_ = 0;  // silling: C c / delta; peridigm: C c
  double dt_ = 0;     // stable time step (setup)
  // Statistical strength (failure.weibull_modulus): node i's factor strength_[i - base] on s0,
  // drawn in setup as PMB draws it (pmb.hpp, weibull_strength); a bond takes the smaller.
  double weibull_ = 0;
  std::uint64_t strength_seed_ = 0;
  std::vector<double> strength_;
  std::size_t strength_base_ = 0;
  int dimension_;
  classical::Plane plane_;
  Control control_ = Control::Silling;
  bool plastic_ = false;
  classical::SvkParams svk_{};
  classical::J2Params j2_{};
  bool dp_ = false;  // drucker_prager (plastic_ too)
  classical::DpParams dp_p_{};
  bool jh2_ = false;  // jh2 (plastic_ too)
  classical::Jh2Params jh2_p_{};
  // drucker_prager and jh2 keep E_p then an elastic strain (12 wide). drucker_prager's bonds
  // break on the elastic stretch (classical::dp_plastic_stretch), jh2's on the total stretch
  // (docs/theory.md, jh2: the elastic stretch failed the whole ceramic tile).
  bool additive() const { return dp_ || jh2_; }
  StateArray *failure_ = nullptr, *shape_ = nullptr, *force_ = nullptr, *defgrad_ = nullptr,
             *stress_ = nullptr, *von_mises_ = nullptr, *cp_ = nullptr, *eqps_ = nullptr,
             *work_ = nullptr, *stretch_z_ = nullptr, *jh2_damage_ = nullptr;
};

}  // namespace peridot
