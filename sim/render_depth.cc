#include "sim/render_depth.h"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "sim/random.h"
#include "sim/ray_cast.h"

namespace sim {
namespace internal {
namespace {

std::string Bad(const std::string& what, const std::string& field, double value,
                const std::string& rule) {
  std::ostringstream os;
  os.precision(17);
  os << what << ": " << field << " must be " << rule << "; got " << value;
  return os.str();
}

bool Fail(std::string* error, const std::string& message) {
  if (error) *error = message;
  return false;
}

// A primitive ready for ray casting from the camera origin.
struct Prepared {
  const model::Shape* shape;
  Eigen::Matrix3d R_PC;
  Eigen::Vector3d p_PCo;  // the camera origin in P
  Eigen::Vector3d p_CPo;  // the primitive's centre in C (its bounding sphere's centre)
  double radius_sq;       // bounding sphere radius squared, a little inflated
  int label;
};

std::vector<Prepared> Prepare(const model::Scene& scene, const Eigen::Isometry3d& X_CW) {
  std::vector<Prepared> out;
  const auto add = [&](const std::vector<model::SceneObject>& entries, int first_label) {
    for (size_t i = 0; i < entries.size(); ++i) {
      for (const auto& p : entries[i].primitives) {
        const Eigen::Isometry3d X_CP = X_CW * p.X_WP;
        Prepared q;
        q.shape = &p.shape;
        q.R_PC = X_CP.linear().transpose();
        q.p_PCo = -(q.R_PC * X_CP.translation());
        q.p_CPo = X_CP.translation();
        // Inflated so that rounding never culls a ray that grazes the solid.
        const double r = model::BoundingRadius(p.shape) * (1 + 1e-9) + 1e-12;
        q.radius_sq = r * r;
        q.label = first_label + static_cast<int>(i);
        out.push_back(q);
      }
    }
  };
  add(scene.objects, 0);
  add(scene.obstacles, static_cast<int>(scene.objects.size()));
  return out;
}

// The nearest hit of the ray t · d_C (t > 0) from the camera origin over `prims`: its parameter t
// (+infinity for none) and the label hit (kNoHit for none) in *label.
double NearestHit(const std::vector<Prepared>& prims, const Eigen::Vector3d& d_C, int* label) {
  const double dd = d_C.squaredNorm();
  double best = std::numeric_limits<double>::infinity();
  *label = kNoHit;
  for (const auto& q : prims) {
    // Bounding sphere along the ray from the origin: skip it when missed, behind, or no
    // nearer than the best hit so far.
    const double b = q.p_CPo.dot(d_C);
    const double disc = b * b - dd * (q.p_CPo.squaredNorm() - q.radius_sq);
    if (disc < 0) continue;
    const double s = std::sqrt(disc);
    if (b + s <= 0 || (b - s) / dd >= best) continue;
    const double t = IntersectRay(*q.shape, q.p_PCo, q.R_PC * d_C);
    if (t < best) {
      best = t;
      *label = q.label;
    }
  }
  return best;
}

}  // namespace
}  // namespace internal

bool CameraIntrinsics::IsValid(std::string* error) const {
  using internal::Bad;
  using internal::Fail;
  const std::string w = "CameraIntrinsics";
  if (width < 1 || width > 10000) return Fail(error, Bad(w, "width", width, "in [1, 10000]"));
  if (height < 1 || height > 10000) return Fail(error, Bad(w, "height", height, "in [1, 10000]"));
  if (!std::isfinite(fx) || fx <= 0) return Fail(error, Bad(w, "fx", fx, "finite and > 0"));
  if (!std::isfinite(fy) || fy <= 0) return Fail(error, Bad(w, "fy", fy, "finite and > 0"));
  if (!std::isfinite(cx)) return Fail(error, Bad(w, "cx", cx, "finite"));
  if (!std::isfinite(cy)) return Fail(error, Bad(w, "cy", cy, "finite"));
  return true;
}

bool RangeNoise::IsValid(std::string* error) const {
  if (!(std::isfinite(sigma) && sigma >= 0))
    return internal::Fail(error, internal::Bad("RangeNoise", "sigma", sigma, "finite and >= 0"));
  return true;
}

bool DepthNoise::IsValid(std::string* error) const {
  using internal::Bad;
  using internal::Fail;
  const std::string w = "DepthNoise";
  if (!(std::isfinite(sigma0) && sigma0 >= 0))
    return Fail(error, Bad(w, "sigma0", sigma0, "finite and >= 0"));
  if (!(std::isfinite(sigma_quadratic) && sigma_quadratic >= 0))
    return Fail(error, Bad(w, "sigma_quadratic", sigma_quadratic, "finite and >= 0"));
  if (!std::isfinite(z_offset)) return Fail(error, Bad(w, "z_offset", z_offset, "finite"));
  if (!(outlier_fraction >= 0 && outlier_fraction <= 1))
    return Fail(error, Bad(w, "outlier_fraction", outlier_fraction, "in [0, 1]"));
  if (!(outlier_spread >= 0 && outlier_spread < 1))
    return Fail(error, Bad(w, "outlier_spread", outlier_spread, "in [0, 1)"));
  return true;
}

int OrganizedCloud::CountValid() const {
  int n = 0;
  for (const auto& p : points) n += p.allFinite() ? 1 : 0;
  return n;
}

OrganizedCloud RenderDepth(const model::Scene& scene, const Eigen::Isometry3d& X_WC,
                           const CameraIntrinsics& intrinsics, const DepthNoise& noise,
                           uint64_t seed) {
  std::string error;
  if (!intrinsics.IsValid(&error)) throw std::invalid_argument("RenderDepth: " + error);
  if (!noise.IsValid(&error)) throw std::invalid_argument("RenderDepth: " + error);
  if (!X_WC.matrix().allFinite()) {
    throw std::invalid_argument("RenderDepth: X_WC must be finite");
  }
  const std::vector<internal::Prepared> prims = internal::Prepare(scene, X_WC.inverse());
  constexpr double kInf = std::numeric_limits<double>::infinity();
  constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

  OrganizedCloud cloud;
  cloud.width = intrinsics.width;
  cloud.height = intrinsics.height;
  const size_t n = static_cast<size_t>(cloud.width) * static_cast<size_t>(cloud.height);
  cloud.points.assign(n, Eigen::Vector3f(kNaN, kNaN, kNaN));
  cloud.labels.assign(n, kNoHit);
  std::vector<double> depth(n, kInf);

  for (int v = 0; v < cloud.height; ++v) {
    for (int u = 0; u < cloud.width; ++u) {
      const Eigen::Vector3d d_C((u - intrinsics.cx) / intrinsics.fx,
                                (v - intrinsics.cy) / intrinsics.fy, 1.0);
      int label;
      const double best = internal::NearestHit(prims, d_C, &label);
      if (label == kNoHit) continue;
      const size_t i = static_cast<size_t>(v) * cloud.width + u;
      depth[i] = best;  // d_C has z = 1: the ray parameter is the depth
      cloud.labels[i] = label;
      cloud.points[i] = (best * d_C).cast<float>();
    }
  }

  if (noise.enabled) {
    Random random(seed);
    for (size_t i = 0; i < n; ++i) {
      if (cloud.labels[i] == kNoHit) continue;
      const double z = depth[i];
      double z_noisy;
      if (noise.outlier_fraction > 0 && random.Uniform() < noise.outlier_fraction) {
        z_noisy = z * (1 + random.Uniform(-noise.outlier_spread, noise.outlier_spread));
      } else {
        z_noisy = z + noise.Sigma(z) * random.Normal();
      }
      const int u = static_cast<int>(i % cloud.width), v = static_cast<int>(i / cloud.width);
      const Eigen::Vector3d d_C((u - intrinsics.cx) / intrinsics.fx,
                                (v - intrinsics.cy) / intrinsics.fy, 1.0);
      cloud.points[i] = (z_noisy * d_C).cast<float>();
    }
  }
  return cloud;
}

OrganizedCloud RenderRays(const model::Scene& scene, const Eigen::Isometry3d& X_WS,
                          const std::vector<Eigen::Vector3d>& directions_S, const RangeNoise& noise,
                          uint64_t seed, std::vector<int>* ray_of_point) {
  std::string error;
  if (!noise.IsValid(&error)) throw std::invalid_argument("RenderRays: " + error);
  if (!X_WS.matrix().allFinite()) throw std::invalid_argument("RenderRays: X_WS must be finite");
  const std::vector<internal::Prepared> prims = internal::Prepare(scene, X_WS.inverse());
  OrganizedCloud cloud;
  if (ray_of_point) ray_of_point->clear();
  Random random(seed);
  for (size_t i = 0; i < directions_S.size(); ++i) {
    const Eigen::Vector3d& d = directions_S[i];
    int label;
    double t = internal::NearestHit(prims, d, &label);
    if (label == kNoHit) continue;
    if (noise.enabled) t += noise.sigma * random.Normal() / d.norm();
    cloud.points.push_back((t * d).cast<float>());
    cloud.labels.push_back(label);
    if (ray_of_point) ray_of_point->push_back(static_cast<int>(i));
  }
  cloud.width = static_cast<int>(cloud.points.size());
  cloud.height = 1;
  return cloud;
}

}  // namespace sim
