#pragma once
// Test helper: single-view clouds of known primitives, made by exact ray casting
// (sim::IntersectRay), and measures of a mesh against the true shapes. W is the table's frame (z
// up, the table at z = 0); C the camera's optical frame (x right, y down, z forward, the sensor at
// the origin).

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <random>
#include <vector>

#include "model/mesh.h"
#include "model/primitive.h"
#include "model/signed_distance.h"
#include "perception/point_cloud.h"
#include "sim/ray_cast.h"

namespace perception {
namespace testing {

// X_WC of a camera `distance` from target_W at `elevation` above the horizon and `azimuth` about
// W's z, looking at target_W.
inline Eigen::Isometry3d LookAt(const Eigen::Vector3d& target_W, double distance, double elevation,
                                double azimuth) {
  const Eigen::Vector3d c =
      target_W + distance * Eigen::Vector3d(std::cos(elevation) * std::cos(azimuth),
                                            std::cos(elevation) * std::sin(azimuth),
                                            std::sin(elevation));
  const Eigen::Vector3d z = (target_W - c).normalized();
  const Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ()).normalized();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
  X_WC.linear() << x, y, z;
  X_WC.translation() = c;
  return X_WC;
}

// The primitives re-expressed in another frame: X_AB * each pose (primitives given in B).
inline std::vector<model::Primitive> Transformed(const std::vector<model::Primitive>& prims_B,
                                                 const Eigen::Isometry3d& X_AB) {
  std::vector<model::Primitive> out = prims_B;
  for (auto& p : out) p.X_WP = X_AB * p.X_WP;
  return out;
}

struct Hit {
  double t = std::numeric_limits<double>::infinity();
  Eigen::Vector3d n_P = Eigen::Vector3d::Zero();
};

// First hit t > 0 of the ray o + t d (in P) with the solid (sim::IntersectRay), with the outward
// unit normal there: the gradient of the signed distance, by central differences of 1 µm.
inline Hit RayCast(const model::Shape& shape, const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  Hit h;
  h.t = sim::IntersectRay(shape, o, d);
  if (!std::isfinite(h.t)) return h;
  const Eigen::Vector3d p = o + h.t * d;
  constexpr double kStep = 1e-6;
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d e = kStep * Eigen::Vector3d::Unit(i);
    h.n_P[i] = model::SignedDistance(shape, p + e) - model::SignedDistance(shape, p - e);
  }
  h.n_P.normalize();
  return h;
}

// The first hit of the ray (in the primitives' frame) with their union (sim::IntersectRay), with
// the hit primitive's outward normal there in that frame in *n_out.
inline Hit RayCast(const std::vector<model::Primitive>& prims, const Eigen::Vector3d& o,
                   const Eigen::Vector3d& d, Eigen::Vector3d* n_out) {
  int k = -1;
  sim::IntersectRay(prims, o, d, &k);
  if (k < 0) return Hit{};
  const model::Primitive& p = prims[static_cast<size_t>(k)];
  const Eigen::Isometry3d X_PW = p.X_WP.inverse();
  const Hit h = RayCast(p.shape, X_PW * o, X_PW.linear() * d);
  *n_out = p.X_WP.linear() * h.n_P;
  return h;
}

// What a camera at the origin of C sees of `prims_C` (posed in C): rays on an angular grid of
// `spacing` / range around the direction to `target_C`, the first hit of each, moved along its ray
// by Gaussian noise of `sigma` (axial noise), with the true normal (it faces the sensor).
inline PointCloud SingleView(const std::vector<model::Primitive>& prims_C,
                             const Eigen::Vector3d& target_C, double radius, double spacing,
                             double sigma, std::mt19937* rng) {
  std::normal_distribution<double> noise(0.0, sigma);
  const double range = target_C.norm();
  const Eigen::Vector3d c = target_C / range;
  const Eigen::Vector3d a = c.unitOrthogonal(), b = c.cross(a);
  const double step = spacing / range;
  const int n = static_cast<int>(std::ceil(std::asin(std::min(1.0, radius / range)) / step)) + 2;
  PointCloud out;
  for (int i = -n; i <= n; ++i) {
    for (int j = -n; j <= n; ++j) {
      const Eigen::Vector3d d = (c + i * step * a + j * step * b).normalized();
      Eigen::Vector3d nrm = Eigen::Vector3d::Zero();
      const Hit h = RayCast(prims_C, Eigen::Vector3d::Zero(), d, &nrm);
      if (!std::isfinite(h.t)) continue;
      out.points.push_back(((h.t + noise(*rng)) * d).cast<float>());
      out.normals.push_back(nrm.cast<float>());
    }
  }
  return out;
}

// |distance| from p to the surface of the union of `prims` (exact outside all of them; inside, the
// distance to the nearest primitive's surface, which may be a little short where two overlap).
inline double DistanceToUnion(const std::vector<model::Primitive>& prims,
                              const Eigen::Vector3d& p) {
  double d = std::numeric_limits<double>::infinity();
  for (const auto& q : prims) d = std::min(d, model::SignedDistance(q, p));
  return std::abs(d);
}

// Volume of the union, counting cubes of edge `cell` whose centre is inside (m^3).
inline double UnionVolume(const std::vector<model::Primitive>& prims, double cell) {
  Eigen::AlignedBox3d box;
  for (const auto& p : prims) {
    const double r = model::BoundingRadius(p.shape);
    box.extend(p.X_WP.translation() + Eigen::Vector3d::Constant(r));
    box.extend(p.X_WP.translation() - Eigen::Vector3d::Constant(r));
  }
  const Eigen::Vector3i n = (box.sizes() / cell).array().ceil().cast<int>();
  long inside = 0;
  for (int i = 0; i < n.x(); ++i)
    for (int j = 0; j < n.y(); ++j)
      for (int k = 0; k < n.z(); ++k) {
        const Eigen::Vector3d p =
            box.min() + cell * (Eigen::Vector3d(i, j, k).array() + 0.5).matrix();
        for (const auto& q : prims) {
          if (model::SignedDistance(q, p) < 0) {
            ++inside;
            break;
          }
        }
      }
  return static_cast<double>(inside) * cell * cell * cell;
}

// Distance from p to triangle (a, b, c) (Ericson, Real-Time Collision Detection 5.1.5).
inline double PointTriangleDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                    const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return (p - a).norm();
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return (p - b).norm();
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return (p - (a + d1 / (d1 - d3) * ab)).norm();
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return (p - c).norm();
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return (p - (a + d2 / (d2 - d6) * ac)).norm();
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    return (p - (b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b))).norm();
  }
  const double denom = 1.0 / (va + vb + vc);
  return (p - (a + ab * (vb * denom) + ac * (vc * denom))).norm();
}

inline double DistanceToMesh(const model::TriangleMesh& mesh, const Eigen::Vector3d& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& t : mesh.triangles) {
    best = std::min(best, PointTriangleDistance(p, mesh.vertices[t[0]], mesh.vertices[t[1]],
                                                mesh.vertices[t[2]]));
  }
  return best;
}

// The q-quantile (0..1) of the values (copied).
inline double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  const size_t k = std::min(v.size() - 1, static_cast<size_t>(q * static_cast<double>(v.size())));
  std::nth_element(v.begin(), v.begin() + static_cast<long>(k), v.end());
  return v[k];
}

}  // namespace testing
}  // namespace perception
