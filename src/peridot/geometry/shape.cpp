#include "peridot/geometry/shape.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <numbers>

namespace peridot::geometry {

bool Box::contains(Vec3 p, double tol) const {
  for (int d = 0; d < 3; ++d)
    if (p[d] < lo_[d] - tol || p[d] > hi_[d] + tol) return false;
  return true;
}
double Box::volume() const {
  return (hi_.x - lo_.x) * (hi_.y - lo_.y) * (hi_.z - lo_.z);
}
std::string Box::describe() const {
  return fmt::format("box [{}, {}, {}]-[{}, {}, {}]", lo_.x, lo_.y, lo_.z, hi_.x, hi_.y, hi_.z);
}

Cylinder::Cylinder(Vec3 base, Vec3 axis, double radius, double inner_radius, double length)
    : base_(base),
      axis_((1.0 / norm(axis)) * axis),
      radius_(radius),
      inner_(inner_radius),
      length_(length) {}

bool Cylinder::contains(Vec3 p, double tol) const {
  const Vec3 d = p - base_;
  const double t = dot(d, axis_);
  if (t < -tol || t > length_ + tol) return false;
  const Vec3 radial = d - t * axis_;
  const double r = norm(radial);
  return r <= radius_ + tol && r >= inner_ - tol;
}

Aabb Cylinder::bounds() const {
  // Extent of a disc of radius R with normal a along axis d: R * sqrt(1 - a_d^2).
  Vec3 ext;
  for (int d = 0; d < 3; ++d)
    ext[d] = radius_ * std::sqrt(std::max(0.0, 1.0 - axis_[d] * axis_[d]));
  const Vec3 top = base_ + length_ * axis_;
  return {min(base_, top) - ext, max(base_, top) + ext};
}

double Cylinder::volume() const {
  return std::numbers::pi * (radius_ * radius_ - inner_ * inner_) * length_;
}
std::string Cylinder::describe() const {
  return fmt::format("cylinder R={} r={} L={}", radius_, inner_, length_);
}

bool Sphere::contains(Vec3 p, double tol) const {
  return norm(p - c_) <= r_ + tol;
}
Aabb Sphere::bounds() const {
  const Vec3 r{r_, r_, r_};
  return {c_ - r, c_ + r};
}
double Sphere::volume() const {
  return 4.0 / 3.0 * std::numbers::pi * r_ * r_ * r_;
}
std::string Sphere::describe() const {
  return fmt::format("sphere R={}", r_);
}

bool Union::contains(Vec3 p, double tol) const {
  return std::any_of(parts_.begin(), parts_.end(),
                     [&](const ShapePtr& s) { return s->contains(p, tol); });
}
Aabb Union::bounds() const {
  Aabb b = parts_.front()->bounds();
  for (const auto& s : parts_) {
    const Aabb o = s->bounds();
    b.lo = min(b.lo, o.lo);
    b.hi = max(b.hi, o.hi);
  }
  return b;
}
double Union::volume() const {
  double v = 0;
  for (const auto& s : parts_) v += s->volume();
  return v;
}
std::string Union::describe() const {
  return fmt::format("union of {}", parts_.size());
}

// The tolerance grows A and shrinks B, so that A minus B grows by tol as a whole.
bool Difference::contains(Vec3 p, double tol) const {
  return a_->contains(p, tol) && !b_->contains(p, -tol);
}
double Difference::volume() const {
  return a_->volume() - b_->volume();
}
std::string Difference::describe() const {
  return a_->describe() + " minus " + b_->describe();
}

}  // namespace peridot::geometry
