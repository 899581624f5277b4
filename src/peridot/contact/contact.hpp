#pragma once
// Short-range contact between nodes that share no intact bond (with `bonded`, between any two
// nodes, as LAMMPS PERI and EMU apply it), and rigid surfaces (planes and sphere indenters) that
// push nodes with a penalty force.
//
// Node-node contact: a repulsive pair force density on node i from node j at current distance
// r < R_ij,
//   f_i = -A (R_ij - r) V_j (y_j - y_i) / r,
//   A = 9k / (pi delta^5)          (form peridigm: 9k/(pi delta^4) (R_c - r)/delta V_j),
//   A = 15 * 18k / (pi delta^5)    (form pmb: LAMMPS PERI's 15 c V_j (R - r)/delta, c = 18k/(pi
//                                   delta^4)),
// with potential A V_i V_j (R_ij - r)^2 / 2 per pair. R_ij is the contact radius R_c, or
// min(R_c, 0.9 |X_j - X_i|) for form pmb and for pairs within one block (self-contact), so that
// two nodes whose bond has broken feel no force at their reference distance.
//
// The candidate pairs come from a cell-list search over current positions within the search
// radius, every search_every force evaluations and whenever the nodes have moved far enough
// (per block pair, max displacement of a + max displacement of b since the search > skin =
// search radius - contact radius) that a pair outside the list could have come into contact.
// The list is full (each pair at both ends); each node sums its own partners in order, so the
// forces do not depend on the thread count.
//
// Rigid surfaces: force density on a node of the blocks they act on,
//   plane (point p(t), unit normal n, the solid half-space is (y - p).n < 0): d = (y - p).n,
//     f = K d^2 n for d < 0, potential density K |d|^3 / 3;
//   sphere indenter (centre c(t), radius R): r = |y - c|, f = K (R - r)^2 (y - c)/r for r < R,
//     potential density K (R - r)^3 / 3 (LAMMPS fix indent's K (r - R)^2, per unit volume).
// The work a moving surface does on the nodes, sum of F . dp by the trapezoidal rule over force
// evaluations, is external work.
//
// Coulomb friction (coefficient mu per surface and per block pair; Peridigm's "Friction
// Coefficient"). With N the magnitude of the normal (penalty) force and w_t the tangential
// velocity of the node relative to the surface, or of node i relative to node j,
//   F_t = -min(mu N, m* |w_t| / dt) w_t / |w_t|          (0 where w_t = 0),
// with m* the node's mass rho_i V_i against a surface and the pair's reduced mass
// m_i m_j / (m_i + m_j) between nodes; a surface's velocity is (p(t) - p(t - dt)) / dt from its
// position expressions. Why these: during a force evaluation at t(n+1) the explicit solver's
// velocities are the mid-step v(n+1/2) = (u(n+1) - u(n)) / dt, so the difference of the
// surface's positions over the same step is the relative velocity the integrator sees, exactly
// and deterministically (no state: a restart evaluates the same two expressions), where the
// derivative p'(t(n+1)) would be half a step off. The force F_t changes w_t by dt F_t / m*
// until the next evaluation (the two half kicks), so the cap m* |w_t| / dt (the one-step stick
// limit) is the largest force that cannot reverse the sliding direction: a node at rest on the
// surface feels nothing and one coming to rest stops instead of chattering; a sliding node
// (|w_t| > mu N dt / m*) feels exactly mu N. No parameter needs choosing, unlike a smooth
// min(1, |w_t| / v_reg) factor. A tangential load T below mu N leaves a creep velocity
// |w_t| = T dt / m* (the limit's only trace). Between nodes the force is computed from the
// pair's own data (symmetric in i, j, bitwise), so F_t on j is -F_t on i (but for the rounding
// of each end's division by its own volume). Without a time step (the evaluation at t = 0,
// quasi-static runs, where velocities mean nothing) there is no friction.
// The energy friction dissipates, sum over evaluations of |F_t| |w_t| dt (per pair, half at
// each end), is friction_work(): kinetic + strain + contact energy + friction work = initial
// energy + external work (the moving surfaces' work includes their friction).
#include <array>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "peridot/core/vec3.hpp"
#include "peridot/loading/expression.hpp"
#include "peridot/model/model.hpp"
#include "peridot/parallel/decomposition.hpp"

namespace peridot::contact {

struct Settings {
  enum class Form { Peridigm, Pmb };
  Form form = Form::Peridigm;
  double radius = 0;              // contact radius R_c (m)
  double spring_constant = 0;     // k (Pa)
  double search_radius = 0;       // > radius; the skin is search_radius - radius
  std::optional<double> horizon;  // delta of the formulas; default: each block's own horizon
  long search_every = 10;
  // Also between nodes joined by an intact bond (LAMMPS PERI, EMU): R_ij = min(R_c, 0.9 |xi|)
  // within a block, so a bond pushes only once compressed below 0.9 of its length.
  bool bonded = false;
  // Block pairs in contact (a, b); a == b: self-contact of a block's nodes with no intact bond.
  std::vector<std::array<std::size_t, 2>> pairs;
  std::vector<double> friction;  // per pair: Coulomb coefficient mu (empty: 0 for every pair)
};

struct Surface {
  enum class Kind { Plane, Sphere };
  Kind kind = Kind::Plane;
  std::string name;
  std::vector<Expression> position;   // 3 expressions of t: the plane's point or sphere's centre
  Vec3 normal{0, 0, 1};               // plane: unit normal pointing out of the solid
  double radius = 0;                  // sphere
  double stiffness = 0;               // K (N/m^5)
  double friction = 0;                // Coulomb coefficient mu
  std::vector<std::uint8_t> acts_on;  // per block
  // State after the last force evaluation.
  Vec3 at{};     // position
  Vec3 force{};  // force the nodes exert on the surface (minus the sum of the penalty forces)
};

struct Stats {
  long searches = 0;
  double search_seconds = 0, force_seconds = 0;
  std::size_t candidate_pairs = 0;  // directed pairs in the list after the last search
};

class Contact {
 public:
  // node_contact: whether the settings apply (node-node contact is on).
  Contact(const Model& m, std::optional<Settings> node_contact, std::vector<Surface> surfaces);

