#include "peridot/solver/explicit.hpp"

#include <bit>
#include <cstdint>

#include "peridot/parallel/reduce.hpp"

namespace peridot {

namespace {
// Whether a[0, n) and b[0, n) are all finite: a value is NaN or infinite when its exponent bits
// are all set. An integer OR over the values (and threads), which vectorises and gives the same
// answer for any thread count.
bool all_finite(const double* a, const double* b, std::size_t n) {
  constexpr std::uint64_t kExponent = 0x7ff0000000000000ULL;
  std::uint64_t bad = 0;
#pragma omp parallel for simd schedule(static) reduction(| : bad)
  for (std::size_t d = 0; d < n; ++d) {
    const std::uint64_t x = std::bit_cast<std::uint64_t>(a[d]);
    const std::uint64_t y = std::bit_cast<std::uint64_t>(b[d]);
    bad |= static_cast<std::uint64_t>((x & kExponent) == kExponent) |
           static_cast<std::uint64_t>((y & kExponent) == kExponent);
  }
  return bad == 0;
}
}  // namespace

ExplicitSolver::ExplicitSolver(Model& m, const Loads& loads, ForceFn forces, double dt)
    : m_(m), loads_(loads), forces_(std::move(forces)), dt_(dt) {
  const std::size_t nd = loads_.dofs.size();
  dof_u_.resize(nd);
  dof_v_.resize(nd);
  dof_fint_.resize(nd);
  dof_vhalf_.resize(nd);
  scratch_.resize(nd);
  if (loads_.has_body_force() && nd) {
    fixed_.assign(3 * m_.num_nodes, 0);
    for (const auto& dof : loads_.dofs) fixed_[3 * dof.node + dof.component] = 1;
  }
}

void ExplicitSolver::internal_force_of_dofs(std::vector<double>& out) const {
  for (std::size_t k = 0; k < loads_.dofs.size(); ++k) {
    const std::size_t d = 3 * loads_.dofs[k].node + loads_.dofs[k].component;
    out[k] = m_.f[d] - (body_.empty() ? 0.0 : body_[d]);
  }
}

void ExplicitSolver::initialize(bool energy) {
  time_ = 0;
  step_ = 0;
  external_work_ = 0;
  dof_work_.assign(loads_.dofs.size(), 0.0);
  for (std::size_t k = 0; k < loads_.dofs.size(); ++k) {
    const auto& dof = loads_.dofs[k];
    const std::size_t d = 3 * dof.node + dof.component;
    const double value = loads_.prescribed_value(m_, k, 0.0);
    if (loads_.rules[dof.rule].kind == Prescription::Kind::Velocity)
      m_.v[d] = value;
    else
      m_.u[d] = value;
  }
  loads_.body_force(m_, 0.0, body_);
  loads_.temperature_change(m_, 0.0, m_.temperature_change);
  m_.step_dt = 0;
  m_.history_dt = 0;
  m_.time = 0;
  if (rigid_) rigid_->initialize(m_);
  forces_(energy, &body_);
  m_.state.commit();
  if (rigid_) rigid_->kick(m_, 0.0);
  finite_ = all_finite(m_.u.data(), m_.v.data(), 3 * m_.num_nodes) &&
            all_finite(m_.f.data(), m_.f.data(), 3 * m_.num_nodes);
}

void ExplicitSolver::restore(const Saved& s) {
  time_ = s.time;
  step_ = s.step;
  external_work_ = s.external_work;
  dof_work_ = s.dof_work;
  dof_work_.resize(loads_.dofs.size(), 0.0);
  if (loads_.has_body_force()) loads_.body_force(m_, time_, body_);
  if (loads_.temperature_varies()) loads_.temperature_change(m_, time_, m_.temperature_change);
  m_.step_dt = step_ > 0 ? dt_ : 0.0;
  m_.history_dt = m_.step_dt;
  m_.time = time_;
  finite_ = true;
}

void ExplicitSolver::step(bool energy) {
  const double dt = dt_, half = 0.5 * dt_;
  const std::size_t n = m_.num_nodes;
  const std::size_t nd = loads_.dofs.size();
  double* u = m_.u.data();
  double* v = m_.v.data();
  const double* f = m_.f.data();
  const double* rho = m_.density.data();

  for (std::size_t k = 0; k < nd; ++k) {
    const std::size_t d = 3 * loads_.dofs[k].node + loads_.dofs[k].component;
    dof_u_[k] = u[d];
    dof_v_[k] = v[d];
  }
  internal_force_of_dofs(dof_fint_);
  const bool body = loads_.has_body_force();
  if (body) u_prev_ = m_.u;

    // Kick and drift every dof; prescribed ones are overwritten below.
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    const double inv = half / rho[i];
    for (int c = 0; c < 3; ++c) {
      v[3 * i + c] += inv * f[3 * i + c];
      u[3 * i + c] += dt * v[3 * i + c];
    }
  }
  for (std::size_t k = 0; k < nd; ++k) {
    const auto& dof = loads_.dofs[k];
    const std::size_t d = 3 * dof.node + dof.component;
    if (loads_.rules[dof.rule].kind == Prescription::Kind::Velocity) {
      dof_vhalf_[k] = loads_.prescribed_value(m_, k, time_ + half);
      u[d] = dof_u_[k] + dt * dof_vhalf_[k];
    } else {
      u[d] = loads_.prescribed_value(m_, k, time_ + dt);
      dof_vhalf_[k] = (u[d] - dof_u_[k]) / dt;
    }
    v[d] = dof_vhalf_[k];
  }
  time_ += dt;
  ++step_;
  if (rigid_) rigid_->drift(m_, dt);

