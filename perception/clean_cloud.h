#pragma once
/// @file
/// Stage 2 of perception: crop, downsample, remove outliers and estimate normals.

#include <Eigen/Core>
#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <vector>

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
  /// With normal_k = 0: where the neighbours within normal_radius lie along a line or are fewer
  /// than three, the radius grows by 1.5 times at a time up to this (CloudNeighbours::Normals).
  /// A scan's rows can lie farther apart than normal_radius on a surface seen at a grazing angle,
  /// and a row alone gives no normal. 0 (or <= normal_radius): off. FitCloud leaves it off for
  /// camera images, whose neighbourhoods are image patches.
  double normal_max_radius = 0.06;
  /// False: skip the normals (CleanResult::cloud.normals stays empty), for a caller that
  /// estimates them itself where it needs them (FitCloud, with CloudNeighbours).
  bool estimate_normals = true;

  /// False (with the field and the bad value in `error`, if not null) unless every length is
  /// finite, 0 <= min_range < max_range, voxel_size >= 0, outlier_mean_k >= 0 (>= 2 to be used),
  /// outlier_stddev > 0, normal_radius > 0, normal_k >= 0 (0, or >= 3) and normal_max_radius >= 0.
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
  /// Wall time of each step, s (FitCloud adds the normals it estimates itself; its
  /// seconds_outliers include stage 3 on the sample, which runs beside the outlier statistics).
  double seconds_crop = 0, seconds_voxel = 0, seconds_outliers = 0, seconds_normals = 0;
  /// One line for people: the counts, or why the result is empty.
  std::string message;
};

/// A kd-tree over a fixed cloud (pcl::search::KdTree, built once), for the statistics of stage 2
/// on any subset of its points: a subset's values are the ones the whole cloud gives them.
class CloudNeighbours {
 public:
  explicit CloudNeighbours(std::vector<Eigen::Vector3f> points_C);
  ~CloudNeighbours();
  CloudNeighbours(const CloudNeighbours&) = delete;
  CloudNeighbours& operator=(const CloudNeighbours&) = delete;

  const std::vector<Eigen::Vector3f>& points() const { return points_; }

  /// The unit normals of points `indices`, in that order: PCA of each point's neighbours
  /// (pcl::NormalEstimation) within `radius`, or of its k nearest when k > 0, facing the sensor
  /// origin (nhat_C · (0 - p_CQ) >= 0); a zero vector where the neighbourhood gives none.
  /// Throws std::invalid_argument unless radius is finite and > 0, k is 0 or >= 3, max_radius is
  /// finite and >= 0 and every index is a point's.
  /// `threads` (>= 1) split the indices; the result does not depend on it.
  /// `max_radius` > radius (with k = 0): a point whose neighbours within `radius` lie along a line
  /// (a laser scan's row, its next rows farther than `radius`) or are fewer than three takes them
  /// from a radius 1.5 times larger, up to max_radius (CleanOptions::normal_max_radius).
  std::vector<Eigen::Vector3f> Normals(const std::vector<int>& indices, double radius, int k = 0,
                                       int threads = 1, double max_radius = 0) const;
  /// The mean distance of each of points `indices` to its k >= 1 nearest other points (what
  /// pcl::StatisticalOutlierRemoval compares); 0 when the cloud has no other point. Found on a
  /// grid of cubes where the 27 cells around a point settle it, by the tree elsewhere: the same
  /// values to the bit. Throws std::invalid_argument for k < 1 or an index that is no point's.
  /// `beside`, if given, is called once: as a task of its own beside the grid's, after the tree
  /// is built, or (no query, or fewer than two points) right away. It may call Normals().
  std::vector<double> MeanNeighbourDistances(const std::vector<int>& indices, int k,
                                             int threads = 1,
                                             const std::function<void()>& beside = {}) const;

  struct Impl;

 private:
  void CheckIndices(const std::vector<int>& indices, const char* caller) const;
  std::vector<Eigen::Vector3f> points_;
  std::unique_ptr<Impl> impl_;
};

/// Crops `cloud` (points p_CQ in the sensor frame, metres) by range, voxel-downsamples it, removes
/// statistical outliers and estimates normals facing the sensor origin. Input normals are ignored.
/// Deterministic. An input that empties at any step is not an error: the result is an empty cloud
/// with the step named in `message`. Throws std::invalid_argument for invalid options.
CleanResult CleanCloud(const PointCloud& cloud, const CleanOptions& options = {});

}  // namespace perception
