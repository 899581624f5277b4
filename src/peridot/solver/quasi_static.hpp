#pragma once
// Quasi-static loading: the prescribed displacements g(x, y, z, t) are applied over load
// steps t_k = k T / N (T = final_time, the last value of the load parameter t). At each step:
//
//   1. prescribed dofs take g(t_k); free dofs start from the last equilibrium plus the last
//      step's increment (a linear predictor);
//   2. equilibrium with every bond held (no failure test): find u with f(u) = 0 on the free
//      dofs, by adaptive dynamic relaxation or by Newton's method;
//   3. bonds whose stretch passes their critical stretch break (all at once, at the
//      equilibrium state), and step 2 is repeated, until no bond breaks or max_break_passes;
//      with break_during_relaxation = r > 0, relaxation also breaks them at every iteration
//      whose relative residual is below r, so that a running crack advances within one solve
//      instead of one re-solve per row of bonds (the end state is still an equilibrium in
//      which no intact bond is past its critical stretch); break_during_newton = r does the
//      same at Newton's iterates (one Newton iteration per row of bonds instead of a solve;
//      each such iterate counts as one of the step's max_break_passes passes);
//   4. reactions R = -(f - b) V on the prescribed dofs, and the work they did.
//
// Convergence: ||f V||_2 over the free dofs <= tolerance x the reference force, the larger of
// ||R||_2 now and the largest ||R||_2 of the run so far (and ||b V||_2 under body forces).
//
// Adaptive dynamic relaxation (Kilic & Madenci 2010), with a fictitious step of 1:
//   v(n+1/2) = [(2 - c_n) v(n-1/2) + 2 f(n) / L] / (2 + c_n),  u(n+1) = u(n) + v(n+1/2),
//   c_n = 2 sqrt(u^T K1 u / u^T u), K1_ii = -(f_i(n) - f_i(n-1)) / (L_i v_i(n-1/2)),
// with a diagonal fictitious density L_i = D lambda Sum_j c_ij w_ij V_j / |xi_ij|, where
// lambda/4 is the largest eigenvalue of (Sum c w V/|xi|)^-1 K estimated by power iteration
// (so that L K^-1 has its eigenvalues below 4, the stability limit) and D = density_factor.
// A relaxation whose residual grows a thousandfold restarts from the solve's start with
// L four times heavier (up to 4 times), and reports it.
//
// Newton: K du = f V with K = -d(f V)/du assembled analytically (solver/tangent.hpp), solved
// by Eigen's SimplicialLDLT or conjugate gradients; a backtracking line search on ||f V||
// (halving, up to 10 times); a failed factorisation, line search or iteration limit falls
// back to relaxation from the last iterate. The LDLT factorisation is kept across iterations,
// bond breaks and load steps while each iteration with it cuts the residual at least tenfold
// (modified Newton); otherwise the tangent is assembled and factorised anew.
#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "peridot/loading/loads.hpp"
#include "peridot/material/material.hpp"
#include "peridot/model/model.hpp"
#include "peridot/solver/newton_krylov.hpp"

namespace peridot {

struct QuasiStaticOptions {
  enum class Method { Relaxation, Newton, NewtonKrylov };
  enum class Linear { Ldlt, Cg };
  Method method = Method::Relaxation;
  Linear linear = Linear::Ldlt;
  KrylovOptions krylov;  // newton_krylov (solver/newton_krylov.hpp)
  bool newtonian() const { return method != Method::Relaxation; }
  long steps = 1;
  double final_time = 1;
  double tolerance = 1e-6;
  long max_iterations = 0;  // per solve; 0: 200000 (relaxation), 30 (Newton)
  long max_break_passes = 100;
  double density_factor = 1.5;
  // Relaxation: > 0 lets bonds break during the iterations once the relative residual is
  // below this value (the break passes at equilibrium still follow); 0: only at equilibrium.
  double break_during_relaxation = 0;
  // Newton (newton, newton_krylov): > 0 lets bonds break at every Newton iterate whose relative
  // residual is below this value, and the linear solves aim at that residual while bonds break
  // (the break passes at equilibrium still follow); 0: only at equilibrium.
  double break_during_newton = 0;
};

struct LoadStepReport {
  long iterations = 0;     // summed over the step's equilibrium solves
  double residual = 0;     // relative residual of the last solve
  bool converged = true;   // every solve of the step converged
  long break_passes = 0;   // re-solves after bonds broke
  long newton_breaks = 0;  // Newton iterates at which bonds broke (break_during_newton)
  // break_passes + newton_breaks reached max_break_passes: no more bonds broke in this step.
  bool break_capped = false;
  long fallbacks = 0;   // Newton solves that fell back to relaxation
  long restarts = 0;    // relaxations restarted with a heavier density
  std::string message;  // why a solve failed, or what was done about it
};

class QuasiStaticSolver {
 public:
  // forces(call, body_force): fills m.f (internal + body force density). The solver holds the
  // bonds (call.hold_bonds) in its equilibrium iterations, and lets the failing ones break in
  // one evaluation between solves.
  using ForceFn = std::function<void(const ForceCall& call, const std::vector<double>* body_force)>;

