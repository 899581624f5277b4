#pragma once
// Linear peridynamic solid (ordinary state-based; Silling et al. 2007; 2D: Le et al. 2014).
//   m_i = sum_j omega |xi|^2 V_j                         (weighted volume, fixed at setup)
//   3D: theta = (3/m) sum omega |xi| e V_j,  t = (3K theta/m) omega |xi| + (15G/m) omega e^d,
//       e^d = e - theta |xi| / 3,           W = K theta^2/2 + (15G/2m) sum omega (e^d)^2 V_j
//   2D: theta = (2/m) sum omega |xi| e V_j,  t = (2 k2 theta/m) omega |xi| + (8G/m) omega e^d,
//       e^d = e - theta |xi| / 2,           W = k2 theta^2/2 + (4G/m) sum omega (e^d)^2 V_j
// The force state is dW/de: with b as below and tf = 3 (2D: 2) it has, beyond these, the term
// -(b/m) omega |xi| S/m, S = sum omega e^d |xi| V_j = (theta/tf)(m - m'), m' = sum omega |xi|^2
// V_j over the bonds theta counts. S is 0 for a whole family with the numerical m (m' = m), not
// once bonds have broken or with the analytic m; the term is written -omega sigma |xi|, sigma =
// (b/tf) theta (m - m')/m^2, and is exactly 0 (same bits as without it) for whole families.
// with e = |y| - |xi| (less alpha dT |xi| under thermal load) and k2 the plane bulk modulus.
// The bond force density is (t_i<xi> + t_j<-xi>) y/|y| V_j. Written as
// t = omega (a |xi| theta/m + b e/m): 3D a = 3K - 5G, b = 15G; 2D a = 2 k2 - 4G, b = 8G.
// Two passes per evaluation: dilatation (and bond failure), then forces.
// Critical stretch from G0: the PMB value for the same bulk-like modulus (3D: s0 =
// sqrt(5 G0/(9 K delta)) for constant influence, as the ceramic-tile study used).
#include <vector>

#include "peridot/material/material.hpp"

namespace peridot {

class LpsMaterial final : public Material {
 public:
  LpsMaterial(const MaterialParams& p, const MaterialContext& ctx);
  static std::vector<ParamSpec> parameters();
  const char* model_name() const override { return "lps"; }
  bool has_tangent() const override { return true; }
  double density() const override { return density_; }
  double bulk_modulus() const override { return K_; }
  double shear_modulus() const { return G_; }
  double micromodulus() const override { return c_; }
  double critical_stretch() const override { return s0_; }
  Influence influence_function() const override { return influence_; }
  double thermal_expansion() const override { return alpha_; }
  bool state_based() const override { return true; }
  int passes() const override { return 2; }
  double state_a() const override { return a_; }
  double state_b() const override { return b_; }
  bool analytic_weighted_volume() const override { return analytic_m_; }
  void compute_forces(Model& m, const BlockInfo& blk, const BondPairs& pairs, const ForceCall& call,
                      int pass) const override;
  void setup(const Model& m, const BondPairs& pairs, std::size_t block) override;
  void exchange_scratch(const par::Halo& halo, int after_pass) const override;
  std::size_t scratch_bytes() const override {
    return (rows_.size() + sigma_.size()) * sizeof(double);
  }

 private:
  double density_, K_, G_, kappa_, c_, s0_, alpha_, a_, b_, theta_factor_;
  bool by_stress_ = false;  // criterion: stress
  double stress_beta_ = 0;  // criterion: stress: lambda/(2G)
  double stress_s0_ = 0;    // criterion: stress: sigma_c/(2G) = E s_c/(2G)
  Influence influence_;
  bool analytic_m_;
  int dimension_;
  // The vector path's scratch (AVX2/AVX-512 builds, a block without bonds to other blocks), 4 n
  // for n local nodes: per node (theta/m, 1/m, V, sigma), written by the dilatation pass for the
  // force pass to read as rows (the ghosts' by exchange_scratch). Empty when the path is not
  // taken; sigma_ (n) then holds sigma for the scalar passes.
  mutable std::vector<double> rows_, sigma_;
  mutable std::vector<double> theta_prev_;  // criterion: stress: the previous dilatations
};

}  // namespace peridot
