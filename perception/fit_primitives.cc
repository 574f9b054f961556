#include "perception/fit_primitives.h"

#include <pcl/ModelCoefficients.h>
#include <pcl/PointIndices.h>
#include <pcl/point_types.h>
#include <pcl/sample_consensus/method_types.h>
#include <pcl/sample_consensus/model_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/sac_segmentation.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdint>
#include <cstring>
#include <functional>
#include <limits>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>

#include "model/parallel_for.h"
#include "perception/clusters.h"

namespace perception {
namespace internal {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;
using Eigen::VectorXd;

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string Bad(const std::string& field, double value, const std::string& rule) {
  return "FitOptions: " + field + " must be " + rule + "; got " + std::to_string(value);
}

enum class Type { kSphere = 0, kCylinder = 1, kCone = 2, kBox = 3 };
const char* Name(Type t) {
  static const char* names[] = {"sphere", "cylinder", "cone", "box"};
  return names[static_cast<int>(t)];
}
// Surface parameters, for the model-selection penalty.
int Dof(Type t) {
  static const int dof[] = {4, 5, 6, 9};
  return dof[static_cast<int>(t)];
}

// One primitive hypothesis in frame C. Infinite surfaces while fitting; finite after Extent().
struct Model {
  Type type = Type::kSphere;
  Vector3d c =
      Vector3d::Zero();  // sphere centre, point on the cylinder axis, cone apex, box centre
  Vector3d a = Vector3d::UnitZ();     // cylinder axis; cone axis from the apex toward the base
  double r = 0;                       // sphere or cylinder radius
  double theta = 0;                   // cone half-angle
  Matrix3d R = Matrix3d::Identity();  // box axes (columns)
  Vector3d half = Vector3d::Zero();   // box half sizes
  double t0 = 0, t1 = 0;  // cylinder: extent along a from c; cone: base distance from the apex
};

// The points being fitted, as doubles.
struct Points {
  std::vector<Vector3d> p, n;
  // Each point's normal neighbourhood (FitOptions::normal_radius / normal_k; indices into p, the
  // point itself included), or empty.
  std::vector<std::vector<int>> neighbours;
  size_t size() const { return p.size(); }
};

// Orthonormal x, y for a unit z, chosen deterministically.
Matrix3d FrameFromZ(const Vector3d& z) {
  int k = 0;
  z.cwiseAbs().minCoeff(&k);
  Vector3d e = Vector3d::Zero();
  e[k] = 1;
  const Vector3d x = (e - e.dot(z) * z).normalized();
  Matrix3d R;
  R.col(0) = x;
  R.col(1) = z.cross(x);
  R.col(2) = z;
  return R;
}

// cos, sin and tan of a cone's half-angle, memoized per thread: the fitter evaluates one model on
// every point in a row, and the trigonometry is otherwise a third of the distance's cost. Keyed on
// the bits of theta, so -0 and +0 (whose sines differ in sign) are not confused.
struct HalfAngleTrig {
  bool set = false;
  uint64_t bits = 0;
  double ct = 0, st = 0, tn = 0;
};
const HalfAngleTrig& Trig(double theta) {
  thread_local HalfAngleTrig t;
  uint64_t bits = 0;
  std::memcpy(&bits, &theta, sizeof bits);
  if (!t.set || bits != t.bits) {
    t.set = true;
    t.bits = bits;
    t.ct = std::cos(theta);
    t.st = std::sin(theta);
    t.tn = std::tan(theta);
  }
  return t;
}

// Signed distance of p to the surface (positive outside) and the outward normal there.
// `finite` false: the infinite side surface (cylinder, cone) used while fitting.
// kNormal false: the distance alone (the same value), *nhat untouched: least squares' residuals
// need no normal, and the normal's divisions are a good part of the cost.
template <bool kNormal, Type kType>
[[gnu::always_inline]] inline double DistanceOf(const Model& m, bool finite, const Vector3d& p,
                                                Vector3d* nhat) {
  if constexpr (kType == Type::kSphere) {
    const Vector3d v = p - m.c;
    const double len = v.norm();
    if constexpr (kNormal) *nhat = len > 0 ? Vector3d(v / len) : Vector3d::UnitZ();
    return len - m.r;
  } else if constexpr (kType == Type::kCylinder) {
    const Vector3d v = p - m.c;
    const double t = v.dot(m.a);
    const Vector3d w = v - t * m.a;
    const double rho = w.norm();
    Vector3d u;
    if constexpr (kNormal) u = rho > 0 ? Vector3d(w / rho) : FrameFromZ(m.a).col(0);
    const double dx = rho - m.r;
    if (!finite) {
      if constexpr (kNormal) *nhat = u;
      return dx;
    }
    const double hm = 0.5 * (m.t0 + m.t1), hh = 0.5 * (m.t1 - m.t0);
    const double s = t >= hm ? 1.0 : -1.0;
    const double dy = std::abs(t - hm) - hh;
    if (dx > 0 || dy > 0) {
      const double ox = std::max(dx, 0.0), oy = std::max(dy, 0.0);
      const double d = std::hypot(ox, oy);
      if constexpr (kNormal) *nhat = (ox * u + oy * s * m.a) / d;
      return d;
    }
    if (dx > dy) {
      if constexpr (kNormal) *nhat = u;
      return dx;
    }
    if constexpr (kNormal) *nhat = s * m.a;
    return dy;
  } else if constexpr (kType == Type::kCone) {
    const Vector3d v = p - m.c;
    const double h = v.dot(m.a);
    const Vector3d w = v - h * m.a;
    const double rho = w.norm();
    const HalfAngleTrig& trig = Trig(m.theta);
    const double ct = trig.ct, st = trig.st;
    Vector3d side;
    if constexpr (kNormal) {
      const Vector3d u = rho > 0 ? Vector3d(w / rho) : FrameFromZ(m.a).col(0);
      side = ct * u - st * m.a;
    }
    if (!finite) {
      if (h * ct + rho * st < 0) {  // nearest to the apex
        const double len = v.norm();
        if constexpr (kNormal) *nhat = len > 0 ? Vector3d(v / len) : side;
        return len;
      }
      if constexpr (kNormal) *nhat = side;
      return rho * ct - h * st;
    }
    const double R = m.t1 * trig.tn;
    // 2-D (rho, h): lateral segment apex (0,0) to rim (R, t1); base segment (0,t1) to (R,t1).
    const double len2 = R * R + m.t1 * m.t1;
    const double s = std::clamp((rho * R + h * m.t1) / len2, 0.0, 1.0);
    const double dl = std::hypot(rho - s * R, h - s * m.t1);
    const double db = std::hypot(rho - std::clamp(rho, 0.0, R), h - m.t1);
    const bool inside = h >= 0 && h <= m.t1 && rho * ct <= h * st;
    if (dl <= db) {
      if constexpr (kNormal) *nhat = side;
      return inside ? -dl : dl;
    }
    if constexpr (kNormal) *nhat = m.a;
    return inside ? -db : db;
  } else if constexpr (kType == Type::kBox) {
    const Vector3d q = m.R.transpose() * (p - m.c);
    const Vector3d e = q.cwiseAbs() - m.half;
    if ((e.array() > 0).any()) {
      const Vector3d o = e.cwiseMax(0.0);
      const double d = o.norm();
      if constexpr (kNormal) {
        Vector3d nl;
        for (int k = 0; k < 3; ++k) nl[k] = (q[k] >= 0 ? 1.0 : -1.0) * o[k] / d;
        *nhat = m.R * nl;
      }
      return d;
    }
    int k = 0;
    const double d = e.maxCoeff(&k);
    if constexpr (kNormal) *nhat = (q[k] >= 0 ? 1.0 : -1.0) * m.R.col(k);
    return d;
  }
  return kInf;
}

template <bool kNormal>
double DistanceT(const Model& m, bool finite, const Vector3d& p, Vector3d* nhat) {
  switch (m.type) {
    case Type::kSphere:
      return DistanceOf<kNormal, Type::kSphere>(m, finite, p, nhat);
    case Type::kCylinder:
      return DistanceOf<kNormal, Type::kCylinder>(m, finite, p, nhat);
    case Type::kCone:
      return DistanceOf<kNormal, Type::kCone>(m, finite, p, nhat);
    case Type::kBox:
      return DistanceOf<kNormal, Type::kBox>(m, finite, p, nhat);
  }
  return kInf;
}

double Distance(const Model& m, bool finite, const Vector3d& p, Vector3d* nhat) {
  return DistanceT<true>(m, finite, p, nhat);
}

// The sign (+1 or -1) of the majority of n_i · nhat_i among the points within `gate` of the
// surface: +1 when the cloud's normals face outward (a view from outside), -1 for inward normals
// (e.g. a full scan with the "sensor" at its centre).
double NormalSign(const Model& m, bool finite, const Points& pts, const std::vector<int>& idx,
                  double gate) {
  double sum = 0;
  Vector3d nm;
  for (int i : idx) {
    const double d = Distance(m, finite, pts.p[i], &nm);
    if (std::abs(d) < gate) sum += pts.n[i].dot(nm);
  }
  return sum >= 0 ? 1.0 : -1.0;
}

// Height of p above the plane (n, d).
double Height(const Eigen::Vector4d& plane, const Vector3d& p) {
  return plane.head<3>().dot(p) + plane[3];
}

std::vector<int> Iota(size_t n) {
  std::vector<int> v(n);
  for (size_t i = 0; i < n; ++i) v[i] = static_cast<int>(i);
  return v;
}

// Points within `gate` of the surface whose normal agrees with it.
std::vector<int> Select(const Model& m, bool finite, const Points& pts, const std::vector<int>& idx,
                        double gate, double cos_max) {
  const double sign = NormalSign(m, finite, pts, idx, gate);
  std::vector<int> out;
  Vector3d nm;
  for (int i : idx) {
    const double d = Distance(m, finite, pts.p[i], &nm);
    if (std::abs(d) < gate && sign * pts.n[i].dot(nm) >= cos_max) out.push_back(i);
  }
  return out;
}

// ---- Least squares -------------------------------------------------------------------------

// Parameters of the surface; with `finite`, also the cylinder's (t0, t1) and the cone's t1.
VectorXd Pack(const Model& m, bool finite) {
  VectorXd x;
  switch (m.type) {
    case Type::kSphere:
      x.resize(4);
      x << m.c, m.r;
      break;
    case Type::kCylinder:
      x.resize(7);
      x << m.c, m.a, m.r;
      break;
    case Type::kCone:
      x.resize(7);
      x << m.c, m.a, m.theta;
      break;
    case Type::kBox:
      x.resize(9);
      x << m.c, Vector3d::Zero(), m.half;  // rotation relative to m.R
      break;
  }
  if (finite && m.type == Type::kCylinder) {
    x.conservativeResize(9);
    x.tail<2>() << m.t0, m.t1;
  } else if (finite && m.type == Type::kCone) {
    x.conservativeResize(8);
    x[7] = m.t1;
  }
  return x;
}

Model Unpack(const VectorXd& x, const Model& base) {
  Model m = base;
  m.c = x.head<3>();
  switch (m.type) {
    case Type::kSphere:
      m.r = x[3];
      break;
    case Type::kCylinder:
      m.a = x.segment<3>(3).normalized();
      m.r = x[6];
      if (x.size() == 9) {
        m.t0 = x[7];
        m.t1 = x[8];
      }
      break;
    case Type::kCone:
      m.a = x.segment<3>(3).normalized();
      m.theta = x[6];
      if (x.size() == 8) m.t1 = x[7];
      break;
    case Type::kBox: {
      const Vector3d w = x.segment<3>(3);
      const double angle = w.norm();
      if (angle > 0) m.R = base.R * Eigen::AngleAxisd(angle, w / angle).toRotationMatrix();
      m.half = x.segment<3>(6);
      break;
    }
  }
  return m;
}

// Distances of the points idx, each times its weight's square root.
// (The type chosen once per call, not once per point: the distance is inlined into the loop.)
template <Type kType>
void ResidualsOf(const Model& m, bool finite, const Points& pts, const std::vector<int>& idx,
                 const VectorXd& sqrt_w, VectorXd* r) {
  for (size_t k = 0; k < idx.size(); ++k)
    (*r)[k] = sqrt_w[k] * DistanceOf<false, kType>(m, finite, pts.p[idx[k]], nullptr);
}
void Residuals(const Model& m, bool finite, const Points& pts, const std::vector<int>& idx,
               const VectorXd& sqrt_w, VectorXd* r) {
  r->resize(static_cast<Eigen::Index>(idx.size()));
  switch (m.type) {
    case Type::kSphere:
      return ResidualsOf<Type::kSphere>(m, finite, pts, idx, sqrt_w, r);
    case Type::kCylinder:
      return ResidualsOf<Type::kCylinder>(m, finite, pts, idx, sqrt_w, r);
    case Type::kCone:
      return ResidualsOf<Type::kCone>(m, finite, pts, idx, sqrt_w, r);
    case Type::kBox:
      return ResidualsOf<Type::kBox>(m, finite, pts, idx, sqrt_w, r);
  }
  r->setConstant(kInf);  // no other type
}

// Levenberg-Marquardt with a forward-difference Jacobian on the true point-to-surface distance.
// The damping adds a small multiple of the identity so gauge directions (a point sliding along a
// cylinder's axis, the axis vector's length) do not make the system singular.
Model LevenbergMarquardt(const Model& m0, bool finite, const Points& pts,
                         const std::vector<int>& idx, const VectorXd& sqrt_w, int iterations) {
  Model base = m0;
  VectorXd x = Pack(base, finite);
  const Eigen::Index k = x.size();
  VectorXd r, r2;
  Residuals(Unpack(x, base), finite, pts, idx, sqrt_w, &r);
  double cost = r.squaredNorm();
  double lambda = 1e-3;
  Eigen::MatrixXd J(r.size(), k);
  for (int it = 0; it < iterations; ++it) {
    for (Eigen::Index j = 0; j < k; ++j) {
      VectorXd xj = x;
      const double h = 1e-7;
      xj[j] += h;
      Residuals(Unpack(xj, base), finite, pts, idx, sqrt_w, &r2);
      J.col(j) = (r2 - r) / h;
    }
    const Eigen::MatrixXd A = J.transpose() * J;
    const VectorXd g = J.transpose() * r;
    const double mu = 1e-9 * std::max(A.trace(), 1e-12);
    bool improved = false;
    for (int tries = 0; tries < 10 && !improved; ++tries) {
      Eigen::MatrixXd H = A;
      for (Eigen::Index j = 0; j < k; ++j) H(j, j) += lambda * (A(j, j) + mu) + mu;
      const VectorXd dx = H.ldlt().solve(-g);
      if (!dx.allFinite()) break;
      const VectorXd xn = x + dx;
      Residuals(Unpack(xn, base), finite, pts, idx, sqrt_w, &r2);
      const double c2 = r2.squaredNorm();
      if (c2 < cost) {
        const double gain = cost - c2;
        x = xn;
        r = r2;
        cost = c2;
        lambda = std::max(lambda / 3, 1e-9);
        improved = true;
        if (gain < 1e-12 * cost + 1e-20) it = iterations;  // converged
      } else {
        lambda *= 4;
      }
    }
    if (!improved) break;
    // Re-base the box rotation so the increment stays small.
    if (base.type == Type::kBox) {
      base = Unpack(x, base);
      x = Pack(base, finite);
    }
  }
  Model m = Unpack(x, base);
  if (m.type == Type::kCylinder || m.type == Type::kSphere) m.r = std::abs(m.r);
  if (m.type == Type::kBox) m.half = m.half.cwiseAbs();
  return m;
}

// Rounds of: select inliers of the current model (gate shrinking to 1.5 thresholds), refine.
// With `finite`, the finite solid (caps and base included) with its extent.
Model Refine(Model m, bool finite, const Points& pts, const std::vector<int>& idx,
             const FitOptions& o) {
  const double cos_max = std::cos(o.max_normal_angle);
  // Cauchy weights 1 / (1 + (d / c)^2), fixed within a round (iteratively reweighted), so
  // points of a neighbouring part near the surface pull little.
  const double c = 0.5 * o.distance_threshold;
  const double cos_incidence = std::cos(o.max_incidence_angle);
  for (int round = 0; round < o.refine_rounds; ++round) {
    const double gate = o.distance_threshold * std::max(1.0, 3.0 - round);
    std::vector<int> sel = Select(m, finite, pts, idx, gate, cos_max);
    // Points seen at grazing incidence (at silhouettes) are the noisiest and, with mixed-depth
    // pixels, biased away from the sensor: least squares leaves them out.
    sel.erase(std::remove_if(sel.begin(), sel.end(),
                             [&](int i) {
                               const double len = pts.p[i].norm();
                               return len > 0 &&
                                      std::abs(pts.n[i].dot(pts.p[i])) < cos_incidence * len;
                             }),
              sel.end());
    if (sel.size() < static_cast<size_t>(Dof(m.type)) + 5) break;
    VectorXd sqrt_w(static_cast<Eigen::Index>(sel.size()));
    Vector3d nm;
    for (size_t k = 0; k < sel.size(); ++k) {
      const double d = Distance(m, finite, pts.p[sel[k]], &nm) / c;
      sqrt_w[static_cast<Eigen::Index>(k)] = 1.0 / std::sqrt(1.0 + d * d);
    }
    m = LevenbergMarquardt(m, finite, pts, sel, sqrt_w, o.lm_iterations);
  }
  return m;
}

// ---- Hypothesis generators -----------------------------------------------------------------

struct Seed {
  Model model;
  std::string source;
  // A finite primitive determined by the support and the points already (lying_end_cone): it is
  // scored as it is, not refined.
  bool fixed = false;
};

Vector3d Mean(const std::vector<Vector3d>& v, const std::vector<int>& idx) {
  Vector3d s = Vector3d::Zero();
  for (int i : idx) s += v[i];
  return idx.empty() ? s : Vector3d(s / static_cast<double>(idx.size()));
}

// Counts the points within the threshold of the infinite surface whose normal agrees with it up
// to sign (the RANSAC score).
int CountInliers(const Model& m, const Points& pts, const std::vector<int>& idx, double thr,
                 double cos_max) {
  int count = 0;
  Vector3d nm;
  for (int i : idx) {
    const double d = Distance(m, false, pts.p[i], &nm);
    if (std::abs(d) < thr && std::abs(pts.n[i].dot(nm)) >= cos_max) ++count;
  }
  return count;
}

bool InRange(double v, double lo, double hi) { return std::isfinite(v) && v >= lo && v <= hi; }

// Sphere from two points and their normals: the centre is where the normal lines meet.
std::optional<Model> SphereFrom2(const Vector3d& p1, const Vector3d& n1, const Vector3d& p2,
                                 const Vector3d& n2) {
  const Vector3d w = p1 - p2;
  const double b = n1.dot(n2), d = n1.dot(w), e = n2.dot(w);
  const double den = 1 - b * b;
  if (den < 1e-4) return std::nullopt;
  const double s = (b * e - d) / den, t = (e - b * d) / den;
  Model m;
  m.type = Type::kSphere;
  m.c = 0.5 * ((p1 + s * n1) + (p2 + t * n2));
  m.r = 0.5 * ((p1 - m.c).norm() + (p2 - m.c).norm());
  return m;
}

// Algebraic sphere: |p|^2 = 2 c·p + k, r^2 = k + |c|^2, in coordinates centred on the mean.
std::optional<Model> SphereAlgebraic(const Points& pts, const std::vector<int>& idx) {
  const Vector3d mean = Mean(pts.p, idx);
  Eigen::Matrix4d A = Eigen::Matrix4d::Zero();
  Eigen::Vector4d b = Eigen::Vector4d::Zero();
  for (int i : idx) {
    const Vector3d q = pts.p[i] - mean;
    const Eigen::Vector4d row(2 * q.x(), 2 * q.y(), 2 * q.z(), 1);
    A += row * row.transpose();
    b += row * q.squaredNorm();
  }
  const Eigen::Vector4d x = A.ldlt().solve(b);
  const double r2 = x[3] + x.head<3>().squaredNorm();
  if (!x.allFinite() || r2 <= 0) return std::nullopt;
  Model m;
  m.type = Type::kSphere;
  m.c = mean + x.head<3>();
  m.r = std::sqrt(r2);
  return m;
}

// Circle through 2-D points (Kasa): |q|^2 = 2 c·q + k.
bool Circle2(const std::vector<Eigen::Vector2d>& q, Eigen::Vector2d* c, double* r) {
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Vector3d b = Vector3d::Zero();
  for (const auto& v : q) {
    const Vector3d row(2 * v.x(), 2 * v.y(), 1);
    A += row * row.transpose();
    b += row * v.squaredNorm();
  }
  const Vector3d x = A.ldlt().solve(b);
  const double r2 = x[2] + x.head<2>().squaredNorm();
  if (!x.allFinite() || r2 <= 0) return false;
  *c = x.head<2>();
  *r = std::sqrt(r2);
  return true;
}

// Cylinder from two points and normals: the axis is perpendicular to both normals; in the plane
// across the axis the two normal lines meet at the centre.
std::optional<Model> CylinderFrom2(const Vector3d& p1, const Vector3d& n1, const Vector3d& p2,
                                   const Vector3d& n2) {
  Vector3d a = n1.cross(n2);
  if (a.norm() < 0.1) return std::nullopt;
  a.normalize();
  const Matrix3d F = FrameFromZ(a);
  const Eigen::Vector2d q1(F.col(0).dot(p1), F.col(1).dot(p1)),
      q2(F.col(0).dot(p2), F.col(1).dot(p2));
  const Eigen::Vector2d m1(F.col(0).dot(n1), F.col(1).dot(n1)),
      m2(F.col(0).dot(n2), F.col(1).dot(n2));
  Eigen::Matrix2d M;
  M << m1, -m2;
  if (std::abs(M.determinant()) < 1e-3) return std::nullopt;
  const Eigen::Vector2d st = M.inverse() * (q2 - q1);
  const Eigen::Vector2d c = 0.5 * ((q1 + st[0] * m1) + (q2 + st[1] * m2));
  Model m;
  m.type = Type::kCylinder;
  m.a = a;
  m.c = F.col(0) * c.x() + F.col(1) * c.y() + a * a.dot(p1);
  m.r = 0.5 * ((q1 - c).norm() + (q2 - c).norm());
  return m;
}

// Cylinder with the axis direction a: a circle (Kasa) through the points projected across it.
std::optional<Model> CylinderAlongAxis(const Vector3d& a, const Points& pts,
                                       const std::vector<int>& idx) {
  if (idx.size() < 10) return std::nullopt;
  const Matrix3d F = FrameFromZ(a);
  const Vector3d mean = Mean(pts.p, idx);
  std::vector<Eigen::Vector2d> q;
  q.reserve(idx.size());
  for (int i : idx) {
    const Vector3d v = pts.p[i] - mean;
    q.emplace_back(F.col(0).dot(v), F.col(1).dot(v));
  }
  Eigen::Vector2d c;
  double r = 0;
  if (!Circle2(q, &c, &r)) return std::nullopt;
  Model m;
  m.type = Type::kCylinder;
  m.a = a;
  m.c = mean + F.col(0) * c.x() + F.col(1) * c.y();
  m.r = r;
  return m;
}

// Cylinder from all points: the axis is the direction least along the normals (smallest
// eigenvector of sum n n^T), then a circle through the points projected across it.
std::optional<Model> CylinderClosedForm(const Points& pts, const std::vector<int>& idx) {
  Matrix3d M = Matrix3d::Zero();
  for (int i : idx) M += pts.n[i] * pts.n[i].transpose();
  const Eigen::SelfAdjointEigenSolver<Matrix3d> eig(M);
  return CylinderAlongAxis(eig.eigenvectors().col(0), pts, idx);
}

// Completes a cone from its apex and unsigned axis: the axis is turned toward the points, the
// half-angle is the mean angle between the axis and the apex-to-point directions.
std::optional<Model> ConeFromApexAxis(const Vector3d& apex, Vector3d a, const Points& pts,
                                      const std::vector<int>& idx) {
  if (!apex.allFinite() || !a.allFinite()) return std::nullopt;
  if ((Mean(pts.p, idx) - apex).dot(a) < 0) a = -a;
  double sum = 0;
  for (int i : idx) {
    const Vector3d v = pts.p[i] - apex;
    const double len = v.norm();
    if (len <= 0) return std::nullopt;
    sum += std::acos(std::clamp(v.dot(a) / len, -1.0, 1.0));
  }
  Model m;
  m.type = Type::kCone;
  m.c = apex;
  m.a = a;
  m.theta = sum / static_cast<double>(idx.size());
  return m;
}

// Cone from three points and normals: the apex lies on the three tangent planes
// n_i·(x - p_i) = 0; the normals make a constant angle with the axis, so the axis is
// perpendicular to n1 - n2 and n1 - n3.
std::optional<Model> ConeFrom3(const Points& pts, int i, int j, int k) {
  Matrix3d N;
  N.row(0) = pts.n[i].transpose();
  N.row(1) = pts.n[j].transpose();
  N.row(2) = pts.n[k].transpose();
  if (std::abs(N.determinant()) < 1e-3) return std::nullopt;
  const Vector3d b(pts.n[i].dot(pts.p[i]), pts.n[j].dot(pts.p[j]), pts.n[k].dot(pts.p[k]));
  const Vector3d apex = N.partialPivLu().solve(b);
  const Vector3d a = (pts.n[i] - pts.n[j]).cross(pts.n[i] - pts.n[k]);
  if (a.norm() < 1e-3) return std::nullopt;
  return ConeFromApexAxis(apex, a.normalized(), pts, {i, j, k});
}

// Cone from all points: the normals lie on a plane n·a = const (a = smallest eigenvector of
// their covariance); the apex is the least-squares point on every tangent plane.
std::optional<Model> ConeClosedForm(const Points& pts, const std::vector<int>& idx) {
  const Vector3d mn = Mean(pts.n, idx);
  Matrix3d C = Matrix3d::Zero(), M = Matrix3d::Zero();
  Vector3d b = Vector3d::Zero();
  for (int i : idx) {
    const Vector3d d = pts.n[i] - mn;
    C += d * d.transpose();
    const Matrix3d nn = pts.n[i] * pts.n[i].transpose();
    M += nn;
    b += nn * pts.p[i];
  }
  const Eigen::SelfAdjointEigenSolver<Matrix3d> eig(C);
  const Vector3d apex = M.ldlt().solve(b);
  return ConeFromApexAxis(apex, eig.eigenvectors().col(0), pts, idx);
}

// The points of idx whose normal is at least `min_angle` from the direction a, up to sign.
std::vector<int> OffAxisNormals(const Points& pts, const std::vector<int>& idx, const Vector3d& a,
                                double min_angle) {
  const double c = std::cos(min_angle);
  std::vector<int> out;
  for (int i : idx)
    if (std::abs(pts.n[i].dot(a)) < c) out.push_back(i);
  return out;
}

// Of the cones make(theta, side) for the half-angles `degrees` and both sides, the one that is,
// after `iterations` of least squares on the infinite surface (unweighted; 0: none), nearest to
// the points idx (sum of squared distances truncated at the threshold).
template <class Make>
std::optional<Model> BestConeOfGrid(const Make& make, const std::vector<double>& degrees,
                                    int iterations, const Points& pts, const std::vector<int>& idx,
                                    const FitOptions& o) {
  const VectorXd ones = VectorXd::Ones(static_cast<Eigen::Index>(idx.size()));
  const double thr2 = o.distance_threshold * o.distance_threshold;
  std::optional<Model> best;
  double best_cost = kInf;
  for (double deg : degrees) {
    for (double side : {1.0, -1.0}) {
      Model m = make(deg * M_PI / 180, side);
      if (iterations > 0) m = LevenbergMarquardt(m, false, pts, idx, ones, iterations);
      double cost = 0;
      Vector3d nm;
      for (int i : idx) cost += std::min(std::pow(Distance(m, false, pts.p[i], &nm), 2), thr2);
      if (cost < best_cost && std::isfinite(m.theta) && m.c.allFinite()) {
        best_cost = cost;
        best = m;
      }
    }
  }
  return best;
}

// The flat end of an object seen from it: the points whose normals are within 15 degrees of the
// most common one (`end`; `normal`, their mean, faces the sensor), a disc whose centre and radius
// come from their centroid and second moment (a full disc: mean rho^2 = R^2 / 2); `side`: the
// points whose normals are more than 30 degrees from it.
struct FlatEnd {
  std::vector<int> end, side;
  Vector3d normal = Vector3d::UnitZ(), centre = Vector3d::Zero();
  double radius = 0;
};

FlatEnd FindFlatEnd(const Points& pts, const std::vector<int>& idx) {
  const double cos15 = std::cos(15.0 * M_PI / 180.0);
  const size_t stride = std::max<size_t>(1, idx.size() / 60);
  int most = -1;
  FlatEnd f;
  Vector3d n = Vector3d::UnitZ();
  for (size_t s = 0; s < idx.size(); s += stride) {
    int count = 0;
    for (int i : idx) count += pts.n[i].dot(pts.n[idx[s]]) >= cos15;
    if (count > most) {
      most = count;
      n = pts.n[idx[s]];
    }
  }
  Vector3d sum = Vector3d::Zero();
  for (int i : idx) {
    if (pts.n[i].dot(n) >= cos15) {
      f.end.push_back(i);
      sum += pts.n[i];
    } else if (pts.n[i].dot(n) < std::cos(30.0 * M_PI / 180.0)) {
      f.side.push_back(i);
    }
  }
  if (f.end.empty()) return f;
  f.normal = sum.normalized();  // outward: the cloud's normals face the sensor
  f.centre = Mean(pts.p, f.end);
  double rho2 = 0;
  for (int i : f.end) {
    const Vector3d v = pts.p[i] - f.centre;
    rho2 += (v - v.dot(f.normal) * f.normal).squaredNorm();
  }
  f.radius = std::sqrt(2 * rho2 / static_cast<double>(f.end.size()));
  return f;
}

// A cone seen from its base: the flat end is its base; the apex lies behind it at a distance
// BestConeOfGrid finds from the side's points. The normals of a flat end say nothing about the
// cone behind it, so the other generators miss it.
std::optional<Model> ConeBehindEnd(const Points& pts, const std::vector<int>& idx,
                                   const FitOptions& o) {
  const FlatEnd f = FindFlatEnd(pts, idx);
  if (f.end.size() < 20 || f.side.size() < 20) return std::nullopt;
  // The base is known, so the half-angle is searched alone (every 2 degrees up to 40), with no
  // least squares: on the few side points it drifted to a cylinder.
  std::vector<double> degrees;
  for (double d = 4; d <= 40; d += 2) degrees.push_back(d);
  auto make = [&](double theta, double) {  // the apex is behind the end, away from the sensor
    Model m;
    m.type = Type::kCone;
    m.theta = theta;
    m.a = f.normal;
    m.c = f.centre - (f.radius / std::tan(theta)) * f.normal;
    return m;
  };
  return BestConeOfGrid(make, degrees, 0, pts, f.side, o);
}

// A cone lying on the support seen from its base. Seen less than its half-angle off its axis, its
// side is hidden and the cloud is the base alone, a flat disc, which a thin box explains as well
// (better, with a box thinner than the noise: the points behind its front face count on its back
// face). But a cone lying on its side touches the table along a generator, so its axis is tilted
// by its half-angle from the table: the base's outward normal n is theta above the horizontal,
// and its rim touches the table at its lowest point. A flat end tilted so, whose rim reaches the
// table, is that cone's base, and the support gives what the points do not: theta = asin(n . up),
// the base's centre R cos(theta) above the table (the table band cuts the rim's lowest part, so
// the end's centroid sits high), the apex behind the base at R / tan(theta). R from the points'
// second moment along the base's level direction (a full disc: mean x^2 = R^2 / 4), which the cut
// at the bottom barely changes. The cone is finite and complete; least squares would only widen
// its rim to the silhouette's noise.
std::optional<Model> ConeLyingBehindEnd(const Points& pts, const std::vector<int>& idx,
                                        const Eigen::Vector4d& plane, const FitOptions& o) {
  const FlatEnd f = FindFlatEnd(pts, idx);
  if (f.end.size() < 20) return std::nullopt;
  const Vector3d up = plane.head<3>();
  const double theta = std::asin(std::clamp(f.normal.dot(up), -1.0, 1.0));
  if (!InRange(theta, o.min_cone_half_angle, o.max_cone_half_angle)) return std::nullopt;
  const double ct = std::cos(theta);
  const Vector3d level = up.cross(f.normal) / ct;  // in the base, horizontal
  double x2 = 0;
  for (int i : f.end) x2 += std::pow(level.dot(pts.p[i] - f.centre), 2);
  const double radius = 2 * std::sqrt(x2 / static_cast<double>(f.end.size()));
  const double rim_height = Height(plane, f.centre) - radius * ct;
  if (std::abs(rim_height) > o.support_snap_distance) return std::nullopt;
  const Vector3d down = (std::sin(theta) * f.normal - up) / ct;  // in the base, steepest descent
  const Vector3d base = f.centre + (rim_height / ct) * down;
  Model m;
  m.type = Type::kCone;
  m.theta = theta;
  m.a = f.normal;
  m.t1 = radius / std::tan(theta);
  m.c = base - m.t1 * f.normal;
  return m;
}

// Cones from a refined cylinder: its points within 3 thresholds (a cone's side departs from the
// best cylinder by up to half its length times the half-angle's tangent) whose normals agree,
// (1) by ConeClosedForm, (2) with the cylinder's axis and the apex on it that lies nearest to
// every tangent plane n·(x - p) = 0, (3) from a few half-angles along the cylinder (below).
std::vector<Model> ConesFromCylinder(const Model& cylinder, const Points& pts,
                                     const std::vector<int>& sample, const FitOptions& o) {
  const std::vector<int> near =
      Select(cylinder, false, pts, sample, 3 * o.distance_threshold, std::cos(o.max_normal_angle));
  std::vector<Model> out;
  if (near.size() < 10) return out;
  if (auto m = ConeClosedForm(pts, near)) out.push_back(*m);
  // apex = c + lambda a minimises sum (n·(c + lambda a - p))^2.
  double num = 0, den = 0;
  for (int i : near) {
    const double na = pts.n[i].dot(cylinder.a);
    num += na * pts.n[i].dot(cylinder.c - pts.p[i]);
    den += na * na;
  }
  if (den > 0) {
    if (auto m = ConeFromApexAxis(cylinder.c - (num / den) * cylinder.a, cylinder.a, pts, near))
      out.push_back(*m);
  }
  // (3) Cones along the cylinder with a few half-angles, either end the apex, meeting it at the
  // middle of its extent. A thin cone seen from one side is fitted almost as well by a cylinder
  // along its nearest generator; its apex and half-angle show only in the points near the apex,
  // whose normals (averaged over a neighbourhood that wraps around it) the generators above
  // depend on.
  if (cylinder.t1 > cylinder.t0) {
    const Vector3d mid = cylinder.c + 0.5 * (cylinder.t0 + cylinder.t1) * cylinder.a;
    auto make = [&](double theta, double side) {
      Model m;
      m.type = Type::kCone;
      m.theta = theta;
      m.a = side * cylinder.a;
      m.c = mid - (cylinder.r / std::tan(theta)) * m.a;
      return m;
    };
    if (auto m = BestConeOfGrid(make, {5, 10, 17, 28}, 10, pts, near, o)) out.push_back(*m);
  }
  return out;
}

// Box axes: z is the support normal (a box resting on the table has a face on it) or, without a
// support, the most common normal direction; x and y from the 4-fold symmetric mean angle of the
// normals across z (side faces at right angles); sizes from the points' extents, the bottom on
// the support.
std::optional<Model> BoxFromNormals(const Points& pts, const std::vector<int>& idx,
                                    const std::optional<Eigen::Vector4d>& plane) {
  if (idx.size() < 4) return std::nullopt;
  Vector3d z;
  if (plane) {
    z = plane->head<3>();
  } else {
    const double cos15 = std::cos(15.0 * M_PI / 180.0);
    const size_t stride = std::max<size_t>(1, idx.size() / 60);
    int best = -1;
    for (size_t s = 0; s < idx.size(); s += stride) {
      const Vector3d& m = pts.n[idx[s]];
      int count = 0;
      for (int i : idx) count += std::abs(pts.n[i].dot(m)) >= cos15;
      if (count > best) {
        best = count;
        z = m;
      }
    }
    Vector3d sum = Vector3d::Zero();
    for (int i : idx) {
      const double d = pts.n[i].dot(z);
      if (std::abs(d) >= cos15) sum += d >= 0 ? pts.n[i] : Vector3d(-pts.n[i]);
    }
    z = sum.normalized();
  }
  Matrix3d F = FrameFromZ(z);
  std::complex<double> s4 = 0;
  for (int i : idx) {
    const double x = F.col(0).dot(pts.n[i]), y = F.col(1).dot(pts.n[i]);
    const double w2 = x * x + y * y;
    if (w2 < 0.25) continue;  // mostly along z: a top or bottom face
    s4 += w2 * std::pow(std::complex<double>(x, y) / std::sqrt(w2), 4);
  }
  double phi = 0;
  if (std::abs(s4) > 1e-9 * static_cast<double>(idx.size())) {
    phi = std::arg(s4) / 4;
  } else {  // no side face seen: the principal direction of the points across z
    const Vector3d mean = Mean(pts.p, idx);
    Eigen::Matrix2d C = Eigen::Matrix2d::Zero();
    for (int i : idx) {
      const Eigen::Vector2d q(F.col(0).dot(pts.p[i] - mean), F.col(1).dot(pts.p[i] - mean));
      C += q * q.transpose();
    }
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(C);
    phi = std::atan2(eig.eigenvectors()(1, 1), eig.eigenvectors()(0, 1));
  }
  Matrix3d R;
  R.col(0) = std::cos(phi) * F.col(0) + std::sin(phi) * F.col(1);
  R.col(2) = z;
  R.col(1) = z.cross(R.col(0));
  Vector3d lo = Vector3d::Constant(kInf), hi = -lo;
  for (int i : idx) {
    const Vector3d q = R.transpose() * pts.p[i];
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  if (plane) lo.z() = -(*plane)[3];  // z·p + d = 0 on the plane
  Model m;
  m.type = Type::kBox;
  m.R = R;
  m.c = R * (0.5 * (lo + hi));
  m.half = (0.5 * (hi - lo)).cwiseMax(1e-3);
  return m;
}

// Best of `iterations` minimal-sample hypotheses by inlier count.
template <class Make>
std::optional<Model> Ransac(const Points& pts, const std::vector<int>& idx, int sample_size,
                            const FitOptions& o, std::mt19937* rng, Make make) {
  if (idx.size() < static_cast<size_t>(sample_size)) return std::nullopt;
  std::uniform_int_distribution<size_t> pick(0, idx.size() - 1);
  const double cos_max = std::cos(o.max_normal_angle);
  std::optional<Model> best;
  int best_count = -1;
  for (int it = 0; it < o.ransac_iterations; ++it) {
    int s[3] = {0, 0, 0};
    for (int k = 0; k < sample_size; ++k) s[k] = idx[pick(*rng)];
    if (s[0] == s[1] || (sample_size == 3 && (s[2] == s[0] || s[2] == s[1]))) continue;
    const std::optional<Model> m = make(s);
    if (!m) continue;
    const bool ok = m->type == Type::kCone
                        ? InRange(m->theta, o.min_cone_half_angle * 0.5, o.max_cone_half_angle)
                        : InRange(m->r, o.min_radius, o.max_radius);
    if (!ok || !m->c.allFinite()) continue;
    const int count = CountInliers(*m, pts, idx, o.distance_threshold, cos_max);
    if (count > best_count) {
      best_count = count;
      best = m;
    }
  }
  return best;
}

// PCL's sample-consensus models (their own fixed seed) on the sample.
std::optional<Model> PclSeed(Type type, const pcl::PointCloud<pcl::PointXYZ>::Ptr& cloud,
                             const pcl::PointCloud<pcl::Normal>::Ptr& normals,
                             const FitOptions& o) {
  pcl::SACSegmentationFromNormals<pcl::PointXYZ, pcl::Normal> seg;
  seg.setOptimizeCoefficients(false);  // refined below on the true distance
  seg.setModelType(type == Type::kSphere     ? pcl::SACMODEL_SPHERE
                   : type == Type::kCylinder ? pcl::SACMODEL_CYLINDER
                                             : pcl::SACMODEL_CONE);
  seg.setMethodType(pcl::SAC_RANSAC);
  seg.setNormalDistanceWeight(o.pcl_normal_distance_weight);
  seg.setDistanceThreshold(o.distance_threshold);
  seg.setMaxIterations(o.pcl_iterations);
  seg.setRadiusLimits(o.min_radius, o.max_radius);
  if (type == Type::kCone) seg.setMinMaxOpeningAngle(o.min_cone_half_angle, o.max_cone_half_angle);
  seg.setInputCloud(cloud);
  seg.setInputNormals(normals);
  pcl::PointIndices inliers;
  pcl::ModelCoefficients coef;
  seg.segment(inliers, coef);
  const auto& v = coef.values;
  Model m;
  m.type = type;
  if (type == Type::kSphere && v.size() == 4) {
    m.c = Vector3d(v[0], v[1], v[2]);
    m.r = v[3];
  } else if (type == Type::kCylinder && v.size() == 7) {
    m.c = Vector3d(v[0], v[1], v[2]);
    m.a = Vector3d(v[3], v[4], v[5]).normalized();
    m.r = v[6];
  } else if (type == Type::kCone && v.size() == 7) {
    m.c = Vector3d(v[0], v[1], v[2]);
    m.a = Vector3d(v[3], v[4], v[5]).normalized();
    m.theta = v[6];
    // PCL's axis sign is arbitrary: turn it toward the inliers.
    Vector3d mean = Vector3d::Zero();
    for (int i : inliers.indices) mean += (*cloud)[i].getVector3fMap().cast<double>();
    if (!inliers.indices.empty() &&
        (mean / static_cast<double>(inliers.indices.size()) - m.c).dot(m.a) < 0) {
      m.a = -m.a;
    }
  } else {
    return std::nullopt;
  }
  if (!m.c.allFinite() || !m.a.allFinite()) return std::nullopt;
  return m;
}

// ---- Finite extent, validity, score --------------------------------------------------------

// Gives a refined infinite cylinder or cone its finite extent from the points near it (distance
// only, so points at the rims count). The axis of a cylinder is turned up when there is a support.
void Extent(Model* m, const Points& pts, const std::vector<int>& idx,
            const std::optional<Eigen::Vector4d>& plane, const FitOptions& o) {
  if (m->type != Type::kCylinder && m->type != Type::kCone) return;
  double lo = kInf, hi = -kInf;
  Vector3d nm;
  for (int i : idx) {
    if (std::abs(Distance(*m, false, pts.p[i], &nm)) >= o.distance_threshold) continue;
    const double t = (pts.p[i] - m->c).dot(m->a);
    lo = std::min(lo, t);
    hi = std::max(hi, t);
  }
  if (!(hi > lo)) {
    m->t0 = m->t1 = 0;
    return;
  }
  if (m->type == Type::kCone) {  // the apex end is the apex; the base is the farthest point
    m->t1 = hi;
    return;
  }
  m->t0 = lo;
  m->t1 = hi;
  if (plane && m->a.dot(plane->head<3>()) < 0) {
    m->a = -m->a;
    m->t0 = -hi;
    m->t1 = -lo;
  }
}

// A box face that no point holds in place (a hidden side) can drift in least squares while the
// points on the neighbouring faces stay explained: no face may lie beyond the points by more than
// the threshold.
void ClampBox(Model* m, const Points& pts, const std::vector<int>& idx, const FitOptions& o) {
  Vector3d lo = Vector3d::Constant(kInf), hi = -lo;
  for (int i : idx) {
    const Vector3d q = m->R.transpose() * (pts.p[i] - m->c);
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  const Vector3d blo = (-m->half).cwiseMax(lo - Vector3d::Constant(o.distance_threshold));
  const Vector3d bhi = m->half.cwiseMin(hi + Vector3d::Constant(o.distance_threshold));
  if (!((bhi - blo).array() > 0).all()) return;
  m->c += m->R * (0.5 * (blo + bhi));
  m->half = 0.5 * (bhi - blo);
}

// The winning box's hidden faces: one that holds fewer than min_inliers / 3 inliers (points
// within the threshold of it whose normal agrees) was placed by the farthest points, often
// mixed-depth pixels past a silhouette edge behind the box, with normals that fit no face. It is
// moved in to the extent of the points near the box with normals along its axes (see below):
// the far edges of the visible faces bound it. The face on the support (facing down within
// support_snap_angle, within support_snap_distance of it) stays. (After model selection, which
// compares the hypotheses as ClampBox left them.)
void BoundHiddenFaces(Model* m, const Points& pts, const std::vector<int>& idx,
                      const std::optional<Eigen::Vector4d>& plane, const FitOptions& o) {
  const std::vector<int> inliers =
      Select(*m, true, pts, idx, o.distance_threshold, std::cos(o.max_normal_angle));
  const int held = std::max(1, o.min_inliers / 3);
  if (static_cast<int>(inliers.size()) < held) return;
  int support[3][2] = {{0, 0}, {0, 0}, {0, 0}};  // inliers on the - and + face of each axis
  Vector3d nm;
  for (int i : inliers) {
    Distance(*m, true, pts.p[i], &nm);
    const Vector3d nl = m->R.transpose() * nm;
    int k = 0;
    nl.cwiseAbs().maxCoeff(&k);
    ++support[k][nl[k] > 0 ? 1 : 0];
  }
  // The extent: points near the box whose normal is along one of its axes (an inlier of some
  // face, or near an edge, where the normal's neighbourhood spans two faces and it agrees with
  // the other one).
  const double cos_max = std::cos(o.max_normal_angle);
  std::vector<double> coord[3];
  for (int i : idx) {
    if (std::abs(Distance(*m, true, pts.p[i], &nm)) >= o.distance_threshold) continue;
    if ((m->R.transpose() * pts.n[i]).cwiseAbs().maxCoeff() < cos_max) continue;
    const Vector3d q = m->R.transpose() * (pts.p[i] - m->c);
    for (int k = 0; k < 3; ++k) coord[k].push_back(q[k]);
  }
  // Their extent along each axis, without the outermost 1% on each side (noise and
  // mixed-depth pixels along the edges).
  Vector3d lo, hi;
  const size_t cut = coord[0].size() / 100;
  for (int k = 0; k < 3; ++k) {
    std::sort(coord[k].begin(), coord[k].end());
    lo[k] = coord[k][cut];
    hi[k] = coord[k][coord[k].size() - 1 - cut];
  }
  Vector3d blo = -m->half, bhi = m->half;
  const double cos_snap = std::cos(o.support_snap_angle);
  for (int k = 0; k < 3; ++k) {
    if (!(hi[k] > lo[k])) return;
    // The face on the support (facing down, on the plane) stays where Snap put it.
    auto on_support = [&](double side) {
      if (!plane) return false;
      const Vector3d n = plane->head<3>(), face = m->c + side * m->half[k] * m->R.col(k);
      return side * m->R.col(k).dot(n) <= -cos_snap &&
             std::abs(n.dot(face) + (*plane)[3]) <= o.support_snap_distance;
    };
    if (support[k][0] < held && !on_support(-1)) blo[k] = std::max(blo[k], lo[k]);
    if (support[k][1] < held && !on_support(1)) bhi[k] = std::min(bhi[k], hi[k]);
  }
  if (!((bhi - blo).array() > 0).all()) return;
  m->c += m->R * (0.5 * (blo + bhi));
  m->half = 0.5 * (bhi - blo);
}

// A part's face that no point holds (a box's side or a cylinder's end with fewer than
// min_inliers / 3 inliers) and that faces the body within 2.5 thresholds is moved out to the
// body's surface: the part's points next to the body were explained by it (within 1.5
// thresholds), so the part is fitted without them, and it is attached there (unattached, a mug's
// handle comes out 7-10 mm short of the body, 25% of its length).
void ReachBody(Model* m, const Model& body, const Points& pts, const std::vector<int>& idx,
               const FitOptions& o) {
  if (m->type != Type::kBox && m->type != Type::kCylinder) return;
  const std::vector<int> inliers =
      Select(*m, true, pts, idx, o.distance_threshold, std::cos(o.max_normal_angle));
  const int held = std::max(1, o.min_inliers / 3);
  const double reach = 2.5 * o.distance_threshold;
  // Faces: outward normal, centre, inliers; a cylinder's two ends, a box's six sides.
  struct Face {
    Vector3d f, q;
    int count = 0;
  };
  std::vector<Face> faces;
  if (m->type == Type::kCylinder) {
    faces.push_back({-m->a, m->c + m->t0 * m->a});
    faces.push_back({m->a, m->c + m->t1 * m->a});
  } else {
    for (int k = 0; k < 3; ++k)
      for (double side : {-1.0, 1.0})
        faces.push_back({side * m->R.col(k), m->c + side * m->half[k] * m->R.col(k)});
  }
  Vector3d nm;
  for (int i : inliers) {
    Distance(*m, true, pts.p[i], &nm);
    for (Face& face : faces) face.count += nm.dot(face.f) > 0.99;
  }
  for (size_t j = 0; j < faces.size(); ++j) {
    const Face& face = faces[j];
    if (face.count >= held) continue;
    Vector3d nb;
    const double d = Distance(body, true, face.q, &nb);
    const double facing = -nb.dot(face.f);
    if (!(d > 0 && d <= reach && facing > 0.5)) continue;
    const double step = std::min(d / facing, reach);
    if (m->type == Type::kCylinder) {
      if (j == 0)
        m->t0 -= step;
      else
        m->t1 += step;
    } else {
      m->half[static_cast<int>(j / 2)] += 0.5 * step;
      m->c += 0.5 * step * face.f;
    }
  }
}

// A cylinder part's ends are moved out along its axis over the object's points that lie on its
// side (within the threshold, normals agreeing) and outside the body by more than half a
// threshold beyond their distance to the part, as far as they run on without a gap wider than
// leftover_cluster_tolerance. The part was fitted to the points no primitive explained, but the
// body explains everything within 1.5 thresholds of it: a flask's neck (r 18 mm) rises out of a
// cone whose apex lies inside it, so the neck's lower part is the body's and the neck, unextended,
// comes out 10-45% short. Where the neck meets the body, the points lie on the body (inside it or
// near it under noise, which the half-threshold margin leaves out) and the run stops.
void ExtendOverBody(Model* m, const Model& body, const Points& pts, const std::vector<int>& idx,
                    const FitOptions& o) {
  if (m->type != Type::kCylinder) return;
  const double sign = NormalSign(*m, false, pts, idx, o.distance_threshold);
  const double cos_max = std::cos(o.max_normal_angle);
  std::vector<double> below, above;  // axial coordinates beyond each end
  Vector3d nm, nb;
  for (int i : idx) {
    const double d = Distance(*m, false, pts.p[i], &nm);
    if (std::abs(d) >= o.distance_threshold || sign * pts.n[i].dot(nm) < cos_max) continue;
    if (Distance(body, true, pts.p[i], &nb) <= std::abs(d) + 0.5 * o.distance_threshold) continue;
    const double t = (pts.p[i] - m->c).dot(m->a);
    if (t < m->t0) below.push_back(t);
    if (t > m->t1) above.push_back(t);
  }
  std::sort(below.begin(), below.end(), std::greater<double>());
  std::sort(above.begin(), above.end());
  for (double t : below) {
    if (m->t0 - t > o.leftover_cluster_tolerance) break;
    m->t0 = t;
  }
  for (double t : above) {
    if (t - m->t1 > o.leftover_cluster_tolerance) break;
    m->t1 = t;
  }
}

// The same along a cylinder's or cone's axis: its ends may not lie beyond the points near its
// side by more than the threshold (a hidden end is unconstrained in least squares).
void ClampAxial(Model* m, const Points& pts, const std::vector<int>& idx, const FitOptions& o) {
  double lo = kInf, hi = -kInf;
  Vector3d nm;
  for (int i : idx) {
    if (std::abs(Distance(*m, false, pts.p[i], &nm)) >= o.distance_threshold) continue;
    const double t = (pts.p[i] - m->c).dot(m->a);
    lo = std::min(lo, t);
    hi = std::max(hi, t);
  }
  if (!(hi > lo)) return;
  if (m->type == Type::kCylinder) m->t0 = std::max(m->t0, lo - o.distance_threshold);
  m->t1 = std::min(m->t1, hi + o.distance_threshold);
}

// Stands an upright cylinder, an apex-up cone or a box with a face down on the support when its
// bottom is near it: the bottom moves to the plane, the top stays.
void Snap(Model* m, const std::optional<Eigen::Vector4d>& plane, const FitOptions& o) {
  if (!plane || m->type == Type::kSphere) return;
  const double cos_snap = std::cos(o.support_snap_angle);
  const Vector3d n = plane->head<3>();
  const double d = (*plane)[3];
  if (m->type == Type::kBox) {
    int k = 0;
    (m->R.transpose() * n).cwiseAbs().maxCoeff(&k);
    const double nu = m->R.col(k).dot(n);
    if (std::abs(nu) < cos_snap) return;
    const Vector3d up = nu >= 0 ? Vector3d(m->R.col(k)) : Vector3d(-m->R.col(k));
    const Vector3d top = m->c + m->half[k] * up;
    const double top_h = n.dot(top) + d;
    const double bottom_h = top_h - 2 * m->half[k] * std::abs(nu);
    if (std::abs(bottom_h) > o.support_snap_distance || top_h <= 0) return;
    m->half[k] = top_h / (2 * std::abs(nu));
    m->c = top - m->half[k] * up;
    return;
  }
  if (m->type == Type::kCylinder) {
    if (m->a.dot(n) < 0) {
      m->a = -m->a;
      std::swap(m->t0, m->t1);
      m->t0 = -m->t0;
      m->t1 = -m->t1;
    }
    const double na = m->a.dot(n);
    if (na < cos_snap) return;
    const double bottom_h = n.dot(m->c + m->t0 * m->a) + d;
    if (std::abs(bottom_h) <= o.support_snap_distance) m->t0 = -(n.dot(m->c) + d) / na;
    return;
  }
  const double na = m->a.dot(n);  // cone: apex up means the axis (apex to base) points down
  if (na > -cos_snap) return;
  const double base_h = n.dot(m->c + m->t1 * m->a) + d;
  if (std::abs(base_h) <= o.support_snap_distance) m->t1 = -(n.dot(m->c) + d) / na;
}

// Empty when the finite primitive is acceptable, else why not.
// `span`: the diagonal of the points' bounding box. A sphere or cylinder whose radius exceeds it
// is a curved stand-in for a flat patch.
std::string Invalid(const Model& m, const Vector3d& centroid, double span, const FitOptions& o) {
  std::ostringstream why;
  const auto radius_bad = [&](double r) {
    return !InRange(r, o.min_radius, std::min(o.max_radius, span));
  };
  switch (m.type) {
    case Type::kSphere:
      if (radius_bad(m.r)) why << "radius " << m.r << " m out of bounds";
      break;
    case Type::kCylinder:
      if (radius_bad(m.r))
        why << "radius " << m.r << " m out of bounds";
      else if (!InRange(m.t1 - m.t0, 1e-3, o.max_extent))
        why << "height " << m.t1 - m.t0 << " m out of bounds";
      break;
    case Type::kCone: {
      const double r = m.t1 * std::tan(m.theta);
      if (!InRange(m.theta, o.min_cone_half_angle, o.max_cone_half_angle))
        why << "half-angle " << m.theta * 180 / M_PI << " deg out of bounds";
      else if (radius_bad(r))
        why << "base radius " << r << " m out of bounds";
      else if (!InRange(m.t1, 1e-3, o.max_extent))
        why << "height " << m.t1 << " m out of bounds";
      break;
    }
    case Type::kBox:
      if (!InRange(2 * m.half.maxCoeff(), 0, o.max_extent) || !(m.half.minCoeff() > 0))
        why << "sizes " << 2 * m.half.transpose() << " m out of bounds";
      break;
  }
  // The solid's centre lies within the points' span of their centroid (a half view puts it at
  // most a radius behind the visible surface); a large sphere or cone touching a small patch
  // does not.
  Vector3d centre = m.c;
  if (m.type == Type::kCylinder) centre = m.c + 0.5 * (m.t0 + m.t1) * m.a;
  if (m.type == Type::kCone) centre = m.c + 0.5 * m.t1 * m.a;
  if (why.str().empty() && (!centre.allFinite() || (centre - centroid).norm() > 0.75 * span))
    why << "centre " << (centre - centroid).norm() << " m from the points' centroid (span " << span
        << " m)";
  return why.str();
}

// A cylinder whose inliers cover less of its circumference than this and bow less than the
// distance threshold is a flat patch.
constexpr double kFlatArc = 30 * M_PI / 180;

// The angle (rad) of the arc about a cylinder's axis that points `idx` cover: 2 pi less the
// widest gap between their directions from the axis.
double ArcCovered(const Model& m, const Points& pts, const std::vector<int>& idx) {
  if (idx.size() < 2) return 0;
  const Vector3d e1 = m.a.unitOrthogonal(), e2 = m.a.cross(e1);
  std::vector<double> angle;
  angle.reserve(idx.size());
  for (int i : idx) {
    const Vector3d d = pts.p[i] - m.c;
    angle.push_back(std::atan2(d.dot(e2), d.dot(e1)));
  }
  std::sort(angle.begin(), angle.end());
  double gap = angle.front() + 2 * M_PI - angle.back();
  for (size_t k = 1; k < angle.size(); ++k) gap = std::max(gap, angle[k] - angle[k - 1]);
  return 2 * M_PI - gap;
}

struct Scored {
  Model model;
  std::string source;
  std::string invalid;  // empty when valid
  // Why a box of an object resting on the support stands on no face of it (empty otherwise):
  // it then wins only by the points it explains (Best).
  std::string unsupported;
  double score = kInf;
  double rms = 0;
  std::vector<int> inliers;  // into the points scored
};

void Score(Scored* s, const Points& pts, const std::vector<int>& idx, const FitOptions& o) {
  const double thr = o.distance_threshold, cos_max = std::cos(o.max_normal_angle);
  const double sign = NormalSign(s->model, true, pts, idx, thr);
  // The model's normals averaged over each point's normal neighbourhood: what a normal estimated
  // from the points of this surface would be.
  std::vector<Vector3d> model_normal;
  if (!pts.neighbours.empty()) {
    model_normal.resize(pts.size());
    for (size_t i = 0; i < pts.size(); ++i) Distance(s->model, true, pts.p[i], &model_normal[i]);
  }
  double sum = 0, sum_in = 0;
  Vector3d nm;
  s->inliers.clear();
  for (int i : idx) {
    const double d = Distance(s->model, true, pts.p[i], &nm);
    if (!model_normal.empty()) {
      Vector3d mean = Vector3d::Zero();
      for (int j : pts.neighbours[i]) mean += model_normal[j];
      if (mean.norm() > 1e-9) nm = mean.normalized();
    }
    if (std::abs(d) < thr && sign * pts.n[i].dot(nm) >= cos_max) {
      s->inliers.push_back(i);
      sum += d * d;
      sum_in += d * d;
    } else {
      sum += thr * thr;
    }
  }
  const double n = static_cast<double>(idx.size());
  s->rms = s->inliers.empty() ? 0 : std::sqrt(sum_in / static_cast<double>(s->inliers.size()));
  s->score = n * std::log(sum / n) + o.parameter_penalty * Dof(s->model.type) * std::log(n);
}

// Why a box does not stand on a face on the support (none of its axes within support_snap_angle
// of the plane's normal), or empty when it does.
std::string NotStanding(const Model& m, const Eigen::Vector4d& plane, const FitOptions& o) {
  if (m.type != Type::kBox) return "";
  const double c = (m.R.transpose() * plane.head<3>()).cwiseAbs().maxCoeff();
  if (c >= std::cos(o.support_snap_angle)) return "";
  std::ostringstream why;
  why << "no face on the support (the nearest axis " << std::acos(std::min(c, 1.0)) * 180 / M_PI
      << " deg from its normal)";
  return why.str();
}

// Every hypothesis for the points `idx` (indices into pts), refined, given extent and scored.
// `resting`: the points are a whole object resting on the support (not a part of one), so a box
// that does not stand on a face is unsupported (Scored::unsupported).
std::vector<Scored> Hypotheses(const Points& pts, const std::vector<int>& idx,
                               const std::optional<Eigen::Vector4d>& plane, bool resting,
                               const FitOptions& o, std::mt19937* rng) {
  // The sample: an even stride over the points.
  std::vector<int> sample;
  const size_t stride = (idx.size() + static_cast<size_t>(o.max_sample_points) - 1) /
                        static_cast<size_t>(o.max_sample_points);
  for (size_t k = 0; k < idx.size(); k += std::max<size_t>(1, stride)) sample.push_back(idx[k]);

  const Vector3d centroid = Mean(pts.p, idx);
  Vector3d lo = Vector3d::Constant(kInf), hi = -lo;
  for (int i : idx) {
    lo = lo.cwiseMin(pts.p[i]);
    hi = hi.cwiseMax(pts.p[i]);
  }
  const double span = (hi - lo).norm();
  // Generators search radii up to the span only (a larger one is a flat patch, e.g. a top face).
  FitOptions og = o;
  og.max_radius = std::max(std::min(o.max_radius, span), 2 * o.min_radius);

  std::vector<Seed> seeds;
  auto add = [&](const std::optional<Model>& m, const char* source) {
    if (m) seeds.push_back({*m, source});
  };
  if (o.pcl_iterations > 0) {
    auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
    auto normals = std::make_shared<pcl::PointCloud<pcl::Normal>>();
    cloud->resize(sample.size());
    normals->resize(sample.size());
    for (size_t k = 0; k < sample.size(); ++k) {
      (*cloud)[k].getVector3fMap() = pts.p[sample[k]].cast<float>();
      (*normals)[k].getNormalVector3fMap() = pts.n[sample[k]].cast<float>();
    }
    for (Type t : {Type::kSphere, Type::kCylinder, Type::kCone})
      add(PclSeed(t, cloud, normals, og), "pcl");
  }
  add(Ransac(pts, sample, 2, og, rng,
             [&](const int* s) {
               return SphereFrom2(pts.p[s[0]], pts.n[s[0]], pts.p[s[1]], pts.n[s[1]]);
             }),
      "ransac");
  add(SphereAlgebraic(pts, sample), "closed_form");
  add(Ransac(pts, sample, 2, og, rng,
             [&](const int* s) {
               return CylinderFrom2(pts.p[s[0]], pts.n[s[0]], pts.p[s[1]], pts.n[s[1]]);
             }),
      "ransac");
  add(CylinderClosedForm(pts, sample), "closed_form");
  add(Ransac(pts, sample, 3, og, rng,
             [&](const int* s) { return ConeFrom3(pts, s[0], s[1], s[2]); }),
      "ransac");
  add(ConeClosedForm(pts, sample), "closed_form");
  add(BoxFromNormals(pts, sample, plane), "normals_box");
  // An object standing on the support: a cylinder along its normal, through the points whose
  // normals are across it (the side). The generators above miss it when a flat top (a mug seen
  // from above) or a part (its handle) holds many of the points.
  if (plane) {
    const Vector3d up = plane->head<3>();
    add(CylinderAlongAxis(up, pts, OffAxisNormals(pts, sample, up, 60 * M_PI / 180)),
        "support_axis");
  }

  add(ConeBehindEnd(pts, sample, o), "end_cone");
  if (plane) {
    if (auto m = ConeLyingBehindEnd(pts, sample, *plane, o))
      seeds.push_back({*m, "lying_end_cone", true});
  }

  auto refine_and_score = [&](const Seed& seed) {
    Scored s;
    s.source = seed.source;
    s.model = seed.model;
    if (!seed.fixed) {
      s.model = Refine(seed.model, false, pts, sample, o);
      Extent(&s.model, pts, idx, plane, o);
      if (s.model.type == Type::kCylinder || s.model.type == Type::kCone) {
        if (Invalid(s.model, centroid, span, o).empty())
          s.model = Refine(s.model, true, pts, sample, o);
      }
      if (s.model.type == Type::kBox) ClampBox(&s.model, pts, idx, o);
      if (s.model.type == Type::kCylinder || s.model.type == Type::kCone)
        ClampAxial(&s.model, pts, idx, o);
      Snap(&s.model, plane, o);
    }
    s.invalid = Invalid(s.model, centroid, span, o);
    if (s.invalid.empty()) Score(&s, pts, idx, o);
    if (s.invalid.empty()) {
      const double fraction =
          static_cast<double>(s.inliers.size()) / static_cast<double>(idx.size());
      if (static_cast<int>(s.inliers.size()) < o.min_inliers || fraction < o.min_inlier_fraction) {
        std::ostringstream why;
        why << s.inliers.size() << " inliers (" << fraction * 100 << "%) are too few";
        s.invalid = why.str();
      }
    }
    if (s.invalid.empty() && s.model.type == Type::kCylinder) {
      // A flat patch (a few scan rows on a large face) fits a cylinder of any large radius: its
      // points cover a narrow arc that bows less than the distance threshold.
      const double arc = ArcCovered(s.model, pts, s.inliers);
      const double bow = s.model.r * (1 - std::cos(arc / 2));
      if (arc < kFlatArc && bow < o.distance_threshold) {
        std::ostringstream why;
        why << "flat: its inliers cover " << arc * 180 / M_PI << " deg of its radius " << s.model.r
            << " m and bow " << bow * 1000 << " mm";
        s.invalid = why.str();
      }
    }
    if (!s.invalid.empty()) s.score = kInf;
    if (s.invalid.empty() && plane && resting) s.unsupported = NotStanding(s.model, *plane, o);
    return s;
  };
  // Each seed on its own (no random numbers), in the seeds' order.
  auto refined = [&](const std::vector<Seed>& list) {
    std::vector<Scored> s(list.size());
    model::ParallelFor(static_cast<int>(list.size()), o.threads,
                       [&](int k) { s[k] = refine_and_score(list[k]); });
    return s;
  };
  std::vector<Scored> out = refined(seeds);
  // A cone with a small half-angle is explained almost as well by a cylinder, and the cone
  // generators above, driven by the small variation of its normals, often miss it: the best
  // cylinder's points seed cones too.
  int best_cylinder = -1;
  for (size_t k = 0; k < out.size(); ++k) {
    if (out[k].model.type == Type::kCylinder && out[k].invalid.empty() &&
        (best_cylinder < 0 || out[k].score < out[static_cast<size_t>(best_cylinder)].score))
      best_cylinder = static_cast<int>(k);
  }
  if (best_cylinder >= 0) {
    const Model cylinder = out[static_cast<size_t>(best_cylinder)].model;
    std::vector<Seed> cones;
    for (const Model& m : ConesFromCylinder(cylinder, pts, sample, o))
      cones.push_back({m, "cylinder_cone"});
    for (Scored& s : refined(cones)) out.push_back(std::move(s));
  }
  return out;
}

// The lowest score among the valid hypotheses that pass `keep`; ties by fewer parameters, then
// order tried. -1 when none.
template <class Keep>
int LowestScore(const std::vector<Scored>& h, Keep keep) {
  int best = -1;
  for (size_t k = 0; k < h.size(); ++k) {
    if (!h[k].invalid.empty() || !keep(h[k])) continue;
    if (best < 0 || h[k].score < h[best].score ||
        (h[k].score == h[best].score && Dof(h[k].model.type) < Dof(h[best].model.type))) {
      best = static_cast<int>(k);
    }
  }
  return best;
}

// The winner: the lowest score, except that an unsupported box (a box of a resting object not
// standing on a face) loses to the best supported hypothesis unless it explains at least 5% more
// points. Its better residual alone is no evidence: a box thinner than the noise counts the
// points behind its front face on its back face, so a thin slab explains a flat disc (a cone's
// base) better than the disc itself; a box leaning on something explains its points, and the
// shapes that would replace it explain fewer.
int Best(const std::vector<Scored>& h) {
  constexpr double kUnsupportedMargin = 1.05;
  const int best = LowestScore(h, [](const Scored&) { return true; });
  if (best < 0 || h[best].unsupported.empty()) return best;
  const int supported = LowestScore(h, [](const Scored& s) { return s.unsupported.empty(); });
  if (supported >= 0 && static_cast<double>(h[best].inliers.size()) <
                            kUnsupportedMargin * static_cast<double>(h[supported].inliers.size()))
    return supported;
  return best;
}

// The model as a primitive in C (see FitResult for the axis conventions).
model::Primitive ToPrimitive(const Model& m, const std::optional<Eigen::Vector4d>& plane,
                             const std::string& name) {
  auto up = [&](Vector3d z) {
    if (plane) return z.dot(plane->head<3>()) >= 0 ? z : Vector3d(-z);
    int k = 0;
    z.cwiseAbs().maxCoeff(&k);
    return z[k] >= 0 ? z : Vector3d(-z);
  };
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  switch (m.type) {
    case Type::kSphere:
      X.translation() = m.c;
      return {name, model::Sphere(m.r), X, std::nullopt, std::nullopt};
    case Type::kCylinder:
      X.linear() = FrameFromZ(up(m.a));
      X.translation() = m.c + 0.5 * (m.t0 + m.t1) * m.a;
      return {name, model::Cylinder(m.r, m.t1 - m.t0), X, std::nullopt, std::nullopt};
    case Type::kCone:
      X.linear() = FrameFromZ(-m.a);
      X.translation() = m.c + 0.5 * m.t1 * m.a;
      return {name, model::Cone(m.t1 * std::tan(m.theta), m.t1), X, std::nullopt, std::nullopt};
    case Type::kBox:
      break;
  }
  // Box z: the axis nearest "up" (with a support; else the axis of the most common normal);
  // x, y: the other two, right-handed.
  int k = 2;
  if (plane) (m.R.transpose() * plane->head<3>()).cwiseAbs().maxCoeff(&k);
  const int i = (k + 1) % 3, j = (k + 2) % 3;
  X.linear().col(2) = up(m.R.col(k));
  X.linear().col(0) = m.R.col(i);
  X.linear().col(1) = X.linear().col(2).cross(X.linear().col(0));
  X.translation() = m.c;
  return {name, model::Box(2 * m.half[i], 2 * m.half[j], 2 * m.half[k]), X, std::nullopt,
          std::nullopt};
}

std::string Describe(const Scored& s) {
  std::ostringstream o;
  o.precision(4);
  o << Name(s.model.type) << " (" << s.source << ")";
  return o.str();
}

}  // namespace
}  // namespace internal

bool FitOptions::IsValid(std::string* error) const {
  using internal::Bad;
  std::string e;
  const auto pos = [](double v) { return std::isfinite(v) && v > 0; };
  if (!pos(distance_threshold))
    e = Bad("distance_threshold", distance_threshold, "finite and > 0");
  else if (!(max_normal_angle > 0 && max_normal_angle <= M_PI / 2))
    e = Bad("max_normal_angle", max_normal_angle, "in (0, pi/2] rad");
  else if (max_sample_points < 10)
    e = Bad("max_sample_points", max_sample_points, ">= 10");
  else if (ransac_iterations < 1)
    e = Bad("ransac_iterations", ransac_iterations, ">= 1");
  else if (pcl_iterations < 0)
    e = Bad("pcl_iterations", pcl_iterations, ">= 0");
  else if (!(pcl_normal_distance_weight >= 0 && pcl_normal_distance_weight <= 1))
    e = Bad("pcl_normal_distance_weight", pcl_normal_distance_weight, "in [0, 1]");
  else if (!(std::isfinite(normal_radius) && normal_radius >= 0))
    e = Bad("normal_radius", normal_radius, "finite and >= 0");
  else if (normal_k < 0)
    e = Bad("normal_k", normal_k, ">= 0");
  else if (!(max_incidence_angle > 0 && max_incidence_angle <= M_PI / 2))
    e = Bad("max_incidence_angle", max_incidence_angle, "in (0, pi/2] rad");
  else if (lm_iterations < 1)
    e = Bad("lm_iterations", lm_iterations, ">= 1");
  else if (refine_rounds < 1)
    e = Bad("refine_rounds", refine_rounds, ">= 1");
  else if (!pos(min_radius))
    e = Bad("min_radius", min_radius, "finite and > 0");
  else if (!pos(max_radius) || max_radius <= min_radius)
    e = Bad("max_radius", max_radius, "finite and > min_radius");
  else if (!pos(max_extent))
    e = Bad("max_extent", max_extent, "finite and > 0");
  else if (!pos(min_cone_half_angle))
    e = Bad("min_cone_half_angle", min_cone_half_angle, "finite and > 0");
  else if (!(max_cone_half_angle > min_cone_half_angle && max_cone_half_angle < M_PI / 2))
    e = Bad("max_cone_half_angle", max_cone_half_angle, "in (min_cone_half_angle, pi/2)");
  else if (min_inliers < 1)
    e = Bad("min_inliers", min_inliers, ">= 1");
  else if (!(min_inlier_fraction > 0 && min_inlier_fraction <= 1))
    e = Bad("min_inlier_fraction", min_inlier_fraction, "in (0, 1]");
  else if (!(parameter_penalty >= 0 && std::isfinite(parameter_penalty)))
    e = Bad("parameter_penalty", parameter_penalty, "finite and >= 0");
  else if (!(leftover_fraction > 0 && leftover_fraction <= 1))
    e = Bad("leftover_fraction", leftover_fraction, "in (0, 1]");
  else if (leftover_min_points < 1)
    e = Bad("leftover_min_points", leftover_min_points, ">= 1");
  else if (!pos(leftover_cluster_tolerance))
    e = Bad("leftover_cluster_tolerance", leftover_cluster_tolerance, "finite and > 0");
  else if (max_primitives < 1)
    e = Bad("max_primitives", max_primitives, ">= 1");
  else if (!(support_snap_angle >= 0 && support_snap_angle <= M_PI / 2))
    e = Bad("support_snap_angle", support_snap_angle, "in [0, pi/2] rad");
  else if (!(std::isfinite(support_snap_distance) && support_snap_distance >= 0))
    e = Bad("support_snap_distance", support_snap_distance, "finite and >= 0");
  else if (threads < 1)
    e = Bad("threads", threads, ">= 1");
  if (e.empty()) return true;
  if (error != nullptr) *error = e;
  return false;
}

FitResult FitPrimitives(const PointCloud& object,
                        const std::optional<Eigen::Vector4d>& support_plane,
                        const FitOptions& options) {
  using namespace internal;
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument(error);
  if (!object.empty() && object.normals.size() != object.size()) {
    throw std::invalid_argument("FitPrimitives: the cloud needs one normal per point; got " +
                                std::to_string(object.normals.size()) + " normals for " +
                                std::to_string(object.size()) + " points");
  }
  if (support_plane &&
      (!support_plane->allFinite() || std::abs(support_plane->head<3>().norm() - 1) > 1e-6)) {
    std::ostringstream o;
    o << "FitPrimitives: support_plane must be finite with a unit normal; got ["
      << support_plane->transpose() << "]";
    throw std::invalid_argument(o.str());
  }
  FitResult result;
  const size_t n = object.size();
  const size_t min_points = static_cast<size_t>(std::max(options.min_inliers, 10));
  if (n < min_points) {
    result.message = "too few points to fit: " + std::to_string(n) +
                     " (need >= " + std::to_string(min_points) + ")";
    result.leftover = Iota(n);
    return result;
  }
  Points pts;
  pts.p.reserve(n);
  pts.n.reserve(n);
  for (size_t i = 0; i < n; ++i) {
    pts.p.push_back(object.points[i].cast<double>());
    pts.n.push_back(object.normals[i].cast<double>().normalized());
  }
  {
    // Points along a line (a scan's row cut off a large face) fit a cylinder of any radius
    // through the line, or a strip: no shape to grasp. The line's width: twice the standard
    // deviation across it, under the distance threshold and a tenth of its length.
    const Vector3d mean = Mean(pts.p, Iota(n));
    Matrix3d cov = Matrix3d::Zero();
    for (const Vector3d& p : pts.p) cov += (p - mean) * (p - mean).transpose();
    cov /= static_cast<double>(n);
    const Vector3d values = Eigen::SelfAdjointEigenSolver<Matrix3d>(cov).eigenvalues();
    const double width = 2 * std::sqrt(std::max(0.0, values[1]));
    const double length = 2 * std::sqrt(std::max(0.0, values[2]));
    if (width < options.distance_threshold && width < 0.1 * length) {
      std::ostringstream why;
      why << "no shape to fit: the " << n << " points lie along a line (a scan's row; 2 sigma "
          << length * 1000 << " mm along it, " << width * 1000 << " mm across)";
      result.message = why.str();
      result.leftover = Iota(n);
      return result;
    }
  }
  if (options.normal_radius > 0 || options.normal_k > 0) {
    auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
    cloud->resize(n);
    for (size_t i = 0; i < n; ++i) (*cloud)[i].getVector3fMap() = object.points[i];
    pcl::search::KdTree<pcl::PointXYZ> tree(false);  // unsorted: only their sum is used
    tree.setInputCloud(cloud);
    pts.neighbours.resize(n);
    std::vector<float> sqr;
    for (size_t i = 0; i < n; ++i) {
      if (options.normal_k > 0)
        tree.nearestKSearch((*cloud)[i], options.normal_k, pts.neighbours[i], sqr);
      else
        tree.radiusSearch((*cloud)[i], options.normal_radius, pts.neighbours[i], sqr);
    }
  }
  double object_floor = kInf;  // the lowest point's height above the support
  if (support_plane)
    for (const Vector3d& p : pts.p)
      object_floor = std::min(object_floor, Height(*support_plane, p));
  std::mt19937 rng(options.seed);
  const double cover = 1.5 * options.distance_threshold;
  const size_t min_part = std::max(static_cast<size_t>(options.leftover_min_points),
                                   static_cast<size_t>(std::ceil(options.leftover_fraction * n)));

  Model body;                         // the main primitive
  std::vector<int> work = Iota(n);    // the points the next primitive is fitted to
  std::vector<char> explained(n, 0);  // covered by some primitive
  std::ostringstream msg;
  msg.precision(4);
  for (int k = 0; k < options.max_primitives; ++k) {
    // A part stands on the support only when its points reach as low as the object's (a mug's
    // handle, 2 cm up, does not: its bottom is not hidden by the table, and snapping it down made
    // it 40% too tall).
    FitOptions o = options;
    if (k > 0 && support_plane) {
      double floor = kInf;
      for (int i : work) floor = std::min(floor, Height(*support_plane, pts.p[i]));
      if (floor > object_floor + options.distance_threshold) o.support_snap_distance = 0;
    }
    std::vector<Scored> h = Hypotheses(pts, work, support_plane, k == 0, o, &rng);
    // A box's hidden faces are bounded to what was seen (the mixed-depth pixels past them stay
    // with it rather than forming a part). Bounded thinner than min_radius, it is a surface patch
    // (a lying cone's side seen edge-on, a sliver beside a body), not a solid: the next best
    // wins. With none, a part is left over, and so is a body on a support (a resting object's
    // box reaches down to it: a patch is a face of something else, a few scan rows on a large
    // box's top); a body without a support is kept as the patch it looks like (a cone seen
    // end-on shows only its base disc).
    int best = -1;
    std::optional<Model> bounded;
    bool patch_kept = false;
    for (;;) {
      best = Best(h);
      if (best < 0 || h[best].model.type != Type::kBox) break;
      bounded = h[best].model;
      BoundHiddenFaces(&*bounded, pts, work, support_plane, o);
      if (2 * bounded->half.minCoeff() >= o.min_radius) break;
      const Scored patch = h[best];
      std::ostringstream why;
      why << "a surface patch: " << 2000 * bounded->half.minCoeff()
          << " mm thin with its hidden faces bounded";
      h[best].invalid = why.str();
      h[best].score = kInf;
      if (k == 0 && !support_plane && Best(h) < 0) {
        h[best] = patch;
        patch_kept = true;
        break;
      }
      bounded.reset();
    }
    const int lowest = LowestScore(h, [](const Scored&) { return true; });
    if (k == 0) {
      for (size_t j = 0; j < h.size(); ++j) {
        FitHypothesis fh;
        fh.type = Name(h[j].model.type);
        fh.source = h[j].source;
        fh.valid = h[j].invalid.empty();
        fh.inlier_fraction =
            static_cast<double>(h[j].inliers.size()) / static_cast<double>(work.size());
        fh.rms = h[j].rms;
        fh.score = h[j].score;
        std::ostringstream why;
        why.precision(5);
        if (!fh.valid)
          why << "invalid: " << h[j].invalid;
        else if (static_cast<int>(j) == best && !h[j].unsupported.empty())
          why << "best score, though " << h[j].unsupported
              << ": it explains at least 5% more points than the best of the rest, if any";
        else if (static_cast<int>(j) == best)
          why << (lowest == best ? "best score" : "best score but for a box on no face");
        else if (!h[j].unsupported.empty() && h[j].score <= h[best].score)
          why << "score " << h[j].score << " <= best " << h[best].score << ", but "
              << h[j].unsupported << " (a resting box stands on a face) and it explains less "
              << "than 5% more points than " << Describe(h[best]);
        else
          why << "score " << h[j].score << " > best " << h[best].score << " (" << Describe(h[best])
              << ")";
        fh.why = why.str();
        result.hypotheses.push_back(fh);
      }
    }
    if (best < 0) {
      msg << (k == 0 ? "" : "; ")
          << (k == 0 ? "no valid primitive for " : "no valid primitive for part of ") << work.size()
          << " points";
      break;
    }
    // What the winner explains (for the leftover parts) is what it explained when it won; a box
    // is reported with its hidden faces bounded.
    const Model selected = h[best].model;
    if (bounded) h[best].model = *bounded;
    if (k > 0) ReachBody(&h[best].model, body, pts, work, o);
    if (k > 0) ExtendOverBody(&h[best].model, body, pts, Iota(n), o);
    if (h[best].model.type == Type::kBox || k > 0) Score(&h[best], pts, work, o);
    if (k == 0) body = h[best].model;
    const Scored& s = h[best];
    const std::string name = k == 0 ? "body" : "part" + std::to_string(k);
    model::Primitive prim = ToPrimitive(s.model, support_plane, name);
    prim.inliers = static_cast<int>(s.inliers.size());
    prim.rms = s.rms;
    std::vector<int> inl = s.inliers;
    std::sort(inl.begin(), inl.end());
    msg << (k == 0 ? "" : "; ") << name << ": " << model::ToString(prim.shape) << " from "
        << s.source << ", " << inl.size() << "/" << work.size() << " inliers, rms " << s.rms * 1000
        << " mm" << (patch_kept ? " (a surface patch: no other hypothesis is valid)" : "");
    result.primitives.push_back(std::move(prim));
    result.primitive_inliers.push_back(std::move(inl));

    Vector3d nm;
    for (size_t i = 0; i < n; ++i)
      if (!explained[i] && Distance(selected, true, pts.p[i], &nm) < cover) explained[i] = 1;

    // The largest connected leftover part, if large enough, is fitted next.
    std::vector<int> rest;
    for (size_t i = 0; i < n; ++i)
      if (!explained[i]) rest.push_back(static_cast<int>(i));
    if (rest.size() < min_part || k + 1 >= options.max_primitives) break;
    std::vector<Eigen::Vector3f> rest_points(rest.size());
    for (size_t j = 0; j < rest.size(); ++j) rest_points[j] = object.points[rest[j]];
    const std::vector<std::vector<int>> parts =
        EuclideanClusters(rest_points, options.leftover_cluster_tolerance);
    // The largest; at ties the one with the lowest index (parts are ordered by it).
    const std::vector<int>* largest = nullptr;
    for (const auto& part : parts) {
      if (largest == nullptr || part.size() > largest->size()) largest = &part;
    }
    if (largest == nullptr || largest->size() < min_part) break;
    work.clear();
    for (int j : *largest) work.push_back(rest[j]);
    std::sort(work.begin(), work.end());
  }
  for (size_t i = 0; i < n; ++i)
    if (!explained[i]) result.leftover.push_back(static_cast<int>(i));
  msg << "; " << result.leftover.size() << " of " << n << " points left over";
  result.message = msg.str();
  return result;
}

}  // namespace perception
