// Rigid surfaces (contact.hpp): planes and sphere indenters pushing the nodes with a penalty
// force, with Coulomb friction, their force on the nodes and the work they do.
#include <algorithm>
#include <cmath>
#include <vector>

#include "peridot/contact/contact.hpp"
#include "peridot/parallel/comm.hpp"

namespace peridot::contact {

double Contact::surface_forces(Model& m, bool energy, double* friction) {
  const std::size_t n = m.num_nodes;
  double potential = 0;
  // Per node: force (x, y, z), potential and friction work of a surface.
  constexpr std::size_t kTerms = 5;
  std::vector<double>& fe = scratch_;
  fe.resize(kTerms * n);
  const double dt = m.step_dt;
  for (std::size_t w = 0; w < surfaces_.size(); ++w) {
    Surface& sf = surfaces_[w];
    auto at = [&](double t) {
      return Vec3{sf.position[0].checked(0, 0, 0, t), sf.position[1].checked(0, 0, 0, t),
                  sf.position[2].checked(0, 0, 0, t)};
    };
    const Vec3 p = at(m.time);
    const double K = sf.stiffness;
    const bool plane = sf.kind == Surface::Kind::Plane;
    // Friction: the surface's velocity over the step, as the nodes' mid-step velocities are.
    const double mu = dt > 0 ? sf.friction : 0.0;
    const Vec3 vs = mu > 0 ? (1.0 / dt) * (p - at(m.time - dt)) : Vec3{};
    double* f = m.f.data();
#pragma omp parallel for schedule(static) if (n > kSerialBelow)
    for (std::size_t i = 0; i < n; ++i) {
      double* out = &fe[kTerms * i];
      out[0] = out[1] = out[2] = out[3] = out[4] = 0;
      if (!sf.acts_on[m.block[i]]) continue;
      const double y[3] = {m.x[3 * i] + m.u[3 * i] - p.x, m.x[3 * i + 1] + m.u[3 * i + 1] - p.y,
                           m.x[3 * i + 2] + m.u[3 * i + 2] - p.z};
      double g[3] = {0, 0, 0}, pen = 0;
      if (plane) {
        const double d = y[0] * sf.normal.x + y[1] * sf.normal.y + y[2] * sf.normal.z;
        if (d >= 0) continue;
        pen = -d;
        g[0] = sf.normal.x;
        g[1] = sf.normal.y;
        g[2] = sf.normal.z;
      } else {
        const double r = std::sqrt(y[0] * y[0] + y[1] * y[1] + y[2] * y[2]);
        if (r >= sf.radius || r == 0) continue;
        pen = sf.radius - r;
        for (int c = 0; c < 3; ++c) g[c] = y[c] / r;
      }
      const double mag = K * pen * pen;
      double fc[3] = {mag * g[0], mag * g[1], mag * g[2]};
      if (mu > 0) {
        const double wv[3] = {m.v[3 * i] - vs.x, m.v[3 * i + 1] - vs.y, m.v[3 * i + 2] - vs.z};
        const double wn = wv[0] * g[0] + wv[1] * g[1] + wv[2] * g[2];
        const double wt[3] = {wv[0] - wn * g[0], wv[1] - wn * g[1], wv[2] - wn * g[2]};
        const double slip = std::sqrt(wt[0] * wt[0] + wt[1] * wt[1] + wt[2] * wt[2]);
        if (slip > 0) {
          // Force densities: mu N against the one-step stick limit rho |w_t| / dt.
          const double ft = std::min(mu * mag, m.density[i] * slip / dt);
          for (int c = 0; c < 3; ++c) fc[c] -= ft / slip * wt[c];
          out[4] = ft * slip * dt * m.volume[i];
        }
      }
      for (int c = 0; c < 3; ++c) {
        f[3 * i + c] += fc[c];
        out[c] = fc[c] * m.volume[i];
      }
      out[3] = K * pen * pen * pen / 3.0 * m.volume[i];
    }
    // Force on the nodes, potential and friction work, summed over every rank (reproducible).
    const std::vector<double> sums = par::reproducible_sums(fe.data(), n, kTerms);
    const Vec3 on_nodes{sums[0], sums[1], sums[2]};
    const double pot = sums[3];
    if (energy) potential += pot;
    if (mu > 0) *friction += sums[4];
    // Work of the surface on the nodes: trapezoid of the force on them over its displacement.
    if (have_prev_) work_ += 0.5 * dot(prev_force_[w] + on_nodes, p - prev_at_[w]);
    prev_force_[w] = on_nodes;
    prev_at_[w] = p;
    sf.at = p;
    sf.force = -1.0 * on_nodes;
  }
  have_prev_ = true;
  return potential;
}

}  // namespace peridot::contact
