#pragma once
// The material interface. A material computes the force density of the nodes of one block
// from their families, breaking bonds by its failure law in the same pass (so that no second
// sweep over bonds is needed), and reports what the time-step bound and the pairing of bonds
// across blocks need.
#include <cstddef>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "peridot/core/error.hpp"
#include "peridot/model/model.hpp"

namespace peridot {

struct FailureParams {
  enum class Kind { None, CriticalStretch, FractureEnergy };
  Kind kind = Kind::None;
  double value = 0;  // critical stretch (-) or fracture energy G0 (J/m^2)
};

// What a deck says of a material; each model takes what it needs and rejects what it cannot use.
struct MaterialParams {
  std::string name;
  std::string model;
  double density = 0;
  std::optional<double> bulk_modulus, youngs_modulus, shear_modulus, poissons_ratio;
  FailureParams failure;
  SourceLoc loc;
};

// Parameters of bonds between (or within) blocks, for bond-based kernels: micromodulus c and
// critical stretch s0 for every ordered pair of blocks (symmetric).
struct BondPairs {
  std::size_t num_blocks = 0;
  std::vector<double> c, s0;
  double c_of(std::size_t a, std::size_t b) const { return c[a * num_blocks + b]; }
  double s0_of(std::size_t a, std::size_t b) const { return s0[a * num_blocks + b]; }
};

class Material {
 public:
  virtual ~Material() = default;
  virtual const char* model_name() const = 0;
  virtual double density() const = 0;
  virtual double bulk_modulus() const = 0;
  // Micromodulus of the PMB bond with this material's bulk modulus and horizon (used for the
  // Silling-Askari stable time step, and for bonds that cross into another block).
  virtual double micromodulus() const = 0;
  // Critical stretch of the failure law; +infinity when bonds never break.
  virtual double critical_stretch() const = 0;
  // Force density of every node in blk (overwrites m.f for those nodes). When energy is set,
  // also writes m.strain_energy_density. Bonds that fail are marked broken in m.intact and
  // their stored energy is added to m.dissipated.
  virtual void compute_forces(Model& m, const BlockInfo& blk, const BondPairs& pairs,
                              bool energy) const = 0;
};

inline constexpr double kNoFailure = std::numeric_limits<double>::infinity();

// The registry: builds the named model for a block of the given horizon. Errors name the
// deck location in params.loc.
std::unique_ptr<Material> make_material(const MaterialParams& params, double horizon);

// Names the registry knows, for error messages.
std::vector<std::string> material_models();

}  // namespace peridot
