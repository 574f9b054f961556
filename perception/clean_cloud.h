#pragma once
/// @file
/// Stage 2 of perception: crop, downsample, remove outliers and estimate normals.

#include <cstddef>
#include <string>

#include "perception/point_cloud.h"

namespace perception {

/// Settings of CleanCloud. Lengths in metres, in the sensor frame C (the sensor at the origin).
struct CleanOptions {
  /// Keep points with min_range <= |p_CQ| <= max_range (distance from the sensor origin).
  double min_range = 0.0;  // 0: keep clouds centred on their object (a scan, not a view)
  double max_range = 2.0;
  /// Voxel-grid leaf edge (pcl::VoxelGrid: one centroid per occupied voxel); 0 skips the step.
  double voxel_size = 0.003;
  /// Statistical outlier removal: drop points whose mean distance to their outlier_mean_k nearest
  /// neighbours exceeds the cloud's mean by more than outlier_stddev standard deviations.
  /// outlier_mean_k == 0 skips the step.
  int outlier_mean_k = 20;
  double outlier_stddev = 2.0;
  /// Normals by PCA of the neighbours within normal_radius, or of the normal_k nearest neighbours
  /// when normal_k > 0 (then normal_radius is ignored). Oriented toward the sensor origin.
  double normal_radius = 0.015;
  int normal_k = 0;

  /// False (with the field and the bad value in `error`, if not null) unless every length is
  /// finite, 0 <= min_range < max_range, voxel_size >= 0, outlier_mean_k >= 0 (>= 2 to be used),
  /// outlier_stddev > 0, normal_radius > 0 and normal_k >= 0 (0, or >= 3).
  bool IsValid(std::string* error) const;
};

/// What CleanCloud did: point counts after each step.
struct CleanResult {
  /// The cleaned points with one unit normal each, nhat_C · (0 - p_CQ) >= 0 (facing the sensor).
  PointCloud cloud;
  size_t input = 0;
  size_t after_crop = 0;
  size_t after_voxel = 0;
  size_t after_outliers = 0;
  /// Points dropped at the end because their neighbourhood gave no normal (too few neighbours).
  size_t without_normal = 0;
  /// One line for people: the counts, or why the result is empty.
  std::string message;
};

/// Crops `cloud` (points p_CQ in the sensor frame, metres) by range, voxel-downsamples it, removes
/// statistical outliers and estimates normals facing the sensor origin. Input normals are ignored.
/// Deterministic. An input that empties at any step is not an error: the result is an empty cloud
/// with the step named in `message`. Throws std::invalid_argument for invalid options.
CleanResult CleanCloud(const PointCloud& cloud, const CleanOptions& options = {});

}  // namespace perception
