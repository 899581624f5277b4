#include "peridot/solver/quasi_static.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "peridot/parallel/comm.hpp"
#include "peridot/parallel/reduce.hpp"
#include "peridot/solver/tangent.hpp"

namespace peridot {

QuasiStaticSolver::QuasiStaticSolver(Model& m, const Loads& loads, const BondPairs& pairs,
                                     ForceFn forces, QuasiStaticOptions opts)
    : m_(m), loads_(loads), pairs_(pairs), forces_(std::move(forces)), opts_(opts) {
  if (opts_.max_iterations <= 0) opts_.max_iterations = opts_.newtonian() ? 30 : 100000;
  fixed_.assign(3 * m_.num_nodes, 0);
  for (const auto& dof : loads_.dofs) fixed_[3 * dof.node + dof.component] = 1;
  // 2D models: z stays 0 (not an unknown: its stiffness would be the geometric part alone).
  if (m_.dimension == 2)
    for (std::size_t i = 0; i < m_.num_nodes; ++i) fixed_[3 * i + 2] = 1;
  free_index_.assign(3 * m_.num_nodes, -1);
  for (std::size_t d = 0; d < fixed_.size(); ++d)
    if (!fixed_[d]) free_index_[d] = n_free_++;
  reaction_.assign(loads_.dofs.size(), 0.0);
}

void QuasiStaticSolver::forces() {
  m_.step_dt = 0;
  forces_(ForceCall{false, hold_}, &body_);
}

double QuasiStaticSolver::residual_norm() const {
  const std::vector<std::uint8_t>& fixed = fixed_;
  const double s = deterministic_sum(m_.num_nodes, [&](std::size_t i) {
    double r = 0;
    for (int c = 0; c < 3; ++c)
      if (!fixed[3 * i + c]) {
        const double fv = m_.f[3 * i + c] * m_.volume[i];
        r += fv * fv;
      }
    return r;
  });
  return std::sqrt(s);
}

void QuasiStaticSolver::compute_reaction(std::vector<double>& out) const {
  out.resize(loads_.dofs.size());
  for (std::size_t k = 0; k < loads_.dofs.size(); ++k) {
    const std::size_t i = loads_.dofs[k].node, d = 3 * i + loads_.dofs[k].component;
    out[k] = -(m_.f[d] - (body_.empty() ? 0.0 : body_[d])) * m_.volume[i];
  }
}

double QuasiStaticSolver::reaction_norm(const std::vector<double>& r) {
  std::vector<double> sq(r.size());
  for (std::size_t k = 0; k < r.size(); ++k) sq[k] = r[k] * r[k];
  return std::sqrt(par::reproducible_sum(sq.data(), sq.size()));  // over every rank
}

namespace {
// ||f V|| over the reference force; 0 when there is no reference (nothing loaded), and NaN when
// either is NaN, so that a NaN state shows as NaN rather than as converged.
double relative_residual(double res, double ref) {
  if (std::isnan(res) || std::isnan(ref)) return std::numeric_limits<double>::quiet_NaN();
  return ref > 0 ? res / ref : 0.0;
}
// Converged: the residual within the tolerance of the reference force, or zero. Norms that are
// not finite (forces so large that their squares overflow) never converge: infinity within a
// tolerance of infinity would pass a run whose equilibrium was never computed.
bool within_tolerance(double res, double ref, double tolerance) {
  return std::isfinite(res) && std::isfinite(ref) && (res <= tolerance * ref || res == 0);
}
}  // namespace

double QuasiStaticSolver::reference_norm() {
  std::vector<double> r;
  compute_reaction(r);
  return std::max({reaction_norm(r), peak_reaction_, body_norm_});
}

void QuasiStaticSolver::estimate_density() {
  const std::size_t n = m_.num_nodes;
  const auto& off = m_.families.offset;
  const auto& nbr = m_.families.neighbor;
  std::vector<double> base(n, 0.0);
  double spacing = std::numeric_limits<double>::infinity();
  for (const auto& b : m_.blocks) spacing = std::min(spacing, b.spacing);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    double sum = 0;
    for (std::uint64_t k = off[i]; k < off[i + 1]; ++k) {
      const std::size_t j = nbr[k];
      double r2 = 0;
      for (int c = 0; c < 3; ++c) {
        const double d = m_.x[3 * j + c] - m_.x[3 * i + c];
        r2 += d * d;
      }
      const double w = m_.bond_scale.empty() ? 1.0 : m_.bond_scale[k];
      sum += pairs_.c_of(m_.block[i], m_.block[j]) * w * m_.volume[j] / std::sqrt(r2);
    }
    base[i] = sum > 0 ? sum : 1.0;
  }
  // Power iteration for the largest eigenvalue of base^-1 K, K v from force differences.
  const std::vector<double> u0 = m_.u;
  forces();
  const std::vector<double> f0 = m_.f;
  std::vector<double> v(3 * n, 0.0);
  for (std::size_t d = 0; d < 3 * n; ++d)
    if (!fixed_[d]) {
      // Seeded by the global dof, so that every rank count starts from the same vector.
      const std::uint64_t dg =
          m_.global_index.empty() ? d : 3 * std::uint64_t{m_.global_index[d / 3]} + d % 3;
      std::uint64_t h = (dg + 1) * 0x9e3779b97f4a7c15ULL;
      h ^= h >> 29;
      v[d] = static_cast<double>(h % 2001) / 1000.0 - 1.0;
    }
  const double eps = 1e-6 * spacing;
  double lambda = 0;
  for (int it = 0; it < 40; ++it) {
    double vmax = 0;
    for (double x : v) vmax = std::max(vmax, std::abs(x));
    vmax = par::max(vmax);
    if (vmax == 0) break;
    for (double& x : v) x /= vmax;
    for (std::size_t d = 0; d < 3 * n; ++d) m_.u[d] = u0[d] + eps * v[d];
    forces();
    const double num = deterministic_sum(n, [&](std::size_t i) {
      double s = 0;
      for (int c = 0; c < 3; ++c) {
        const std::size_t d = 3 * i + c;
        if (!fixed_[d]) s -= v[d] * (m_.f[d] - f0[d]) / eps;
      }
      return s * m_.volume[i];
    });
    const double den = deterministic_sum(n, [&](std::size_t i) {
      double s = 0;
      for (int c = 0; c < 3; ++c) s += v[3 * i + c] * v[3 * i + c];
      return s * base[i] * m_.volume[i];
    });
    lambda = den > 0 ? num / den : 0.0;
    for (std::size_t d = 0; d < 3 * n; ++d)
      v[d] = fixed_[d] ? 0.0 : -(m_.f[d] - f0[d]) / eps / base[d / 3];
  }
  m_.u = u0;
  forces();
  if (!(lambda > 0)) lambda = 4.0;  // no estimate (nothing free): the bound of base itself
  lambda_.resize(n);
  for (std::size_t i = 0; i < n; ++i) lambda_[i] = opts_.density_factor * lambda / 4.0 * base[i];
}

