#pragma once
// Solid primitives and their combinations. A shape answers whether a point lies inside it
// (boundary included, within a tolerance) and gives an axis-aligned bounding box.
#include <memory>
#include <string>
#include <vector>

#include "peridot/core/vec3.hpp"

namespace peridot::geometry {

struct Aabb {
  Vec3 lo, hi;
};

class Shape {
 public:
  virtual ~Shape() = default;
  // True when p is inside or on the boundary, the shape grown by tol in every direction.
  virtual bool contains(Vec3 p, double tol) const = 0;
  virtual Aabb bounds() const = 0;
  // Exact volume where the shape knows it (primitives, disjoint-free combinations skipped).
  virtual double volume() const = 0;
  virtual std::string describe() const = 0;
};

using ShapePtr = std::shared_ptr<const Shape>;

class Box final : public Shape {
 public:
  Box(Vec3 lo, Vec3 hi) : lo_(lo), hi_(hi) {}
  bool contains(Vec3 p, double tol) const override;
  Aabb bounds() const override { return {lo_, hi_}; }
  double volume() const override;
  std::string describe() const override;

 private:
  Vec3 lo_, hi_;
};

// Solid or hollow circular cylinder: base centre, axis direction (normalised here), radii and
// length along the axis from the base.
class Cylinder final : public Shape {
 public:
  Cylinder(Vec3 base, Vec3 axis, double radius, double inner_radius, double length);
  bool contains(Vec3 p, double tol) const override;
  Aabb bounds() const override;
  double volume() const override;
  std::string describe() const override;

 private:
  Vec3 base_, axis_;
  double radius_, inner_, length_;
};

// A tangent-ogive-nosed cylinder (a projectile): a solid cylinder of radius r from the base
// along the axis for the shank length L (>= 0), then a nose whose profile is an arc of radius
// R = CRH * 2r (CRH, the caliber-radius-head ratio, >= 0.5) tangent to the shank, with its tip
// on the axis. With c = R - r (the arc's centre lies c off the axis, on the far side, level with
// the shank's end) and z the distance past the shank, the nose's radius is
//   rho(z) = sqrt(R^2 - z^2) - c,   0 <= z <= L_n = sqrt(R^2 - c^2) = sqrt(2 R r - r^2),
// and its volume, pi times the integral of rho^2 over [0, L_n],
//   V_n = pi (R^2 L_n - L_n^3 / 3 - c R^2 asin(L_n / R)),
// so that V = pi r^2 L + V_n. CRH = 0.5 is a hemisphere (c = 0, L_n = r, V_n = 2 pi r^3 / 3).
// contains() grows the solid by tol: the distance to the nose is |P - C| - R from the arc's
// centre C, or the distance to the tip for points beyond the tip's normal cone.
class Ogive final : public Shape {
 public:
  Ogive(Vec3 base, Vec3 axis, double radius, double length, double caliber_radius_head);
  bool contains(Vec3 p, double tol) const override;
  Aabb bounds() const override;
  double volume() const override;
  std::string describe() const override;
  double nose_length() const { return nose_; }
  double ogive_radius() const { return arc_; }

 private:
  Vec3 base_, axis_;
  double radius_, length_, crh_, arc_, offset_, nose_;
};

class Sphere final : public Shape {
 public:
  Sphere(Vec3 center, double radius) : c_(center), r_(radius) {}
  bool contains(Vec3 p, double tol) const override;
  Aabb bounds() const override;
  double volume() const override;
  std::string describe() const override;

 private:
  Vec3 c_;
  double r_;
};

// Plane (2D) shapes live in the x-y plane: they ignore z, and their bounds have zero extent in
// z, so a lattice fills them with one layer of nodes at z = 0. volume() is their area.

class Rectangle final : public Shape {
 public:
  Rectangle(double x0, double y0, double x1, double y1) : x0_(x0), y0_(y0), x1_(x1), y1_(y1) {}
  bool contains(Vec3 p, double tol) const override;
  Aabb bounds() const override { return {{x0_, y0_, 0}, {x1_, y1_, 0}}; }
  double volume() const override { return (x1_ - x0_) * (y1_ - y0_); }
  std::string describe() const override;

 private:
  double x0_, y0_, x1_, y1_;
};

// Disk, or annulus when inner > 0.
class Disk final : public Shape {
 public:
  Disk(double cx, double cy, double radius, double inner)
      : cx_(cx), cy_(cy), r_(radius), in_(inner) {}
  bool contains(Vec3 p, double tol) const override;
  Aabb bounds() const override { return {{cx_ - r_, cy_ - r_, 0}, {cx_ + r_, cy_ + r_, 0}}; }
  double volume() const override;
  std::string describe() const override;

 private:
  double cx_, cy_, r_, in_;
};

// Half of a disk: the points of the disk with (p - centre) . normal >= 0 (the flat edge passes
// through the centre, normal to `normal`). The notched semi-circular bend (NSCB) specimen.
class HalfDisk final : public Shape {
 public:
  HalfDisk(double cx, double cy, double radius, double nx, double ny);
  bool contains(Vec3 p, double tol) const override;
  Aabb bounds() const override;
  double volume() const override;
  std::string describe() const override;

 private:
  double cx_, cy_, r_, nx_, ny_;
};

// Simple polygon (vertices in order, either orientation; even-odd rule).
class Polygon final : public Shape {
 public:
  explicit Polygon(std::vector<std::pair<double, double>> vertices);
  bool contains(Vec3 p, double tol) const override;
  Aabb bounds() const override;
  double volume() const override;
  std::string describe() const override;

 private:
  std::vector<std::pair<double, double>> v_;
};

class Union final : public Shape {
 public:
  explicit Union(std::vector<ShapePtr> parts) : parts_(std::move(parts)) {}
  bool contains(Vec3 p, double tol) const override;
  Aabb bounds() const override;
  double volume() const override;  // sum of parts: exact only for disjoint parts
  std::string describe() const override;

 private:
  std::vector<ShapePtr> parts_;
};

// A minus B. Bounds are those of A.
class Difference final : public Shape {
 public:
  Difference(ShapePtr a, ShapePtr b) : a_(std::move(a)), b_(std::move(b)) {}
  bool contains(Vec3 p, double tol) const override;
  Aabb bounds() const override { return a_->bounds(); }
  double volume() const override;  // vol(A) - vol(B): exact only when B lies inside A
  std::string describe() const override;

 private:
  ShapePtr a_, b_;
};

}  // namespace peridot::geometry
