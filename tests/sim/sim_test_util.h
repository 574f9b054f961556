#pragma once
// Independent geometry for the sim tests: distance to a primitive's surface, lowest point.

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

#include "model/overloaded.h"
#include "model/primitive.h"
#include "model/scene.h"

namespace sim_test {

// Distance from q to the segment a-b in the plane.
inline double SegmentDistance(const Eigen::Vector2d& q, const Eigen::Vector2d& a,
                              const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double s = std::clamp((q - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (q - (a + s * ab)).norm();
}

// Unsigned distance from q_P (in the primitive's frame P) to the boundary of the closed solid.
// Round shapes: in the (rho, z) half-plane, the distance to the generating outline.
inline double SurfaceDistance(const model::Shape& shape, const Eigen::Vector3d& q) {
  const Eigen::Vector2d rz(std::hypot(q.x(), q.y()), q.z());
  return std::visit(
      model::Overloaded{[&](const model::Sphere& s) { return std::abs(q.norm() - s.radius()); },
                        [&](const model::Cylinder& c) {
                          const double r = c.radius(), h = c.height() / 2;
                          return std::min({SegmentDistance(rz, {r, -h}, {r, h}),
                                           SegmentDistance(rz, {0, h}, {r, h}),
                                           SegmentDistance(rz, {0, -h}, {r, -h})});
                        },
                        [&](const model::Cone& c) {
                          const double r = c.radius(), h = c.height() / 2;
                          return std::min(SegmentDistance(rz, {0, -h}, {r, -h}),
                                          SegmentDistance(rz, {r, -h}, {0, h}));
                        },
                        [&](const model::Box& b) {
                          const Eigen::Vector3d h = 0.5 * b.size();
                          const Eigen::Vector3d out = (q.cwiseAbs() - h).cwiseMax(0.0);
                          if (out.squaredNorm() > 0) return out.norm();
                          return (h - q.cwiseAbs()).minCoeff();
                        }},
      shape);
}

// Distance from p_W to the nearest surface among the entry's primitives.
inline double SurfaceDistance(const model::SceneObject& entry, const Eigen::Vector3d& p_W) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& p : entry.primitives) {
    best = std::min(best, SurfaceDistance(p.shape, p.X_WP.inverse() * p_W));
  }
  return best;
}

// The lowest z in W of the primitive's solid (its support point along -z).
inline double LowestZ(const model::Primitive& p) {
  const Eigen::Vector3d c = p.X_WP.translation();
  const Eigen::Matrix3d& R = p.X_WP.linear();
  const double az = R(2, 2);  // z of the axis
  const double across = std::hypot(R(0, 2), R(1, 2));  // well conditioned near upright
  return std::visit(
      model::Overloaded{[&](const model::Sphere& s) { return c.z() - s.radius(); },
                        [&](const model::Cylinder& k) {
                          return c.z() - k.height() / 2 * std::abs(az) - k.radius() * across;
                        },
                        [&](const model::Cone& k) {
                          const double apex = c.z() + k.height() / 2 * az;
                          const double rim = c.z() - k.height() / 2 * az - k.radius() * across;
                          return std::min(apex, rim);
                        },
                        [&](const model::Box& b) {
                          const Eigen::Vector3d& s = b.size();
                          return c.z() -
                                 0.5 * (std::abs(R(2, 0)) * s.x() + std::abs(R(2, 1)) * s.y() +
                                        std::abs(R(2, 2)) * s.z());
                        }},
      p.shape);
}

inline double LowestZ(const model::SceneObject& o) {
  double z = std::numeric_limits<double>::infinity();
  for (const auto& p : o.primitives) z = std::min(z, LowestZ(p));
  return z;
}

// The entry with every primitive moved by X_AB (poses in B become poses in A).
inline model::SceneObject Moved(const Eigen::Isometry3d& X_AB, model::SceneObject o) {
  for (auto& p : o.primitives) p.X_WP = X_AB * p.X_WP;
  return o;
}

}  // namespace sim_test