QuasiStaticSolver::Solve QuasiStaticSolver::relax_once(long max_iterations) {
  Solve out;
  const std::size_t n = m_.num_nodes;
  double* u = m_.u.data();
  forces();
  double res = residual_norm(), ref = reference_norm();
  out.residual = relative_residual(res, ref);
  if (within_tolerance(res, ref, opts_.tolerance)) {
    out.converged = true;
    return out;
  }
  double res0 = res;
  std::vector<double> vh(3 * n, 0.0), fprev(3 * n);
  // break_during_relaxation: bonds are released (may break) while the residual is small.
  const double release_below = opts_.break_during_relaxation;
  bool released = false;
  const std::vector<std::uint8_t>& fixed = fixed_;
  for (std::size_t d = 0; d < 3 * n; ++d)
    if (!fixed[d]) {
      vh[d] = 0.5 * m_.f[d] / lambda_[d / 3];
      u[d] += vh[d];
    }
  for (long it = 1; it <= max_iterations; ++it) {
    std::copy(m_.f.begin(), m_.f.begin() + static_cast<std::ptrdiff_t>(3 * n), fprev.begin());
    if (release_below > 0 && (out.residual < release_below) != released) {
      released = !released;
      hold_ = !released;
    }
    forces();
    res = residual_norm();
    ref = reference_norm();
    out.iterations = it;
    out.residual = relative_residual(res, ref);
    if (within_tolerance(res, ref, opts_.tolerance)) {
      out.converged = true;
      if (released) hold_ = true;
      return out;
    }
    // Bonds broken in this iteration raise the residual: that is not divergence.
    if (released) res0 = std::max(res0, res);
    if (!std::isfinite(res) || res > 1e3 * std::max(res0, opts_.tolerance * ref)) {
      out.diverged = true;
      if (released) hold_ = true;
      out.message =
          fmt::format("relaxation diverged (residual grew from {:.3g} N to {:.3g} N)", res0, res);
      return out;
    }
    // Damping from the local diagonal stiffness (Rayleigh quotient over the free dofs).
    const double* f = m_.f.data();
    const double num = deterministic_sum(n, [&](std::size_t i) {
      double s = 0;
      for (int c = 0; c < 3; ++c) {
        const std::size_t d = 3 * i + c;
        if (fixed[d] || vh[d] == 0) continue;
        s += u[d] * u[d] * (-(f[d] - fprev[d]) / (lambda_[i] * vh[d]));
      }
      return s;
    });
    const double den = deterministic_sum(n, [&](std::size_t i) {
      double s = 0;
      for (int c = 0; c < 3; ++c) {
        const std::size_t d = 3 * i + c;
        if (fixed[d] || vh[d] == 0) continue;
        s += u[d] * u[d];
      }
      return s;
    });
    double cn = num > 0 && den > 0 ? 2.0 * std::sqrt(num / den) : 0.0;
    cn = std::min(cn, 1.9);
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i)
      for (int c = 0; c < 3; ++c) {
        const std::size_t d = 3 * i + c;
        if (fixed[d]) continue;
        vh[d] = ((2.0 - cn) * vh[d] + 2.0 * f[d] / lambda_[i]) / (2.0 + cn);
        u[d] += vh[d];
      }
  }
  if (released) hold_ = true;
  forces();
  out.message = fmt::format(
      "relaxation did not converge in {} iterations (relative residual "
      "{:.3g}, tolerance {:.3g})",
      max_iterations, out.residual, opts_.tolerance);
  return out;
}

