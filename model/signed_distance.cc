#include "model/signed_distance.h"

#include <algorithm>
#include <cmath>
#include <variant>

#include "model/overloaded.h"

namespace model {

double SignedDistance(const Shape& shape, const Eigen::Vector3d& p) {
  return std::visit(Overloaded{
                        [&](const Sphere& s) { return p.norm() - s.radius(); },
                        [&](const Cylinder& c) {
                          const Eigen::Vector2d d(p.head<2>().norm() - c.radius(),
                                                  std::abs(p.z()) - 0.5 * c.height());
                          return std::min(d.maxCoeff(), 0.0) + d.cwiseMax(0.0).norm();
                        },
                        [&](const Box& b) {
                          const Eigen::Vector3d q = p.cwiseAbs() - 0.5 * b.size();
                          return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
                        },
                        [&](const Cone& c) {
                          // In the (radial, z) half-plane: the base segment at z = -h and the slant
                          // segment from the base rim (r, -h) to the apex (0, +h), h the half
                          // height.
                          const double h = 0.5 * c.height(), r = c.radius();
                          const Eigen::Vector2d q(p.head<2>().norm(), p.z());
                          const Eigen::Vector2d k1(0.0, h), k2(-r, 2.0 * h);
                          const Eigen::Vector2d ca(q.x() - std::min(q.x(), q.y() < 0.0 ? r : 0.0),
                                                   std::abs(q.y()) - h);
                          const double t =
                              std::clamp((k1 - q).dot(k2) / k2.squaredNorm(), 0.0, 1.0);
                          const Eigen::Vector2d cb = q - k1 + k2 * t;
                          const double s = (cb.x() < 0.0 && ca.y() < 0.0) ? -1.0 : 1.0;
                          return s * std::sqrt(std::min(ca.squaredNorm(), cb.squaredNorm()));
                        },
                    },
                    shape);
}

double SignedDistance(const Primitive& primitive, const Eigen::Vector3d& p_WQ) {
  return SignedDistance(primitive.shape, primitive.X_WP.inverse() * p_WQ);
}

}  // namespace model
