#pragma once
// Test helper: a single depth-camera view of a few primitives standing on a table, as the
// perception stages after FindSupport/ClusterObjects would hand them to FitPrimitives.
//
// The world W has the table at z = 0 (+z up). A 640x480 pinhole camera (fx = fy = 525) at
// `distance` from `target_W`, at `elevation` above the table and `azimuth` about +z, looks at the
// target (testing::LookAt). Every pixel's ray is cast exactly against the primitives
// (sim::IntersectRay; nearest hit, so parts hide one another and the back of each object is never
// seen); the hit's depth z gets Kinect-like axial noise sigma(z) = 0.0012 + 0.0019 (z - 0.4)^2 m
// along the ray. Points less than 5 mm above the table are dropped (as FindSupport's min_height
// does), and the result goes through CleanCloud's defaults (3 mm voxels, outlier removal, normals
// from a 15 mm neighbourhood facing the sensor).

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "model/primitive.h"
#include "perception/clean_cloud.h"
#include "perception/point_cloud.h"
#include "sim/ray_cast.h"
#include "tests/perception/synthetic_view.h"

namespace perception {
namespace test {

struct ViewSpec {
  double distance = 0.8;                   // m, camera to target
  double elevation = 50.0 * M_PI / 180.0;  // rad above the table
  double azimuth = 0.0;                    // rad about +z of W
  Eigen::Vector3d target_W{0, 0, 0.05};
  bool noise = true;
  uint32_t seed = 0;
};

struct SingleView {
  PointCloud cloud;                       // frame C, after CleanCloud
  Eigen::Vector4d plane_C;                // the table (nhat_C, d), d > 0
  Eigen::Isometry3d X_CW;                 // world in camera
  std::vector<model::Primitive> truth_C;  // the shapes, posed in C
};

// A primitive named `name` with pose (position, rotation) in W.
inline model::Primitive Place(const model::Shape& shape, const Eigen::Vector3d& p_WP,
                              const Eigen::Matrix3d& R_WP = Eigen::Matrix3d::Identity()) {
  Eigen::Isometry3d X_WP = Eigen::Isometry3d::Identity();
  X_WP.linear() = R_WP;
  X_WP.translation() = p_WP;
  return {model::TypeName(shape), shape, X_WP, std::nullopt, std::nullopt};
}

inline SingleView RenderSingleView(const std::vector<model::Primitive>& shapes_W,
                                   const ViewSpec& view) {
  SingleView out;
  // Optical frame: z toward the target, x right, y down.
  out.X_CW = testing::LookAt(view.target_W, view.distance, view.elevation, view.azimuth).inverse();
  const Eigen::Vector3d n_C = out.X_CW.linear() * Eigen::Vector3d::UnitZ();
  out.plane_C << n_C, -n_C.dot(out.X_CW.translation());
  for (const auto& s : shapes_W) {
    model::Primitive p = s;
    p.X_WP = out.X_CW * s.X_WP;
    out.truth_C.push_back(p);
  }

  std::mt19937 rng(view.seed);
  std::normal_distribution<double> unit(0.0, 1.0);
  PointCloud raw;
  constexpr double kF = 525.0, kCx = 319.5, kCy = 239.5;
  for (int v = 0; v < 480; ++v) {
    for (int u = 0; u < 640; ++u) {
      const Eigen::Vector3d d_C = Eigen::Vector3d((u - kCx) / kF, (v - kCy) / kF, 1.0).normalized();
      const double t = sim::IntersectRay(out.truth_C, Eigen::Vector3d::Zero(), d_C);
      if (!std::isfinite(t)) continue;
      Eigen::Vector3d q = t * d_C;
      if (view.noise) {
        const double zc = q.z();
        const double sigma = 0.0012 + 0.0019 * (zc - 0.4) * (zc - 0.4);
        q *= (zc + sigma * unit(rng)) / zc;
      }
      if (n_C.dot(q) + out.plane_C[3] < 0.005) continue;  // FindSupport's min_height
      raw.points.push_back(q.cast<float>());
    }
  }
  out.cloud = CleanCloud(raw).cloud;
  return out;
}

}  // namespace test
}  // namespace perception