QuasiStaticSolver::Solve QuasiStaticSolver::relax(LoadStepReport& rep) {
  if (lambda_.empty()) estimate_density();
  const std::vector<double> u_start = m_.u;
  long iterations = 0;
  Solve s;
  for (int attempt = 0;; ++attempt) {
    // As the fallback of Newton, relaxation gets its own default limit.
    s = relax_once(opts_.newtonian() ? 100000 : opts_.max_iterations);
    iterations += s.iterations;
    if (!s.diverged || attempt == 4) break;
    m_.u = u_start;
    for (double& l : lambda_) l *= 4.0;
    ++rep.restarts;
    rep.message += s.message + "; restarted with a 4x heavier fictitious density. ";
  }
  s.iterations = iterations;
  return s;
}

bool QuasiStaticSolver::break_bonds() {
  const std::size_t before = count_broken(m_);
  hold_ = false;
  forces();  // breaks the bonds past their critical stretch at this state
  hold_ = true;
  if (count_broken(m_) == before) return false;
  forces();  // the forces without them
  return true;
}

QuasiStaticSolver::Solve QuasiStaticSolver::newton(LoadStepReport& rep) {
  Solve out;
  const std::size_t n = m_.num_nodes;
  Eigen::VectorXd rhs(n_free_), du(n_free_);
  forces();
  double res = residual_norm();
  // break_during_newton: the iterates whose relative residual is below it may break bonds; the
  // iteration limit counts the iterations since bonds last broke. Each iterate that breaks
  // bonds is one of the load step's max_break_passes passes (as a re-solve after breaking at
  // equilibrium is): once they are spent, no more bonds break in this step (break_capped), so
  // that a step runs at most about (max_break_passes + 1) x max_iterations Newton iterations.
  const double break_below = opts_.break_during_newton;
  bool breaking = false;  // bonds broke at an iterate of this solve
  long since_break = 0;
  for (long it = 0;; ++it, ++since_break) {
    double ref = reference_norm();
    out.breaks_checked = false;
    if (break_below > 0 && break_passes_left(rep) && std::isfinite(res) &&
        relative_residual(res, ref) < break_below) {
      if (break_bonds()) {
        ++rep.newton_breaks;
        if (!break_passes_left(rep)) rep.break_capped = true;
        breaking = true;
        since_break = 0;
        res = residual_norm();
        ref = reference_norm();
      } else {
        out.breaks_checked = true;
      }
    }
    out.iterations = it;
    out.residual = relative_residual(res, ref);
    if (!std::isfinite(res)) {
      out.message = "Newton: the residual is not finite";
      return out;
    }
    if (within_tolerance(res, ref, opts_.tolerance)) {
      out.converged = true;
      return out;
    }
    if (since_break == opts_.max_iterations) {
      out.message = fmt::format(
          "Newton did not converge in {} iterations (relative residual "
          "{:.3g})",
          since_break, out.residual);
      return out;
    }
    for (std::size_t d = 0; d < 3 * n; ++d)
      if (free_index_[d] >= 0) rhs[free_index_[d]] = m_.f[d] * m_.volume[d / 3];
    // An iterative solve goes as far as this step needs (inexact Newton): a fraction of the
    // reduction left to the tolerance, between 1e-8 and 1e-2. While bonds break inside the
    // solve, an iterate above break_during_newton only has to come below it (more bonds may
    // break there).
    const double target = breaking && out.residual > break_below ? break_below : opts_.tolerance;
    const double rtol = std::clamp(0.3 * target * ref / res, 1e-8, 1e-2);
    bool stale = false;  // the factorisation in use was computed at an earlier iterate
    linear_message_.clear();
    if (!linear_solve(rhs, du, stale, rtol)) {
      out.message = "Newton: the tangent system could not be solved";
      if (!linear_message_.empty()) out.message += " (" + linear_message_ + ")";
      return out;
    }
    // Backtracking line search on ||f V||.
    const std::vector<double> u0 = m_.u;
    double alpha = 1;
    bool accepted = false;
    for (int ls = 0; ls <= 10; ++ls, alpha *= 0.5) {
      for (std::size_t d = 0; d < 3 * n; ++d)
        if (free_index_[d] >= 0) m_.u[d] = u0[d] + alpha * du[free_index_[d]];
      forces();
      const double r = residual_norm();
      if (std::isfinite(r) && r <= (1 - 1e-4 * alpha) * res) {
        // A kept factorisation that no longer converges fast is dropped.
        if (stale && r > 0.1 * res) drop_factor();
        res = r;
        accepted = true;
        break;
      }
    }
    if (!accepted) {
      m_.u = u0;
      forces();
      if (stale) {  // retry with a fresh tangent before giving up
        drop_factor();
        continue;
      }
      out.message = "Newton: the line search found no decrease of the residual";
      return out;
    }
  }
}

