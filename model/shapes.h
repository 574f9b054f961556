#pragma once
/// @file
/// The four shape primitives of the paper, as small validated values. Each is expressed in its own
/// frame P: centred at the origin, axis of symmetry +z. Sizes in metres.
/// - Sphere: radius.
/// - Cylinder: radius, height; spans z in [-h/2, h/2].
/// - Cone: base radius, height; base disc at z = -h/2, apex at z = +h/2 (FCL's convention).
/// - Box: full side lengths along x, y, z (FCL's convention, not half extents).
/// Constructors throw std::invalid_argument unless every size is finite and > 0.

#include <string>
#include <variant>

#include <Eigen/Core>

namespace model {

class Sphere {
 public:
  explicit Sphere(double radius);
  double radius() const { return radius_; }
  std::string ToString() const;

 private:
  double radius_;
};

class Cylinder {
 public:
  Cylinder(double radius, double height);
  double radius() const { return radius_; }
  double height() const { return height_; }
  std::string ToString() const;

 private:
  double radius_, height_;
};

class Cone {
 public:
  Cone(double radius, double height);
  double radius() const { return radius_; }
  double height() const { return height_; }
  std::string ToString() const;

 private:
  double radius_, height_;
};

class Box {
 public:
  Box(double size_x, double size_y, double size_z);
  explicit Box(const Eigen::Vector3d& size) : Box(size.x(), size.y(), size.z()) {}
  const Eigen::Vector3d& size() const { return size_; }
  std::string ToString() const;

 private:
  Eigen::Vector3d size_;
};

/// The closed set of primitives; use std::visit.
using Shape = std::variant<Sphere, Cylinder, Cone, Box>;

/// "sphere", "cylinder", "cone" or "box".
std::string TypeName(const Shape& shape);
std::string ToString(const Shape& shape);
/// Volume in m^3.
double Volume(const Shape& shape);
/// The centroid of the solid in its frame P (non-zero only for the cone: z = -h/4).
Eigen::Vector3d Centroid(const Shape& shape);
/// The largest distance from the origin of P to a point of the solid.
double BoundingRadius(const Shape& shape);

}  // namespace model