  // Adds the contact and surface force densities at the current state (time m.time) into m.f.
  // energy: also evaluate the potential energy.
  void add_forces(Model& m, bool energy);

  double energy() const { return energy_; }      // at the last energy evaluation (J)
  double surface_work() const { return work_; }  // work of moving surfaces on the nodes (J)
  // Energy dissipated by friction so far (J), over every rank.
  double friction_work() const { return friction_work_; }
  // Whether some surface or block pair has a friction coefficient above 0.
  bool friction() const { return node_friction_ || surface_friction_; }
  const std::vector<Surface>& surfaces() const { return surfaces_; }
  const Stats& stats() const { return stats_; }
  bool node_contact() const { return settings_.has_value(); }
  // What a checkpoint keeps (run/checkpoint.hpp), as numbers: the energy, the surfaces' work
  // and, per surface, its position and force and the trapezoid's previous values, then the
  // friction work (a checkpoint written before friction existed lacks it: 0). The candidate
  // list is not kept: after restore() the next evaluation searches anew, which gives the same
  // forces, since a node sums only the candidates in reach, in ascending serial index, whatever
  // else the list holds.
  std::vector<double> saved() const;
  void restore(const std::vector<double>& s);
  // The pair force's coefficient A between blocks a and b (0 without node contact).
  double coefficient(std::size_t a, std::size_t b) const {
    return coef_.empty() ? 0.0 : coef_[a * nb_ + b];
  }
  // The friction coefficient between blocks a and b (0 without node contact).
  double friction_coefficient(std::size_t a, std::size_t b) const {
    return mu_.empty() ? 0.0 : mu_[a * nb_ + b];
  }

 private:
  // Loops over fewer nodes than this run on one thread: a parallel region costs more than they do.
  static constexpr std::size_t kSerialBelow = 1024;

  void search(const Model& m);
  // The nodes contact sees: this rank's, then (distributed runs) other ranks' contact nodes
  // near them, with the plan that refreshes the latter's positions at each evaluation.
  void build_view(const Model& m);
  void refresh_view(const Model& m);
  bool must_search(const Model& m) const;
  // Each returns the potential energy (when asked) and adds the step's friction work, over
  // every rank, to *friction.
  double node_forces(Model& m, bool energy, double* friction);
  double surface_forces(Model& m, bool energy, double* friction);

  std::optional<Settings> settings_;
  std::vector<Surface> surfaces_;
  std::size_t nb_ = 0;
  std::vector<std::uint8_t> active_;  // nb x nb: pair in contact
  std::vector<double> coef_;          // nb x nb: A
  std::vector<double> mu_;            // nb x nb: friction coefficient
  bool node_friction_ = false, surface_friction_ = false;
  std::vector<std::uint8_t> in_contact_;  // per block: takes part in some pair
  // Candidate list (full, CSR over all nodes).
  std::vector<std::uint64_t> off_;
  std::vector<std::uint32_t> partner_;
  std::vector<std::uint64_t> bond_;  // bond index i->j, or kNoBond
  std::vector<double> reach_;        // R_ij
  std::vector<double> y_search_;     // positions at the last search, 3 n
  // The view (see build_view); partner_ indexes it.
  std::vector<double> view_y_, view_x_, view_vol_;
  std::vector<double> view_v_, view_rho_;  // velocities and densities (with node friction)
  std::vector<std::uint16_t> view_block_;
  std::vector<std::uint32_t> view_serial_;
  par::Halo remote_;
  // Search scratch, per thread: the candidates of its nodes (kept between searches).
  struct FoundPair {
    std::uint32_t j;
    std::uint64_t bond;
    double reach;
  };
  std::vector<std::vector<FoundPair>> found_;
  // Per thread, one process: the bond index of each view node in the family being searched.
  std::vector<std::vector<std::uint64_t>> marks_;
  long evaluations_ = 0, last_search_ = -1;
  bool have_prev_ = false;
  std::vector<Vec3> prev_at_, prev_force_;
  double energy_ = 0, work_ = 0;
  double friction_work_ = 0;
  // The time of the last evaluation whose friction work was counted: an evaluation again at the
  // same state (a diverged run's last frame) counts none.
  double friction_counted_at_ = -std::numeric_limits<double>::infinity();
  std::vector<double> scratch_;           // per node energies / surface forces
  std::vector<double> friction_scratch_;  // per node: node contact's friction work of a step
  Stats stats_;
};

inline constexpr std::uint64_t kNoBond = ~std::uint64_t{0};

}  // namespace peridot::contact
