// QuasiStaticSolver's linear algebra (solver/quasi_static.hpp): Newton's linear solves (the LDLT
// factorisation of the assembled tangent, kept while it converges fast; conjugate gradients;
// the hand-over to newton_krylov's PETSc solve) and the solver state a checkpoint keeps, with
// the kept factorisation computed again at the state it was computed at.
#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cmath>

#include "peridot/solver/quasi_static.hpp"
#include "peridot/solver/tangent.hpp"

namespace peridot {

struct QuasiStaticSolver::Factor {
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt;
  bool valid = false;
  // The state it was computed at (a checkpoint computes it again there).
  std::vector<double> u;
  std::vector<std::uint8_t> intact;
};

namespace {
// The tangent at the model's state, with a small diagonal shift that keeps rigid-body modes of
// unconstrained directions solvable.
void assemble_shifted(const Model& m, const BondPairs& pairs,
                      const std::vector<std::int64_t>& free_index, std::int64_t n_free,
                      Eigen::SparseMatrix<double>& K) {
  assemble_tangent(m, pairs, free_index, n_free, K);
  double diag = 0;
  for (Eigen::Index k = 0; k < K.rows(); ++k) diag += std::abs(K.coeff(k, k));
  diag = K.rows() ? diag / static_cast<double>(K.rows()) : 1.0;
  for (Eigen::Index k = 0; k < K.rows(); ++k) K.coeffRef(k, k) += 1e-9 * diag;
}
}  // namespace

bool QuasiStaticSolver::linear_solve(const Eigen::VectorXd& rhs, Eigen::VectorXd& du, bool& stale,
                                     double rtol) {
  stale = false;
  if (opts_.method == QuasiStaticOptions::Method::NewtonKrylov) return krylov_solve(rhs, du, rtol);
  const bool direct = opts_.linear == QuasiStaticOptions::Linear::Ldlt;
  if (!factor_) factor_ = std::make_shared<Factor>();
  Factor& F = *factor_;
  // The LDLT factorisation is kept while it keeps cutting the residual tenfold per iteration
  // (modified Newton; also across load steps and bond breaks); otherwise the tangent is
  // assembled anew.
  const bool reuse = direct && F.valid;
  Eigen::SparseMatrix<double> K;
  bool ok = true;
  if (!reuse) assemble_shifted(m_, pairs_, free_index_, n_free_, K);
  if (direct) {
    if (!reuse) {
      F.ldlt.compute(K);
      F.valid = F.ldlt.info() == Eigen::Success;
      ok = F.valid;
      F.u = m_.u;
      F.intact = m_.intact;
    }
    stale = reuse;
    if (ok) du = F.ldlt.solve(rhs);
  } else {
    Eigen::ConjugateGradient<Eigen::SparseMatrix<double>, Eigen::Lower | Eigen::Upper> cg;
    cg.setTolerance(std::min(1e-3 * opts_.tolerance, 1e-8));
    cg.setMaxIterations(std::max<Eigen::Index>(1000, 4 * n_free_));
    cg.compute(K);
    du = cg.solve(rhs);
    ok = cg.info() == Eigen::Success;
  }
  if (!ok || !du.allFinite()) {
    F.valid = false;
    return false;
  }
  return true;
}

void QuasiStaticSolver::drop_factor() {
  if (factor_) factor_->valid = false;
}

#ifndef PERIDOT_HAVE_PETSC
// The deck refuses newton_krylov in a build without PETSc (config/deck_solver.cpp).
bool QuasiStaticSolver::krylov_solve(const Eigen::VectorXd&, Eigen::VectorXd&, double) {
  linear_message_ = "newton_krylov needs a build with PETSc";
  return false;
}
#endif

QuasiStaticSolver::Saved QuasiStaticSolver::saved() const {
  Saved s;
  s.time = time_;
  s.step = step_;
  s.external_work = external_work_;
  s.peak_reaction = peak_reaction_;
  s.u_last = u_last_;
  s.lambda = lambda_;
  s.reaction = reaction_;
  if (factor_ && factor_->valid) {
    s.factor_u = factor_->u;
    s.factor_intact = factor_->intact;
  }
  return s;
}

void QuasiStaticSolver::restore(const Saved& s) {
  time_ = s.time;
  step_ = s.step;
  external_work_ = s.external_work;
  peak_reaction_ = s.peak_reaction;
  u_last_ = s.u_last;
  lambda_ = s.lambda;
  reaction_ = s.reaction;
  if (loads_.has_body_force()) loads_.body_force(m_, time_, body_);
  update_body_norm();
  if (loads_.temperature_varies()) loads_.temperature_change(m_, time_, m_.temperature_change);
  m_.history_dt = 0;
  factor_.reset();
  krylov_.reset();  // newton_krylov assembles its preconditioner anew
  if (!s.factor_u.empty()) {
    // The kept factorisation, computed again at the state it was computed at.
    factor_ = std::make_shared<Factor>();
    std::vector<double> u = s.factor_u;
    std::vector<std::uint8_t> intact = s.factor_intact;
    m_.u.swap(u);
    m_.intact.swap(intact);
    Eigen::SparseMatrix<double> K;
    assemble_shifted(m_, pairs_, free_index_, n_free_, K);
    factor_->ldlt.compute(K);
    factor_->valid = factor_->ldlt.info() == Eigen::Success;
    m_.u.swap(u);
    m_.intact.swap(intact);
    factor_->u = s.factor_u;
    factor_->intact = s.factor_intact;
  }
}

}  // namespace peridot
