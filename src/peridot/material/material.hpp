#pragma once
// The material interface. A material computes the force density of the nodes of one block
// from their families, breaking bonds by its failure law in the same pass (so that no second
// sweep over bonds is needed), and reports what the time-step bound and the pairing of bonds
// across blocks need.
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "peridot/core/error.hpp"
#include "peridot/material/parameters.hpp"
#include "peridot/model/model.hpp"
#include "peridot/model/state.hpp"

namespace peridot {

struct FailureParams {
  enum class Kind { None, CriticalStretch, FractureEnergy };
  Kind kind = Kind::None;
  double value = 0;  // critical stretch (-) or fracture energy G0 (J/m^2)
  // FractureEnergy only: break a bond when its stored energy reaches the critical bond energy
  // w_c implied by G0 (critical_bond_energy), instead of at the critical stretch.
  bool energy_criterion = false;
  // Silling-Askari (LAMMPS peri/pmb): s0_i = s0 - alpha s_min_i, s_min_i the least stretch of
  // node i's intact bonds at the previous evaluation; a bond breaks when s > min(s0_i, s0_j).
  // PMB, stretch criterion only; 0: the constant critical stretch.
  double alpha = 0;
  // LAMMPS PERI's order: a bond that breaks still applies its force in that evaluation (PMB).
  bool force_on_breaking_step = false;
};

// Influence function omega(|xi|) of a bond: constant 1, linear 1 - r/delta, inverse delta/r,
// gaussian exp(-(r/delta)^2).
enum class Influence { Constant, Linear, Inverse, Gaussian };
double influence(Influence kind, double r, double horizon);
// I_n = int_0^delta omega(r) r^n dr (the moments that calibrate micromoduli and weighted volumes).
double influence_moment(Influence kind, int n, double horizon);

// Where a material lives: its block's horizon and spacing, and the model's dimension.
struct MaterialContext {
  double horizon = 0, spacing = 0;
  int dimension = 3;
  double thickness = 0;  // 2D
  bool plane_strain = false;
};

// What a deck says of a material. The keys every model shares are also given typed (density, the
// moduli, failure, influence, thermal expansion, weighted volume); `values` holds every key of the
// model's declaration (Material parameters(), checked by the deck reader), for the keys only one
// model has.
struct MaterialParams {
  std::string name;
  std::string model;
  double density = 0;
  std::optional<double> bulk_modulus, youngs_modulus, shear_modulus, poissons_ratio;
  FailureParams failure;
  Influence influence = Influence::Constant;
  double thermal_expansion = 0;           // 1/K
  bool analytic_weighted_volume = false;  // state-based models: m from the continuum integral
  SourceLoc loc;
  ParamValues values;
};

// Fills the shared typed fields of p from p.values (the keys the model's declaration has), with
// the checks that involve several keys: exactly one of critical_stretch and fracture_energy, the
// energy criterion with fracture_energy, alpha with the stretch criterion.
void resolve_shared_params(MaterialParams& p);

// Parameters of bonds between (or within) blocks: micromodulus c and critical stretch s0 for
// every ordered pair of blocks (symmetric), and per block what a state-based kernel needs of
// its neighbours' blocks. Bonds between a state-based and a bond-based block act as PMB bonds
// of the pair's micromodulus (and do not enter dilatations).
struct BondPairs {
  std::size_t num_blocks = 0;
  std::vector<double> c, s0;
  std::vector<std::uint8_t> state_based;  // per block
  std::vector<double> state_a, state_b;   // per block: t = omega (a |xi| theta/m + b e/m)
  std::vector<double> alpha;              // per block: thermal expansion (1/K)
  // Per block: 1 when no bond of its nodes reaches another block (on any rank), so that its
  // kernels may take the one-block path, whose numbers are the same formulas.
  std::vector<std::uint8_t> isolated;
  // Whether the bonds of block b need the per-pair tables.
  bool mixed(std::size_t b) const {
    return num_blocks > 1 && !(b < isolated.size() && isolated[b]);
  }
  double c_of(std::size_t a, std::size_t b) const { return c[a * num_blocks + b]; }
  double s0_of(std::size_t a, std::size_t b) const { return s0[a * num_blocks + b]; }
};

// How a force evaluation runs: given to every force call (Problem::compute_forces, each
// Material's compute_forces), so that no kernel reads a run mode from the Model.
struct ForceCall {
  bool energy = false;  // also write strain_energy_density (and the contact energy)
  // Quasi-static equilibrium iterations: bonds hold whatever their stretch (no failure law, no
  // energy criterion, no per-node critical stretch update); bonds break only in an evaluation
  // without it, between solves.
  bool hold_bonds = false;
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
  // Critical stretch of the failure law; +infinity when bonds never break. With the energy
  // criterion, the critical stretch G0 implies for the stretch criterion (used for bonds to other
  // blocks).
  virtual double critical_stretch() const = 0;
  virtual Influence influence_function() const = 0;
  virtual double thermal_expansion() const = 0;
  // State-based models: passes over the bonds per force evaluation (the per-node state of
  // every node is complete between passes: the ghost-exchange point), and the coefficients of
  // t = omega (a |xi| theta/m + b e/m). Bond-based: one pass.
  virtual bool state_based() const { return false; }
  virtual int passes() const { return 1; }
  virtual double state_a() const { return 0; }
  virtual double state_b() const { return 0; }
  // Uses the continuum weighted volume instead of the lattice sum (state-based models).
  virtual bool analytic_weighted_volume() const { return false; }
  // Ordinary state-based models other than LPS (elastic_plastic, viscoelastic):
  // they take the weighted volume m (Model::weighted_volume) over the bonds within their own
  // block, and the Problem computes it at setup. Their bonds to other blocks act as PMB bonds of
  // the pair's micromodulus (BondPairs).
  virtual bool own_weighted_volume() const { return false; }
  // Force density of every node in blk (overwrites m.f for those nodes). With call.energy, also
  // writes m.strain_energy_density. Bonds that fail are marked broken in m.intact and their
  // stored energy is added to m.dissipated; with call.hold_bonds no bond fails (pairs then holds
  // +infinity for every critical stretch: Problem::compute_forces).
  virtual void compute_forces(Model& m, const BlockInfo& blk, const BondPairs& pairs,
                              const ForceCall& call, int pass) const = 0;

