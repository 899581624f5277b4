#include "peridot/rigid/rigid.hpp"

#include <cmath>
#include <stdexcept>

#include "peridot/parallel/comm.hpp"
#include "peridot/parallel/reduce.hpp"

namespace peridot::rigid {

namespace {

using Mat = std::array<double, 9>;

Vec3 mul(const Mat& a, Vec3 v) {
  return {a[0] * v.x + a[1] * v.y + a[2] * v.z, a[3] * v.x + a[4] * v.y + a[5] * v.z,
          a[6] * v.x + a[7] * v.y + a[8] * v.z};
}
Vec3 mul_transposed(const Mat& a, Vec3 v) {
  return {a[0] * v.x + a[3] * v.y + a[6] * v.z, a[1] * v.x + a[4] * v.y + a[7] * v.z,
          a[2] * v.x + a[5] * v.y + a[8] * v.z};
}
Mat mul(const Mat& a, const Mat& b) {
  Mat c{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) c[3 * i + j] += a[3 * i + k] * b[3 * k + j];
  return c;
}
// Rotation by the angle |w| about w (Rodrigues).
Mat rotation_of(Vec3 w) {
  const double th = norm(w);
  Mat r{1, 0, 0, 0, 1, 0, 0, 0, 1};
  if (th == 0) return r;
  const Vec3 k = (1.0 / th) * w;
  const double s = std::sin(th), c = 1 - std::cos(th);
  const Mat K{0, -k.z, k.y, k.z, 0, -k.x, -k.y, k.x, 0};
  const Mat K2 = mul(K, K);
  for (int i = 0; i < 9; ++i) r[i] += s * K[i] + c * K2[i];
  return r;
}
// Inverse of a symmetric 3x3 matrix; throws when it is singular (nodes on one line).
Mat inverse(const Mat& a) {
  Mat c{a[4] * a[8] - a[5] * a[7], a[2] * a[7] - a[1] * a[8], a[1] * a[5] - a[2] * a[4],
        a[5] * a[6] - a[3] * a[8], a[0] * a[8] - a[2] * a[6], a[2] * a[3] - a[0] * a[5],
        a[3] * a[7] - a[4] * a[6], a[1] * a[6] - a[0] * a[7], a[0] * a[4] - a[1] * a[3]};
  const double det = a[0] * c[0] + a[1] * c[3] + a[2] * c[6];
  const double tr = a[0] + a[4] + a[8];
  if (!(std::abs(det) > 1e-12 * tr * tr * tr))
    throw std::invalid_argument("rigid block: its nodes lie on one line (singular inertia)");
  for (double& x : c) x /= det;
  return c;
}

}  // namespace

Vec3 Body::angular_velocity() const {
  return mul(rotation, mul(inertia_inv, mul_transposed(rotation, angular_momentum)));
}

void RigidBodies::set_nodes(Model& m, const Body& b, bool positions) const {
  const BlockInfo& blk = m.blocks[b.block];
  const Vec3 w = b.angular_velocity();
  for (std::size_t i = blk.begin; i < blk.end; ++i) {
    const std::size_t k = i - blk.begin;
    const Vec3 r = mul(b.rotation, Vec3{b.offset[3 * k], b.offset[3 * k + 1], b.offset[3 * k + 2]});
    const Vec3 v = b.velocity + cross(w, r);
    for (int c = 0; c < 3; ++c) {
      if (positions) m.u[3 * i + c] = b.com[c] + r[c] - m.x[3 * i + c];
      m.v[3 * i + c] = v[c];
    }
  }
}

void RigidBodies::sum_forces(const Model& m, Body& b) const {
  const BlockInfo& blk = m.blocks[b.block];
  // Force and torque over the block's nodes on every rank (reproducible sums).
  std::vector<double> terms(6 * blk.size());
  for (std::size_t i = blk.begin; i < blk.end; ++i) {
    const Vec3 f{m.f[3 * i] * m.volume[i], m.f[3 * i + 1] * m.volume[i],
                 m.f[3 * i + 2] * m.volume[i]};
    const Vec3 r{m.x[3 * i] + m.u[3 * i] - b.com.x, m.x[3 * i + 1] + m.u[3 * i + 1] - b.com.y,
                 m.x[3 * i + 2] + m.u[3 * i + 2] - b.com.z};
    const Vec3 t = cross(r, f);
    double* out = &terms[6 * (i - blk.begin)];
    for (int c = 0; c < 3; ++c) {
      out[c] = f[c];
      out[3 + c] = t[c];
    }
  }
  const auto sums = par::reproducible_sums(terms.data(), blk.size(), 6);
  b.force = Vec3{sums[0], sums[1], sums[2]};
  b.torque = Vec3{sums[3], sums[4], sums[5]};
}

void RigidBodies::initialize(Model& m) {
  bodies_.clear();
  for (std::size_t bi : blocks_) {
    const BlockInfo& blk = m.blocks[bi];
    Body b;
    b.block = bi;
    // Mass, centre of mass and momentum over the block's nodes on every rank.
    const std::size_t n = blk.size();
    std::vector<double> terms(7 * n);
    for (std::size_t i = blk.begin; i < blk.end; ++i) {
      const double mass = m.density[i] * m.volume[i];
      double* out = &terms[7 * (i - blk.begin)];
      out[0] = mass;
      for (int c = 0; c < 3; ++c) {
        out[1 + c] = mass * (m.x[3 * i + c] + m.u[3 * i + c]);
        out[4 + c] = mass * m.v[3 * i + c];
      }
    }
    const auto first = par::reproducible_sums(terms.data(), n, 7);
    b.mass = first[0];
    b.com = (1.0 / b.mass) * Vec3{first[1], first[2], first[3]};
    b.velocity = (1.0 / b.mass) * Vec3{first[4], first[5], first[6]};
    // Inertia about the centre of mass and angular momentum.
    terms.assign(12 * n, 0.0);
    b.offset.resize(3 * n);
    for (std::size_t i = blk.begin; i < blk.end; ++i) {
      const double mass = m.density[i] * m.volume[i];
      const Vec3 r{m.x[3 * i] + m.u[3 * i] - b.com.x, m.x[3 * i + 1] + m.u[3 * i + 1] - b.com.y,
                   m.x[3 * i + 2] + m.u[3 * i + 2] - b.com.z};
      const std::size_t k = i - blk.begin;
      for (int c = 0; c < 3; ++c) b.offset[3 * k + c] = r[c];
      const double r2 = dot(r, r);
      double* out = &terms[12 * k];
      for (int p = 0; p < 3; ++p)
        for (int q = 0; q < 3; ++q) out[3 * p + q] = mass * ((p == q ? r2 : 0.0) - r[p] * r[q]);
      const Vec3 v{m.v[3 * i], m.v[3 * i + 1], m.v[3 * i + 2]};
      const Vec3 l = mass * cross(r, v - b.velocity);
      for (int c = 0; c < 3; ++c) out[9 + c] = l[c];
    }
    const auto second = par::reproducible_sums(terms.data(), n, 12);
    Mat I{};
    for (int q = 0; q < 9; ++q)
      I[static_cast<std::size_t>(q)] = second[static_cast<std::size_t>(q)];
    b.angular_momentum = Vec3{second[9], second[10], second[11]};
    b.inertia_inv = inverse(I);
    set_nodes(m, b, true);
    bodies_.push_back(std::move(b));
  }
}

void RigidBodies::drift(Model& m, double dt) {
  for (Body& b : bodies_) {
    b.velocity = b.velocity + (0.5 * dt / b.mass) * b.force;
    b.angular_momentum = b.angular_momentum + (0.5 * dt) * b.torque;
    b.com = b.com + dt * b.velocity;
    // Rotate by the angular velocity at the midpoint rotation (one fixed-point pass), which
    // keeps the free rotation second-order accurate.
    const Vec3 w0 = b.angular_velocity();
    const Mat saved = b.rotation;
    b.rotation = mul(rotation_of((0.5 * dt) * w0), saved);
    const Vec3 wm = b.angular_velocity();
    b.rotation = mul(rotation_of(dt * wm), saved);
    set_nodes(m, b, true);
  }
}

void RigidBodies::kick(Model& m, double half_dt) {
  for (Body& b : bodies_) {
    sum_forces(m, b);
    b.velocity = b.velocity + (half_dt / b.mass) * b.force;
    b.angular_momentum = b.angular_momentum + half_dt * b.torque;
    set_nodes(m, b, false);
  }
}

BlockMotion block_motion(const Model& m, const BlockInfo& b) {
  BlockMotion out;
  const std::size_t n = b.size(), o = b.begin;
  out.mass =
      deterministic_sum(n, [&](std::size_t k) { return m.density[o + k] * m.volume[o + k]; });
  for (int c = 0; c < 3; ++c) {
    out.position[c] =
        deterministic_sum(n,
                          [&](std::size_t k) {
                            const std::size_t i = o + k;
                            return m.density[i] * m.volume[i] * (m.x[3 * i + c] + m.u[3 * i + c]);
                          }) /
        out.mass;
    out.velocity[c] = deterministic_sum(n,
                                        [&](std::size_t k) {
                                          const std::size_t i = o + k;
                                          return m.density[i] * m.volume[i] * m.v[3 * i + c];
                                        }) /
                      out.mass;
    out.acceleration[c] = deterministic_sum(n,
                                            [&](std::size_t k) {
                                              const std::size_t i = o + k;
                                              return m.volume[i] * m.f[3 * i + c];
                                            }) /
                          out.mass;
  }
  return out;
}

std::vector<double> RigidBodies::saved() const {
  std::vector<double> s;
  for (const Body& b : bodies_) {
    for (const Vec3& q : {b.com, b.velocity, b.angular_momentum, b.force, b.torque})
      for (int c = 0; c < 3; ++c) s.push_back(q[c]);
    s.insert(s.end(), b.rotation.begin(), b.rotation.end());
  }
  return s;
}

void RigidBodies::restore(const std::vector<double>& s) {
  if (s.size() != 24 * bodies_.size())
    throw std::runtime_error("the checkpoint's rigid blocks differ from the deck's");
  std::size_t at = 0;
  for (Body& b : bodies_) {
    for (Vec3* q : {&b.com, &b.velocity, &b.angular_momentum, &b.force, &b.torque})
      for (int c = 0; c < 3; ++c) (*q)[c] = s[at++];
    for (double& r : b.rotation) r = s[at++];
  }
}

}  // namespace peridot::rigid
