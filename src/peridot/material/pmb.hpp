#pragma once
// Prototype microelastic brittle (PMB) bond-based material (Silling & Askari 2005).
//   f = c omega s (y_j - y_i)/|y_j - y_i|,   s = (|y| - |xi|)/|xi| (- alpha dT)
// Poisson's ratio is fixed: 1/4 in 3D and plane strain, 1/3 in plane stress. The micromodulus
// matches the bulk-like modulus (pmb_micromodulus): constant influence gives 3D c = 18K/(pi
// delta^4), plane stress c = 9E/(pi h delta^3), plane strain c = 48E/(5 pi h delta^3).
// Critical stretch given, or from G0 (pmb_critical_stretch): 3D s0 = sqrt(5 G0/(9 K delta)),
// plane stress sqrt(4 pi G0/(9 E delta)), plane strain sqrt(5 pi G0/(12 E delta)).
// Statistical strength (failure.weibull_modulus k): node n carries s0_n = s0 w_n, w_n Weibull
// with modulus k (weibull_strength), and a bond breaks when s > min(s0_i, s0_j), whose mean over
// bonds is s0; with Silling-Askari, s0_n - alpha s_min,n.
#include <cmath>
#include <cstdint>
#include <vector>

#include "peridot/material/material.hpp"

namespace peridot {

// Scratch of the vector (AVX-512, AVX2) PMB kernels, 8 n for n local nodes: per node (x, y, z, V),
// then per node (u, v, w, s0) (s0: the node's Silling-Askari critical stretch, else 0), written by
// each call so that a neighbour's seven values come in two 4-wide loads instead of row loads and
// gathers. The material that calls the kernels keeps it (PmbMaterial); a call given none
// packs into one of its own.
using PmbRows = std::vector<double>;

class PmbMaterial final : public Material {
 public:
  PmbMaterial(const MaterialParams& p, const MaterialContext& ctx);
  static std::vector<ParamSpec> parameters();
  const char* model_name() const override { return "pmb"; }
  // Elastic bonds only: micro-plastic and viscous bonds have no assembled tangent.
  bool has_tangent() const override { return !std::isfinite(s_yield_) && damping_time_ <= 0; }
  std::vector<StateField> state_fields() const override;
  void bind(MaterialState& state, std::size_t block) override;
  double stable_time_step(double elastic_bound) const override;
  double density() const override { return density_; }
  double bulk_modulus() const override { return bulk_; }
  double micromodulus() const override { return c_; }
  double critical_stretch() const override { return s0_; }
  Influence influence_function() const override { return influence_; }
  double thermal_expansion() const override { return alpha_; }
  void compute_forces(Model& m, const BlockInfo& blk, const BondPairs& pairs, const ForceCall& call,
                      int pass) const override;
  std::size_t scratch_bytes() const override { return rows_.size() * sizeof(double); }
  // Silling-Askari: s0 of each node of the block for the next evaluation (empty before the
  // first, or with alpha = 0).
  const std::vector<double>& silling_askari_s0() const { return sa_prev_; }
  std::vector<KeptValues> kept_values(const Model& m, const BlockInfo& blk) override;
  // Micro-plastic bonds: the yield stretch s_Y (+infinity: elastic bonds).
  double yield_stretch() const { return s_yield_; }

