#pragma once
/// @file
/// Surfaces seen as a cleaned cloud has them, for the split tests: boxes and upright cylinders on
/// a z-up table, points 3 mm apart with their outward normals and 0.7 mm of noise along them.
#include <Eigen/Core>
#include <cmath>
#include <random>
#include <vector>

#include "perception/point_cloud.h"

namespace perception::testing_surfaces {

constexpr double kStep = 0.003;  // the fit's voxel

// Surfaces seen from above as a cleaned cloud has them: points 3 mm apart with their outward
// normals and 0.7 mm of noise along them (a fixed seed). Every side, or, built with a sensor
// position, only the sides that face it (no occlusion).
class Builder {
 public:
  Builder() = default;
  explicit Builder(const Eigen::Vector3d& sensor) : sensor_(sensor), seen_only_(true) {}

  // The part of cloud() added by the last call: [begin, end).
  struct Range {
    int begin, end;
  };

  // An axis-aligned box on z = z0: its top (but where `hidden` says something stands on it) and
  // its four sides.
  Range Box(double cx, double cy, double z0, double sx, double sy, double sz,
            const std::vector<Eigen::Vector4d>& hidden = {}) {
    const int begin = static_cast<int>(cloud_.size());
    for (double x = -sx / 2; x <= sx / 2; x += kStep)
      for (double y = -sy / 2; y <= sy / 2; y += kStep) {
        bool covered = false;
        for (const auto& h : hidden)  // (x, y, radius, -): a disc that stands there
          covered |= std::hypot(cx + x - h[0], cy + y - h[1]) < h[2];
        if (!covered) Add({cx + x, cy + y, z0 + sz}, {0, 0, 1});
      }
    for (double z = kStep / 2; z < sz; z += kStep) {
      for (double x = -sx / 2; x <= sx / 2; x += kStep) {
        Add({cx + x, cy - sy / 2, z0 + z}, {0, -1, 0});
        Add({cx + x, cy + sy / 2, z0 + z}, {0, 1, 0});
      }
      for (double y = -sy / 2; y <= sy / 2; y += kStep) {
        Add({cx - sx / 2, cy + y, z0 + z}, {-1, 0, 0});
        Add({cx + sx / 2, cy + y, z0 + z}, {1, 0, 0});
      }
    }
    return {begin, static_cast<int>(cloud_.size())};
  }

  // An upright cylinder on z = z0: its side and its top.
  Range Cylinder(double cx, double cy, double z0, double r, double h) {
    const int begin = static_cast<int>(cloud_.size());
    const int around = static_cast<int>(std::ceil(2 * M_PI * r / kStep));
    for (double z = kStep / 2; z < h; z += kStep)
      for (int k = 0; k < around; ++k) {
        const double a = 2 * M_PI * k / around;
        Add({cx + r * std::cos(a), cy + r * std::sin(a), z0 + z}, {std::cos(a), std::sin(a), 0});
      }
    for (double x = -r; x <= r; x += kStep)
      for (double y = -r; y <= r; y += kStep)
        if (std::hypot(x, y) < r) Add({cx + x, cy + y, z0 + h}, {0, 0, 1});
    return {begin, static_cast<int>(cloud_.size())};
  }

  const PointCloud& cloud() const { return cloud_; }

 private:
  void Add(const Eigen::Vector3d& p, const Eigen::Vector3d& n) {
    if (seen_only_ && n.dot(sensor_ - p) <= 0) return;
    cloud_.points.push_back((p + noise_(rng_) * n).cast<float>());
    cloud_.normals.push_back(n.cast<float>());
  }

  Eigen::Vector3d sensor_ = Eigen::Vector3d::Zero();
  bool seen_only_ = false;
  PointCloud cloud_;
  std::mt19937 rng_{7};
  std::normal_distribution<double> noise_{0, 0.0007};
};

inline std::vector<int> Indices(Builder::Range r) {
  std::vector<int> out;
  for (int i = r.begin; i < r.end; ++i) out.push_back(i);
  return out;
}

}  // namespace perception::testing_surfaces
