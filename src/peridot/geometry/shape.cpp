#include "peridot/geometry/shape.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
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

Ogive::Ogive(Vec3 base, Vec3 axis, double radius, double length, double caliber_radius_head)
    : base_(base),
      axis_((1.0 / norm(axis)) * axis),
      radius_(radius),
      length_(length),
      crh_(caliber_radius_head),
      arc_(caliber_radius_head * 2.0 * radius),
      offset_(arc_ - radius),
      nose_(std::sqrt(std::max(0.0, arc_ * arc_ - offset_ * offset_))) {}

bool Ogive::contains(Vec3 p, double tol) const {
  const Vec3 d = p - base_;
  const double t = dot(d, axis_);
  if (t < -tol) return false;
  const double rho = norm(d - t * axis_);
  if (t <= length_) return rho <= radius_ + tol;                // the shank
  if (rho <= radius_ + tol && t <= length_ + tol) return true;  // within tol of its end face
  const double z = t - length_;
  // Beyond the tip's normal cone (the line from the arc's centre through the tip): the tip is
  // the nearest point.
  if (offset_ * z > nose_ * (rho + offset_)) return std::hypot(z - nose_, rho) <= tol;
  return std::hypot(z, rho + offset_) <= arc_ + tol;
}

Aabb Ogive::bounds() const {
  // The nose lies inside the shank's cylinder continued to the tip.
  Vec3 ext;
  for (int d = 0; d < 3; ++d)
    ext[d] = radius_ * std::sqrt(std::max(0.0, 1.0 - axis_[d] * axis_[d]));
  const Vec3 tip = base_ + (length_ + nose_) * axis_;
  return {min(base_, tip) - ext, max(base_, tip) + ext};
}

double Ogive::volume() const {
  // asin(L_n / R) as atan2(L_n, c): accurate near the hemisphere (c -> 0) and for long noses.
  const double R2 = arc_ * arc_;
  const double nose = std::numbers::pi * (R2 * nose_ - nose_ * nose_ * nose_ / 3.0 -
                                          offset_ * R2 * std::atan2(nose_, offset_));
  return std::numbers::pi * radius_ * radius_ * length_ + nose;
}
std::string Ogive::describe() const {
  return fmt::format("ogive R={} shank L={} CRH={} (nose length {:.6g}, total {:.6g})", radius_,
                     length_, crh_, nose_, length_ + nose_);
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

bool Rectangle::contains(Vec3 p, double tol) const {
  return p.x >= x0_ - tol && p.x <= x1_ + tol && p.y >= y0_ - tol && p.y <= y1_ + tol;
}
std::string Rectangle::describe() const {
  return fmt::format("rectangle [{}, {}]-[{}, {}]", x0_, y0_, x1_, y1_);
}

bool Disk::contains(Vec3 p, double tol) const {
  const double r = std::hypot(p.x - cx_, p.y - cy_);
  return r <= r_ + tol && (in_ <= 0 || r >= in_ - tol);
}
double Disk::volume() const {
  return std::numbers::pi * (r_ * r_ - in_ * in_);
}
std::string Disk::describe() const {
  return fmt::format("disk R={} r={}", r_, in_);
}

HalfDisk::HalfDisk(double cx, double cy, double radius, double nx, double ny)
    : cx_(cx), cy_(cy), r_(radius), nx_(nx / std::hypot(nx, ny)), ny_(ny / std::hypot(nx, ny)) {}
bool HalfDisk::contains(Vec3 p, double tol) const {
  const double dx = p.x - cx_, dy = p.y - cy_;
  return std::hypot(dx, dy) <= r_ + tol && dx * nx_ + dy * ny_ >= -tol;
}
Aabb HalfDisk::bounds() const {
  // The half disk's extent: the arc's extreme points plus the two ends of the flat edge.
  double lo[2] = {cx_ - ny_ * r_, cy_ + nx_ * r_}, hi[2] = {lo[0], lo[1]};
  auto grow = [&](double x, double y) {
    lo[0] = std::min(lo[0], x);
    lo[1] = std::min(lo[1], y);
    hi[0] = std::max(hi[0], x);
    hi[1] = std::max(hi[1], y);
  };
  grow(cx_ + ny_ * r_, cy_ - nx_ * r_);
  const double ext[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
  for (const auto& e : ext)
    if (e[0] * nx_ + e[1] * ny_ >= 0) grow(cx_ + e[0] * r_, cy_ + e[1] * r_);
  return {{lo[0], lo[1], 0}, {hi[0], hi[1], 0}};
}
double HalfDisk::volume() const {
  return 0.5 * std::numbers::pi * r_ * r_;
}
std::string HalfDisk::describe() const {
  return fmt::format("half disk R={}", r_);
}

Polygon::Polygon(std::vector<std::pair<double, double>> vertices) : v_(std::move(vertices)) {}
bool Polygon::contains(Vec3 p, double tol) const {
  // Even-odd rule; points within tol of an edge count as inside.
  bool inside = false;
  const std::size_t n = v_.size();
  for (std::size_t a = 0, b = n - 1; a < n; b = a++) {
    const auto [xa, ya] = v_[a];
    const auto [xb, yb] = v_[b];
    const double ex = xb - xa, ey = yb - ya, len2 = ex * ex + ey * ey;
    const double t =
        len2 > 0 ? std::clamp(((p.x - xa) * ex + (p.y - ya) * ey) / len2, 0.0, 1.0) : 0;
    if (std::hypot(p.x - (xa + t * ex), p.y - (ya + t * ey)) <= tol) return true;
    if ((ya > p.y) != (yb > p.y) && p.x < xa + (p.y - ya) * ex / ey) inside = !inside;
  }
  return inside;
}
Aabb Polygon::bounds() const {
  Aabb b{{v_[0].first, v_[0].second, 0}, {v_[0].first, v_[0].second, 0}};
  for (const auto& [x, y] : v_) {
    b.lo = min(b.lo, {x, y, 0});
    b.hi = max(b.hi, {x, y, 0});
  }
  return b;
}
double Polygon::volume() const {
  double a = 0;
  for (std::size_t i = 0, j = v_.size() - 1; i < v_.size(); j = i++)
    a += v_[j].first * v_[i].second - v_[i].first * v_[j].second;
  return 0.5 * std::abs(a);
}
std::string Polygon::describe() const {
  return fmt::format("polygon of {} vertices", v_.size());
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