QuasiStaticSolver::Solve QuasiStaticSolver::solve(LoadStepReport& rep) {
  if (opts_.method == QuasiStaticOptions::Method::Relaxation) return relax(rep);
  const std::vector<double> u_start = m_.u;
  Solve s = newton(rep);
  if (s.converged) return s;
  ++rep.fallbacks;
  rep.message += s.message + "; fell back to relaxation. ";
  bool finite = true;
  for (double x : m_.u) finite &= std::isfinite(x);
  if (!finite) m_.u = u_start;
  Solve r = relax(rep);
  r.iterations += s.iterations;
  return r;
}

LoadStepReport QuasiStaticSolver::equilibrate(bool energy) {
  LoadStepReport rep;
  hold_ = true;
  std::fill(m_.v.begin(), m_.v.end(), 0.0);
  Solve s = solve(rep);
  rep.iterations += s.iterations;
  bool converged = s.converged;
  // (A Newton solve that let bonds break at its converged state leaves none to break there;
  // one that spent the step's break passes at its iterates leaves them for the next step.)
  while (s.converged && !s.breaks_checked && !rep.break_capped) {
    const std::size_t before = count_broken(m_);
    hold_ = false;
    forces();  // breaks the bonds past their critical stretch at this equilibrium
    hold_ = true;
    if (count_broken(m_) == before) break;
    ++rep.break_passes;
    s = solve(rep);
    rep.iterations += s.iterations;
    converged &= s.converged;
    if (!break_passes_left(rep)) {
      rep.break_capped = true;
      break;
    }
  }
  if (!s.message.empty()) rep.message += s.message;
  rep.converged = converged;
  rep.residual = s.residual;
  // The materials' history takes the state at this equilibrium (an evaluation there).
  if (energy || !m_.state.empty()) forces_(ForceCall{energy, hold_}, &body_);
  m_.state.commit();
  compute_reaction(reaction_);
  return rep;
}