 private:
  double density_, bulk_, horizon_, alpha_, c_, s0_;
  double wc_ = 0;        // critical bond energy of the energy criterion; 0: stretch criterion
  double sa_alpha_ = 0;  // Silling-Askari alpha (failure.alpha); 0: constant critical stretch
  bool force_on_break_ = false;                    // failure.force_on_breaking_step
  mutable std::vector<double> sa_prev_, sa_next_;  // per node of the block: s0 (previous, next)
  // Statistical strength: the Weibull modulus (0: none), the seed, and each node's s00 (laid
  // out as sa_prev_).
  double weibull_ = 0;
  std::uint64_t strength_seed_ = 0;
  mutable std::vector<double> strength_;
  // Whether the per-node criterion (Silling-Askari, force_on_breaking_step or the statistical
  // strength) is on; the per-node arrays sized for the block's layout.
  bool per_node_s0() const { return sa_alpha_ > 0 || force_on_break_ || weibull_ > 0; }
  void size_per_node(const Model& m, const BlockInfo& blk) const;
  Influence influence_;
  // EMU's bond laws (pmb_inelastic.cpp): micro-plastic yield stretch (+infinity: elastic) and
  // the damping time of visco-micro-elastic bonds (0: none), and their state.
  double s_yield_ = kNoFailure, damping_time_ = 0;
  StateArray *plastic_ = nullptr, *plastic_work_ = nullptr, *stretch_prev_ = nullptr,
             *viscous_work_ = nullptr;
  mutable PmbRows rows_;  // the vector kernels' scratch (PmbRows), rewritten by every call
};

// Statistical strength: node n's factor on s0, Weibull with modulus k (k > 0) and scale
// 2^(1/k) / Gamma(1 + 1/k), from a splitmix64 hash of (seed, n): the same for a node on any
// number of ranks. A bond takes the smaller factor of its two nodes; the smaller of two such
// draws is Weibull with modulus k and mean 1, so the bonds' critical stretches have mean s0.
double weibull_strength(std::uint64_t seed, std::uint64_t node, double k);

// The yield stretch of micro-plastic bonds whose fully yielded state under uniaxial stress
// carries sigma_y (kappa the bulk-like modulus: 3D K, 2D k2): 3D s_Y = sigma_y / (2.749 K), 2D
// s_Y = sigma_y / (1.882 k2) (docs/theory.md).
double micro_plastic_yield_stretch(double sigma_y, double kappa, const MaterialContext& ctx);

// EMU's inelastic bond laws on the block's PMB bonds (the stretch criterion, bond weights,
// thermal strain, several blocks; bonds to other blocks stay elastic bonds of the pair):
//   micro-plastic (s_yield finite): per bond the plastic stretch s_p, kept within
//     |s - s_p| <= s_Y, force c w (s - s_p); plastic work 1/2 c w (s - s_p) ds_p |xi| V_j;
//   visco-micro-elastic (tau > 0): force c w (s + tau ds/dt), ds/dt = (s - s(n)) / dt with s(n)
//     the bond's stretch at the last committed step (0 at dt = 0); viscous dissipation
//     1/2 c w tau (ds/dt) (s - s(n)) |xi| V_j.
// Both ends of a bond compute the same stretch and the same state. Strain energy
// 1/4 c w (s - s_p)^2 |xi| V_j; a bond breaks when s > s0.
struct InelasticBonds {
  double s_yield = kNoFailure, tau = 0;
  StateArray *plastic = nullptr, *plastic_work = nullptr, *stretch_prev = nullptr,
             *viscous_work = nullptr;
  // Statistical strength: node n's critical stretch strength[n - strength_base] (its block's
  // nodes, or every local node in a distributed run); a bond within the block breaks above the
  // smaller of its ends'. Null: s0 for every bond.
  const double* strength = nullptr;
  std::size_t strength_base = 0;
};
void pmb_forces_inelastic(Model& m, std::size_t begin, std::size_t end, double c, double s0,
                          double alpha, const BondPairs* pairs, bool energy,
                          const InelasticBonds& in);

// The PMB kernel, exposed for benchmarks and tests: one pass over the bonds of nodes
// [begin, end). With pairs given (more than one block), each bond takes its pair's c and s0;
// otherwise c and s0.
void pmb_forces(Model& m, std::size_t begin, std::size_t end, double c, double s0,
                const BondPairs* pairs, bool energy, PmbRows* rows = nullptr);

// The same with per-bond weights (m.bond_scale) and thermal strain (m.temperature_change, alpha
// the expansion coefficient; pairs->alpha across blocks). AVX-512 or AVX2 where the build has it,
// except with thermal strain or the energy criterion; the sums in family order either way.
// With crit.wc > 0, bonds within the block break by the energy criterion: 1/2 c omega s^2 |xi|
// >= wc with s > 0, omega the influence function (not the partial-volume fraction, which weighs
// the bond's energy and its critical energy alike); bonds to other blocks keep their pair's
// critical stretch.
struct EnergyCriterion {
  double wc = 0;
  Influence influence = Influence::Constant;
  double horizon = 0;
};
// Silling-Askari critical stretch (LAMMPS peri/pmb): a bond i-j within the block breaks when
// s > min(s0_i, s0_j), s0 of the previous evaluation (s0_prev, indexed from node `base`); this
// pass writes s0_next[i] = s00 - alpha min_k s_ik over the bonds of i intact at its start
// (+infinity for a node without intact bonds). alpha = 0 and s0_prev = s00 give the plain test.
// With force_on_breaking_step (LAMMPS's order: force, then the failure test), a bond that
// breaks in this pass still adds its force (not its strain energy, which goes to dissipation).
struct SillingAskari {
  double s00 = 0, alpha = 0;
  std::size_t base = 0;
  const double* s0_prev = nullptr;
  double* s0_next = nullptr;
  bool force_on_breaking_step = false;
  std::size_t size = 0;  // s0_prev holds the local nodes [base, base + size)
  // Statistical strength (failure.weibull_modulus): each node's own s00, indexed like s0_prev;
  // null: s00 for every node.
  const double* s00_node = nullptr;
};
// Fills rows (PmbRows) for the vector kernels: (x, y, z, V) and (u, v, w, s0) per local node,
// s0 from sa where it covers the node, else 0.
void pack_pmb_rows(const Model& m, const SillingAskari* sa, PmbRows& rows);
void pmb_forces_general(Model& m, std::size_t begin, std::size_t end, double c, double s0,
                        double alpha, const BondPairs* pairs, bool energy,
                        const EnergyCriterion& crit = {}, const SillingAskari* sa = nullptr,
                        PmbRows* rows = nullptr);
// The scalar path of pmb_forces_general, every case (for tests: the vector path must give its
// bits).
void pmb_forces_general_scalar(Model& m, std::size_t begin, std::size_t end, double c, double s0,
                               double alpha, const BondPairs* pairs, bool energy,
                               const EnergyCriterion& crit = {}, const SillingAskari* sa = nullptr);

}  // namespace peridot
