#pragma once
// Prototype microelastic brittle (PMB) bond-based material, 3D (Silling & Askari 2005).
//   f = c s (y_j - y_i)/|y_j - y_i|,   s = (|y| - |xi|)/|xi|,   c = 18 K / (pi delta^4)
// Poisson's ratio is fixed at 1/4, so K = E / (3 (1 - 2/4)) = 2E/3 when E is given.
// Critical stretch given, or from G0: s0 = sqrt(5 G0 / (9 K delta)).
#include "peridot/material/material.hpp"

namespace peridot {

class PmbMaterial final : public Material {
 public:
  PmbMaterial(const MaterialParams& p, double horizon);
  const char* model_name() const override { return "pmb"; }
  double density() const override { return density_; }
  double bulk_modulus() const override { return bulk_; }
  double micromodulus() const override { return c_; }
  double critical_stretch() const override { return s0_; }
  void compute_forces(Model& m, const BlockInfo& blk, const BondPairs& pairs,
                      bool energy) const override;

 private:
  double density_, bulk_, horizon_, c_, s0_;
};

// The PMB kernel, exposed for benchmarks and tests: one pass over the bonds of nodes
// [begin, end). With pairs given (more than one block), each bond takes its pair's c and s0;
// otherwise c and s0.
void pmb_forces(Model& m, std::size_t begin, std::size_t end, double c, double s0,
                const BondPairs* pairs, bool energy);

}  // namespace peridot