  QuasiStaticSolver(Model& m, const Loads& loads, const BondPairs& pairs, ForceFn forces,
                    QuasiStaticOptions opts);

  // Load parameter t = 0: prescribed values at 0 and the equilibrium there.
  LoadStepReport initialize(bool energy);
  // The next load step; energy: strain energy densities at the final state.
  LoadStepReport step(bool energy);

  double time() const { return time_; }
  long step_count() const { return step_; }
  double external_work() const { return external_work_; }
  // Per prescribed dof (Loads::dofs order): the force the constraint applies, -(f - b) V (N).
  const std::vector<double>& reaction() const { return reaction_; }
  const std::vector<double>& body_force() const { return body_; }
  const QuasiStaticOptions& options() const { return opts_; }
  // newton_krylov: the Krylov iterations of the run so far (each one force evaluation).
  long linear_iterations() const { return linear_iterations_; }

  // What a checkpoint keeps between load steps (run/checkpoint.hpp), in this process's node and
  // dof order. Newton's kept factorisation is kept as the state it was computed at (factor_u,
  // factor_intact; empty when none is kept) and computed again there on restore, so that the
  // continued run reuses the same matrix as the uninterrupted one.
  struct Saved {
    double time = 0;
    long step = 0;
    double external_work = 0, peak_reaction = 0;
    std::vector<double> u_last, lambda, reaction;
    std::vector<double> factor_u;
    std::vector<std::uint8_t> factor_intact;
  };
  Saved saved() const;
  // After initialize() and once the model's arrays hold the checkpoint's state.
  void restore(const Saved& s);

 private:
  struct Solve {
    long iterations = 0;
    double residual = 0;
    bool converged = false, diverged = false;
    // The bonds were let break at the final state already (break_during_newton), and none did.
    bool breaks_checked = false;
    std::string message;
  };
  LoadStepReport equilibrate(bool energy);
  Solve solve(LoadStepReport& rep);
  Solve relax(LoadStepReport& rep);
  Solve relax_once(long max_iterations);
  Solve newton(LoadStepReport& rep);
  bool break_bonds();  // one evaluation that lets bonds break; true when some did
  // The load step's break passes (re-solves after breaking at equilibrium and Newton iterates
  // that broke bonds) are fewer than max_break_passes.
  bool break_passes_left(const LoadStepReport& rep) const {
    return rep.break_passes + rep.newton_breaks < opts_.max_break_passes;
  }
  // One Newton direction: K du = rhs over the free dofs (rtol: for an iterative solver);
  // stale: du came from a factorisation kept from an earlier iterate.
  bool linear_solve(const Eigen::VectorXd& rhs, Eigen::VectorXd& du, bool& stale, double rtol);
  bool krylov_solve(const Eigen::VectorXd& rhs, Eigen::VectorXd& du, double rtol);
  void drop_factor();
  void forces();                 // held bonds, into m.f
  double residual_norm() const;  // ||f V|| over free dofs
  // The Euclidean norm of the reactions of every rank's prescribed dofs.
  static double reaction_norm(const std::vector<double>& r);
  double reference_norm();  // the force the tolerance is relative to
  void compute_reaction(std::vector<double>& out) const;
  void estimate_density();
  void update_body_norm();

  Model& m_;
  const Loads& loads_;
  const BondPairs& pairs_;
  ForceFn forces_;
  bool hold_ = false;  // whether its force evaluations hold the bonds
  QuasiStaticOptions opts_;
  double time_ = 0;
  long step_ = 0;
  double external_work_ = 0;
  double peak_reaction_ = 0, body_norm_ = 0;
  std::vector<std::uint8_t> fixed_;  // per dof: 1 when prescribed
  std::vector<std::int64_t> free_index_;
  std::int64_t n_free_ = 0;
  std::vector<double> lambda_;  // fictitious density per node
  struct Factor;                // Newton's kept LDLT factorisation
  std::shared_ptr<Factor> factor_;
  std::shared_ptr<NewtonKrylov> krylov_;  // newton_krylov's PETSc solver
  std::string linear_message_;            // why the last linear solve failed
  long linear_iterations_ = 0;            // Krylov iterations (newton_krylov), in all
  std::vector<double> body_, body_prev_, reaction_, reaction_prev_, u_prev_, u_last_;
};

}  // namespace peridot
