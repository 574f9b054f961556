#pragma once
/// @file
/// The project's own point cloud value: what crosses the perception boundary instead of PCL types.

#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <vector>

namespace perception {

/// Points p_CQ (metres) in one frame, usually the sensor frame C, and optionally one unit normal
/// nhat_C per point. `normals` is either empty or exactly as long as `points`. Every point is
/// finite (the loaders drop NaN/Inf). Single precision, as recorded by depth sensors.
struct PointCloud {
  std::vector<Eigen::Vector3f> points;
  /// Empty, or one unit normal per point.
  std::vector<Eigen::Vector3f> normals;

  size_t size() const { return points.size(); }
  bool empty() const { return points.empty(); }
  bool has_normals() const { return !normals.empty(); }
};

}  // namespace perception