  // Capabilities and internal state (the generic parts of Peridot ask these; a model that
  // declares nothing is a stateless elastic model with the Silling-Askari time step).
  //
  // The arrays this model keeps for its block (model/state.hpp): the Problem allocates them
  // after setup, then calls bind so that the model can keep pointers to them (the arrays never
  // move; commit swaps their buffers, so read them through the StateArray each evaluation).
  virtual std::vector<StateField> state_fields() const { return {}; }
  virtual void bind(MaterialState& /*state*/, std::size_t /*block*/) {}
  // Called once after bind, when the geometry is complete (families, bond weights, pre-cracks,
  // ghosts and Model::halo): a model checks what only the geometry shows and precomputes what
  // it needs (a stable time step). It must behave as a collective (every rank calls it): an
  // input error is thrown on every rank as std::invalid_argument, which the Problem reports at
  // the block's deck location.
  virtual void setup(const Model& /*m*/, const BondPairs& /*pairs*/, std::size_t /*block*/) {}
  // Distributed runs, between pass after_pass and the next: exchanges the per-node scratch of
  // this model's kernels that its next pass reads at the ghosts (LPS: its state rows). A
  // collective: the Problem calls it for every block on every rank.
  virtual void exchange_scratch(const par::Halo& /*halo*/, int /*after_pass*/) const {}
  // Bytes of the kernels' scratch this model holds (what `peridot check` reports with the
  // model's arrays).
  virtual std::size_t scratch_bytes() const { return 0; }
  // solver/tangent.cpp assembles this model's tangent stiffness (quasi-static Newton).
  virtual bool has_tangent() const { return false; }
  // The stable time step of this model's nodes, given the elastic Silling-Askari bound of its
  // nodes (a viscous bond law lowers it).
  virtual double stable_time_step(double elastic_bound) const { return elastic_bound; }
  // Per-node values the model keeps itself between force evaluations, outside MaterialState
  // (PMB's Silling-Askari critical stretches, which advance with every evaluation, not with
  // commits): what a checkpoint saves and restores (run/checkpoint.hpp). values[i - base] is
  // node i's, for the block's owned nodes; allocated here when the model has not yet.
  struct KeptValues {
    std::string name;
    std::vector<double>* values = nullptr;
    std::size_t base = 0;
  };
  virtual std::vector<KeptValues> kept_values(const Model& /*m*/, const BlockInfo& /*blk*/) {
    return {};
  }
};

inline constexpr double kNoFailure = std::numeric_limits<double>::infinity();

// The registry: builds the named model for a block of the given horizon. Errors name the
// deck location in params.loc.
std::unique_ptr<Material> make_material(const MaterialParams& params, const MaterialContext& ctx);

// The bulk-like moduli of a (K, G) material in the model's dimension: 3D K; 2D the plane
// modulus kappa2 = 9KG/(3K+4G) in plane stress, K + G/3 in plane strain.
double plane_bulk_modulus(double K, double G, const MaterialContext& ctx);
// PMB micromodulus matching bulk-like modulus kappa (3D: K, 2D: kappa2) for the influence
// function: 3D c = 18K/(4 pi I_3), 2D c = 8 kappa2/(2 pi h I_2).
double pmb_micromodulus(double kappa, Influence w, const MaterialContext& ctx);
// Critical stretch from G0 for a PMB bond of micromodulus c: the work to break every bond
// across a plane equals G0. 3D G0 = (pi/2) c s0^2 I_4; 2D G0 = h c s0^2 I_3.
double pmb_critical_stretch(double G0, double c, Influence w, const MaterialContext& ctx);
// Critical bond energy of the energy criterion (Foster, Silling & Chen 2011): a bond breaks when
// its stored energy 1/2 c omega s^2 |xi| (per unit volume squared, tension only) reaches w_c.
// A constant w_c takes G0 to break every bond across a plane when 3D G0 = pi w_c delta^4 / 4,
// 2D G0 = 2 h w_c delta^3 / 3 (the same integral that gives pmb_critical_stretch).
double critical_bond_energy(double G0, const MaterialContext& ctx);
// The critical stretch of a failure law: none (+infinity), given, or from G0 through
// pmb_critical_stretch with the bond's micromodulus c.
double critical_stretch_of(const FailureParams& failure, double c, Influence w,
                           const MaterialContext& ctx);
// Continuum weighted volume: 3D 4 pi I_4; 2D h 2 pi I_3.
double analytic_weighted_volume(Influence w, const MaterialContext& ctx);

// Bulk and shear moduli from any two of bulk_modulus, shear_modulus, youngs_modulus and
// poissons_ratio (exactly two must be given). Errors name params.loc.
struct IsotropicModuli {
  double K, G;
};
IsotropicModuli isotropic_moduli(const MaterialParams& params);

// Names the registry knows, for error messages.
std::vector<std::string> material_models();
// The deck keys of a registered model (its declaration), or null for an unknown name.
const std::vector<ParamSpec>* material_parameters(const std::string& model);

}  // namespace peridot
