#pragma once
// The typed configuration of a run: what the deck says, checked and with every default filled
// in. Each entry keeps the location of its definition so that later stages (an empty block, a
// node set that selects nothing) can still name the file, line and key.
#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "peridot/core/error.hpp"
#include "peridot/core/vec3.hpp"
#include "peridot/geometry/shape.hpp"
#include "peridot/material/material.hpp"

namespace peridot::config {

struct Discretization {
  int dimension = 3;          // 2: plane model of the given thickness, nodes at z = 0
  double thickness = 0;       // 2D only (m)
  bool plane_strain = false;  // 2D only: plane stress (default) or plane strain
  // Neighbour volumes at the horizon's edge: full cells, the LAMMPS / Madenci-Oterkus linear
  // ramp, or the cell's overlap with the horizon (cell taken as a sphere or disk).
  enum class PartialVolume { None, Linear, Overlap };
  PartialVolume partial_volume = PartialVolume::None;
  bool surface_correction = false;  // energy-based per-direction bond factors near surfaces
  double spacing = 0;
  double horizon_factor = 3.015;
  std::optional<double> horizon;  // overrides horizon_factor * spacing
  double jitter = 0;              // fraction of the spacing
  std::uint64_t seed = 1;
  // Periodic cell (neighbor/periodic.hpp): the axes along which the blocks' bounding box
  // repeats, and the cell's engineering strain rate (1/s) along them.
  std::array<bool, 3> periodic{};
  double periodic_strain_rate = 0;
  // Where the spacing, the horizon (horizon or horizon_factor), the thickness and the periodic
  // axes are set.
  SourceLoc spacing_loc, horizon_loc, thickness_loc, periodic_loc;
  bool is_periodic() const { return periodic[0] || periodic[1] || periodic[2]; }
};

struct Block {
  std::string name;
  std::string material;
  geometry::ShapePtr shape;              // lattice-filled shape, or
  std::optional<std::string> node_file;  // a node file (path resolved against the deck's folder)
  long node_file_block = -1;             // keep only this block column of the file; -1: all
  double spacing = 0;                    // resolved (block override or global)
  double horizon = 0;                    // resolved
  bool rigid = false;                    // moves as one rigid body
  SourceLoc loc;
  SourceLoc spacing_loc, horizon_loc;  // the keys that set spacing and horizon
  // A finite-element mesh (geometry/mesh.hpp) whose path node_file holds: one node per element.
  bool mesh = false;
  // The mesh's group of elements (physical group, element set) that makes the block; empty: all.
  std::string mesh_group;
  SourceLoc mesh_loc, mesh_group_loc;  // the keys nodes.mesh and nodes.group
  // An Exodus II mesh (geometry/exodus_mesh.hpp; `nodes: {exodus: FILE, block_id: N}`): mesh is
  // also set, mesh_loc is nodes.exodus and mesh_group_loc nodes.block_id; -1: every block.
  bool exodus = false;
  long exodus_block_id = -1;
};

struct Precrack {
  Vec3 corner, edge1, edge2;  // the parallelogram corner + a edge1 + b edge2, a, b in [0, 1]
  SourceLoc loc;
};

struct NodeSet {
  std::string name;
  std::vector<std::string> blocks;  // empty: every block
  geometry::ShapePtr region;        // null: the whole of the blocks
  SourceLoc loc;
  // A set of the blocks' meshes (geometry/mesh.hpp) that narrows the set; empty: none.
  std::string mesh_set;
  SourceLoc mesh_set_loc;
};

// What a condition applies to: a node set or a whole block.
struct Target {
  std::string node_set;
  std::string block;
};

struct InitialCondition {
  enum class Kind { Velocity, Displacement };
  Kind kind = Kind::Velocity;
  Target target;
  std::array<std::string, 3> expr;    // expressions of x, y, z
  std::array<SourceLoc, 3> expr_loc;  // where each is given (for errors in their values)
  SourceLoc loc;
};

struct BoundaryCondition {
  enum class Kind { Velocity, Displacement, BodyForce, Temperature, Pressure };
  Kind kind = Kind::Velocity;
  Target target;
  // Per component; absent: not prescribed. Temperature: expr[0] is the temperature change;
  // pressure: expr[0] is the pressure (Pa, positive into the body) on the surface facets.
  std::array<std::optional<std::string>, 3> expr;
  std::array<SourceLoc, 3> expr_loc;  // where each is given (for errors in their values)
  // Pressure only: keep the facets whose outward normal has a positive dot product with it.
  std::optional<Vec3> facing;
  SourceLoc loc;
};

// The bonds between two blocks: by default they take the weaker critical stretch of the two
// materials (and the mean micromodulus); an interface entry gives them their own critical
// stretch, or G0 (critical stretch from the PMB relation with the pair's micromodulus), or
// removes them (bodies that touch without being bonded).
struct Interface {
  enum class Kind { CriticalStretch, FractureEnergy, Unbonded };
  std::string a, b;  // block names
  Kind kind = Kind::CriticalStretch;
  double value = 0;
  SourceLoc loc;
};

struct Solver {
  std::string type = "explicit";
  std::optional<double> final_time, time_step;
  std::optional<long> steps;
  double safety_factor = 0.8;
  // A time step above the stable one is an input error unless this is set (then a warning).
  bool allow_unstable_time_step = false;
  // type quasi_static: load steps over the load parameter t in (0, final_time], equilibrium by
  // relaxation, newton or newton_krylov, bonds broken between equilibrium solves
  // (solver/quasi_static.hpp).
  std::string method = "relaxation";
  std::string linear_solver = "ldlt";
  std::string preconditioner = "gamg";  // newton_krylov: gamg | bjacobi
  // newton_krylov: the preconditioner's matrix keeps the bonds up to this many lattice spacings.
  double preconditioner_radius = 2.0;
  double tolerance = 1e-6;
  long max_iterations = 0;  // per equilibrium solve; 0: the method's default
  long max_break_passes = 100;
  double density_factor = 1.5;
  double break_during_relaxation = 0;  // relative residual below which relaxation breaks bonds
  double break_during_newton = 0;      // the same for Newton's iterates (newton, newton_krylov)
  bool stop_on_failure = true;         // on_failure: stop | continue
  SourceLoc loc;
  SourceLoc final_time_loc, time_step_loc, steps_loc;
  SourceLoc method_loc;  // solver.method (or the solver section when absent)
};

struct Output {
  std::string directory = "out";
  long fields_every = 100;
  long history_every = 10;
  SourceLoc fields_loc;  // fields.every (or where it would be)
  // Checkpoints (run/checkpoint.hpp): every `every` steps and/or every `wall_minutes` of wall
  // time (0: not by that measure), the newest `keep` kept; a run stopped by a signal writes one
  // whatever these say.
  long checkpoint_every = 0;
  double checkpoint_wall_minutes = 0;
  long checkpoint_keep = 2;
  // Fragments (damage/fragments.hpp, run/fragment_output.hpp): off when fragments_every is 0;
  // nodes of damage >= fragments_max_damage are dust.
  long fragments_every = 0;
  double fragments_max_damage = 0.5;
  SourceLoc fragments_loc;
  // output.format (config/exodus_keys.hpp): VTU frames and/or Exodus II (output/exodus.hpp).
  bool vtu = true, exodus = false;
  bool checkpoints() const { return checkpoint_every > 0 || checkpoint_wall_minutes > 0; }
};

// Short-range contact between nodes (docs/input-reference.md, `contact`).
struct Contact {
  bool enabled = false;
  bool pmb_form = false;  // LAMMPS PMB short-range form; else Peridigm's
  double radius = 0, spring_constant = 0, search_radius = 0;
  std::optional<double> horizon;
  long search_every = 10;
  // LAMMPS PERI and EMU's short-range forces: also between nodes joined by an intact bond (which
  // then push once closer than min(R_c, 0.9 |xi|)), so that nodes cannot pass through each other.
  bool bonded = false;
  std::vector<std::array<std::string, 2>> pairs;  // resolved: every pair of distinct blocks
  // Coulomb friction: the section's coefficient, and per pair (resolved: the pair's own or the
  // section's).
  double friction = 0;
  std::vector<double> pair_friction;
  SourceLoc loc;
};

// A rigid plane (`walls`) or sphere indenter (`indenters`).
struct Surface {
  bool sphere = false;
  std::string name;
  std::array<std::string, 3> position;  // expressions of t: the plane's point, sphere's centre
  std::array<SourceLoc, 3> position_loc;
  Vec3 normal;  // plane: unit normal out of the solid
  double radius = 0, stiffness = 0;
  double friction = 0;              // Coulomb coefficient
  std::vector<std::string> blocks;  // empty: every block
  SourceLoc loc;
};

struct Config {
  std::string file;                // the deck's path as given
  std::filesystem::path base_dir;  // its folder: relative paths in the deck resolve here
  Discretization discretization;
  std::vector<Block> blocks;
  std::vector<MaterialParams> materials;
  std::vector<Precrack> precracks;
  std::vector<NodeSet> node_sets;
  std::vector<std::string> no_fail;  // node sets whose bonds never break
  std::vector<Interface> interfaces;
  std::vector<InitialCondition> initial_conditions;
  std::vector<BoundaryCondition> boundary_conditions;
  Solver solver;
  Output output;
  Contact contact;
  std::vector<Surface> surfaces;
  std::string resolved_yaml;  // the deck with every default filled in
  // The resolved deck less what a restart may change (run/checkpoint.hpp): the output section,
  // and for explicit runs the final time and step count.
  std::string physics_yaml;

  const MaterialParams& material(const std::string& name) const;
};

// Parses and checks a deck. Throws InputError naming file, line and key.
Config load_deck(const std::string& path);
Config parse_deck(const std::string& yaml_text, const std::string& file_name,
                  const std::filesystem::path& base_dir);

}  // namespace peridot::config
