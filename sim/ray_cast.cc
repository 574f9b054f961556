#include "sim/ray_cast.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "model/overloaded.h"

namespace sim {
namespace internal {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Real roots of a t^2 + 2 b t + c = 0 in a form that avoids cancellation; returns how many
// (0, 1 or 2) are written to t. A (near) zero `a` is solved as the linear equation.
int SolveQuadratic(double a, double b, double c, double t[2]) {
  if (std::abs(a) < 1e-300) {
    if (b == 0) return 0;
    t[0] = -c / (2 * b);
    return 1;
  }
  double disc = b * b - a * c;
  if (disc < 0) {
    // A tangent ray (e.g. down a cone's axis through its apex) whose discriminant rounded below 0.
    if (disc < -1e-14 * b * b) return 0;
    disc = 0;
  }
  const double q = -(b + std::copysign(std::sqrt(disc), b));
  if (q == 0) {  // b == 0 and c == 0: a double root at 0
    t[0] = 0;
    return 1;
  }
  t[0] = q / a;
  t[1] = c / q;
  return 2;
}

double Sphere(double r, const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  double t[2];
  const int n = SolveQuadratic(d.squaredNorm(), o.dot(d), o.squaredNorm() - r * r, t);
  double best = kInf;
  for (int i = 0; i < n; ++i)
    if (t[i] > 0) best = std::min(best, t[i]);
  return best;
}

// Slabs. An axis with a zero direction component is either always inside its slab or never.
double Box(const Eigen::Vector3d& size, const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  double t_near = -kInf, t_far = kInf;
  for (int i = 0; i < 3; ++i) {
    const double h = 0.5 * size[i];
    if (d[i] == 0) {
      if (std::abs(o[i]) > h) return kInf;
      continue;
    }
    double t0 = (-h - o[i]) / d[i], t1 = (h - o[i]) / d[i];
    if (t0 > t1) std::swap(t0, t1);
    t_near = std::max(t_near, t0);
    t_far = std::min(t_far, t1);
    if (t_near > t_far) return kInf;
  }
  if (t_near > 0) return t_near;
  if (t_far > 0) return t_far;
  return kInf;
}

// A disc of radius r in the plane z = z0, normal z.
double Disc(double r, double z0, const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  if (d.z() == 0) return kInf;
  const double t = (z0 - o.z()) / d.z();
  if (!(t > 0)) return kInf;
  const double x = o.x() + t * d.x(), y = o.y() + t * d.y();
  return x * x + y * y <= r * r ? t : kInf;
}

double Cylinder(double r, double h, const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  double best = std::min(Disc(r, 0.5 * h, o, d), Disc(r, -0.5 * h, o, d));
  const double a = d.x() * d.x() + d.y() * d.y();
  if (a > 0) {
    double t[2];
    const int n =
        SolveQuadratic(a, o.x() * d.x() + o.y() * d.y(), o.x() * o.x() + o.y() * o.y() - r * r, t);
    for (int i = 0; i < n; ++i) {
      if (t[i] > 0 && t[i] < best && std::abs(o.z() + t[i] * d.z()) <= 0.5 * h) best = t[i];
    }
  }
  return best;
}

// Side: x^2 + y^2 = k^2 w^2 with w = h/2 - z in [0, h] (w = 0 at the apex), k = r / h.
double Cone(double r, double h, const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  double best = Disc(r, -0.5 * h, o, d);
  const double k2 = (r / h) * (r / h);
  const double w0 = 0.5 * h - o.z();
  double t[2];
  const int n = SolveQuadratic(d.x() * d.x() + d.y() * d.y() - k2 * d.z() * d.z(),
                               o.x() * d.x() + o.y() * d.y() + k2 * w0 * d.z(),
                               o.x() * o.x() + o.y() * o.y() - k2 * w0 * w0, t);
  for (int i = 0; i < n; ++i) {
    if (!(t[i] > 0) || t[i] >= best) continue;
    const double w = w0 - t[i] * d.z();
    if (w >= 0 && w <= h) best = t[i];  // w < 0 is the mirrored nappe above the apex
  }
  return best;
}

}  // namespace
}  // namespace internal

double IntersectRay(const model::Shape& shape, const Eigen::Vector3d& origin_P,
                    const Eigen::Vector3d& direction_P) {
  if (!origin_P.allFinite() || !direction_P.allFinite() || direction_P.squaredNorm() == 0) {
    return internal::kInf;
  }
  const auto& o = origin_P;
  const auto& d = direction_P;
  return std::visit(
      model::Overloaded{
          [&](const model::Sphere& s) { return internal::Sphere(s.radius(), o, d); },
          [&](const model::Cylinder& c) {
            return internal::Cylinder(c.radius(), c.height(), o, d);
          },
          [&](const model::Cone& c) { return internal::Cone(c.radius(), c.height(), o, d); },
          [&](const model::Box& b) { return internal::Box(b.size(), o, d); }},
      shape);
}

double IntersectRay(const std::vector<model::Primitive>& primitives_F,
                    const Eigen::Vector3d& origin_F, const Eigen::Vector3d& direction_F, int* hit) {
  double best = internal::kInf;
  int best_index = -1;
  for (size_t i = 0; i < primitives_F.size(); ++i) {
    const model::Primitive& p = primitives_F[i];
    const Eigen::Isometry3d X_PF = p.X_WP.inverse();
    const double t = IntersectRay(p.shape, X_PF * origin_F, X_PF.linear() * direction_F);
    if (t < best) {
      best = t;
      best_index = static_cast<int>(i);
    }
  }
  if (hit != nullptr) *hit = best_index;
  return best;
}

}  // namespace sim
