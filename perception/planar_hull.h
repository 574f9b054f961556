#pragma once
/// @file
/// Convex hulls of points projected into a plane, and whether a point lies inside one: the
/// extent of a support's or a face's inliers, for the points that stand on it.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

namespace perception {

/// The convex hull of `points`, counter-clockwise, without collinear points (Andrew's monotone
/// chain). Fewer than three distinct points, or all on one line, give fewer than three vertices.
std::vector<Eigen::Vector2d> ConvexHull2(std::vector<Eigen::Vector2d> points);

/// Whether `q` is inside `hull` (ConvexHull2's order) by at least `margin` (m) from every edge; a
/// negative margin grows the hull by that much along its edges' normals. False for a hull of
/// fewer than three vertices.
bool InsideHull(const std::vector<Eigen::Vector2d>& hull, const Eigen::Vector2d& q, double margin);

/// Coordinates across a unit normal n: points projected into a plane along n, in a deterministic
/// orthonormal basis (u, v) of it.
class PlaneCoordinates {
 public:
  explicit PlaneCoordinates(const Eigen::Vector3d& n) : u_(n.unitOrthogonal()), v_(n.cross(u_)) {}
  Eigen::Vector2d operator()(const Eigen::Vector3f& p) const {
    const Eigen::Vector3d q = p.cast<double>();
    return Eigen::Vector2d(q.dot(u_), q.dot(v_));
  }

 private:
  Eigen::Vector3d u_, v_;
};

/// Heights above a plane (nhat, d) with nhat · p + d = 0 and nhat of unit length.
inline double Height(const Eigen::Vector4d& plane, const Eigen::Vector3f& p) {
  return plane.head<3>().dot(p.cast<double>()) + plane[3];
}

}  // namespace perception