  if (body) {
    body_prev_.swap(body_);
    loads_.body_force(m_, time_, body_);
  }
  if (loads_.temperature_varies()) loads_.temperature_change(m_, time_, m_.temperature_change);
  m_.step_dt = dt;
  m_.history_dt = dt;
  m_.time = time_;
  forces_(energy, &body_);
  m_.state.commit();  // the materials' history advances once per step

#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    const double inv = half / rho[i];
    for (int c = 0; c < 3; ++c) v[3 * i + c] += inv * f[3 * i + c];
  }
  // The step's new state must be finite (run/divergence.hpp): a non-finite force makes the
  // kicked velocity non-finite, so u and v are checked, in one flat pass over both (about 0.5 ns
  // per value, docs/validation.md).
  finite_ = all_finite(u, v, 3 * n);
  if (rigid_) rigid_->kick(m_, half);

  // Prescribed velocities at the end of the step; constraint work.
  internal_force_of_dofs(scratch_);
  for (std::size_t k = 0; k < nd; ++k) {
    const auto& dof = loads_.dofs[k];
    const std::size_t i = dof.node, d = 3 * i + dof.component;
    if (loads_.rules[dof.rule].kind == Prescription::Kind::Velocity)
      v[d] = loads_.prescribed_value(m_, k, time_);
    else
      v[d] = dof_vhalf_[k];
    const double mass = rho[i] * m_.volume[i];
    dof_work_[k] += 0.5 * mass * (v[d] * v[d] - dof_v_[k] * dof_v_[k]) -
                    0.5 * (dof_fint_[k] + scratch_[k]) * m_.volume[i] * (u[d] - dof_u_[k]);
  }
  if (body) {
    // Body-force work on free dofs (prescribed ones are in the constraint term above).
    const std::vector<std::uint8_t>& fixed = fixed_;
    external_work_ += deterministic_sum(n, [&](std::size_t i) {
      double w = 0;
      for (int c = 0; c < 3; ++c) {
        const std::size_t d = 3 * i + c;
        if (!fixed.empty() && fixed[d]) continue;
        w += 0.5 * (body_prev_[d] + body_[d]) * (u[d] - u_prev_[d]);
      }
      return w * m_.volume[i];
    });
  }
}

double ExplicitSolver::external_work() const {
  return external_work_ + par::reproducible_sum(dof_work_.data(), dof_work_.size());
}

}  // namespace peridot