void QuasiStaticSolver::update_body_norm() {
  body_norm_ = 0;
  if (body_.empty()) return;
  const double s = deterministic_sum(m_.num_nodes, [&](std::size_t i) {
    double r = 0;
    for (int c = 0; c < 3; ++c)
      if (!fixed_[3 * i + c]) r += body_[3 * i + c] * body_[3 * i + c];
    return r * m_.volume[i] * m_.volume[i];
  });
  body_norm_ = std::sqrt(s);
}

LoadStepReport QuasiStaticSolver::initialize(bool energy) {
  time_ = 0;
  step_ = 0;
  external_work_ = 0;
  for (std::size_t k = 0; k < loads_.dofs.size(); ++k) {
    const auto& dof = loads_.dofs[k];
    m_.u[3 * dof.node + dof.component] = loads_.prescribed_value(m_, k, 0.0);
  }
  loads_.body_force(m_, 0.0, body_);
  loads_.temperature_change(m_, 0.0, m_.temperature_change);
  update_body_norm();
  m_.history_dt = 0;
  LoadStepReport rep = equilibrate(energy);
  u_last_ = m_.u;
  peak_reaction_ = std::max(peak_reaction_, reaction_norm(reaction_));
  return rep;
}

LoadStepReport QuasiStaticSolver::step(bool energy) {
  const double t =
      opts_.final_time * static_cast<double>(step_ + 1) / static_cast<double>(opts_.steps);
  const std::size_t n3 = 3 * m_.num_nodes;
  u_prev_ = m_.u;
  reaction_prev_ = reaction_;
  // Predictor: the last step's increment on the free dofs; the prescribed values at t.
  for (std::size_t d = 0; d < n3; ++d)
    if (!fixed_[d]) m_.u[d] += m_.u[d] - u_last_[d];
  for (std::size_t k = 0; k < loads_.dofs.size(); ++k) {
    const auto& dof = loads_.dofs[k];
    m_.u[3 * dof.node + dof.component] = loads_.prescribed_value(m_, k, t);
  }
  if (loads_.has_body_force()) {
    body_prev_ = body_;
    loads_.body_force(m_, t, body_);
    update_body_norm();
  }
  if (loads_.temperature_varies()) loads_.temperature_change(m_, t, m_.temperature_change);
  m_.history_dt = t - time_;
  time_ = t;
  ++step_;
  LoadStepReport rep = equilibrate(energy);
  u_last_ = u_prev_;

  // Work of the reactions on the prescribed dofs and of body forces on the free ones
  // (trapezoidal rule over the step).
  std::vector<double> dof_work(loads_.dofs.size());
  for (std::size_t k = 0; k < loads_.dofs.size(); ++k) {
    const std::size_t d = 3 * loads_.dofs[k].node + loads_.dofs[k].component;
    dof_work[k] = 0.5 * (reaction_prev_[k] + reaction_[k]) * (m_.u[d] - u_prev_[d]);
  }
  double work = par::reproducible_sum(dof_work.data(), dof_work.size());
  if (loads_.has_body_force())
    work += deterministic_sum(m_.num_nodes, [&](std::size_t i) {
      double w = 0;
      for (int c = 0; c < 3; ++c) {
        const std::size_t d = 3 * i + c;
        if (!fixed_[d]) w += 0.5 * (body_prev_[d] + body_[d]) * (m_.u[d] - u_prev_[d]);
      }
      return w * m_.volume[i];
    });
  external_work_ += work;
  peak_reaction_ = std::max(peak_reaction_, reaction_norm(reaction_));
  return rep;
}

}  // namespace peridot
