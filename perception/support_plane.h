#pragma once
/// @file
/// Stage 3 of perception: the plane the objects stand on (a table), and the points above it.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "perception/point_cloud.h"

namespace perception {

/// Settings of FindSupport. Lengths in metres, angles in radians, in the sensor frame C.
struct SupportOptions {
  /// RANSAC inlier distance to the plane.
  double distance_threshold = 0.01;
  /// Weight of the normal's angle (rad) against the point's distance (m) in the inlier test of
  /// pcl::SACSegmentationFromNormals (SACMODEL_NORMAL_PLANE): a point is an inlier when
  /// w·angle + (1 − w)·distance < distance_threshold. Curved surfaces then give no plane.
  double normal_distance_weight = 0.1;
  /// RANSAC iterations per plane (PCL also stops early at 99% confidence).
  int max_iterations = 1000;
  /// Planes tried, each on the points the previous planes left.
  int max_planes = 3;
  /// A plane qualifies only with at least this fraction of all input points as inliers ...
  double min_inlier_fraction = 0.1;
  /// ... and with its (oriented) normal within max_tilt of up_C. A camera looking down at a table
  /// at elevation e sees its normal e away from the optical frame's -y, so this must exceed the
  /// steepest view (70 degrees in the scenes primgrasp generates); a wall facing the camera is
  /// 90 degrees off and still refused. pi: any tilt (up is then the data's alone).
  double max_tilt = 80.0 * 3.14159265358979323846 / 180.0;
  /// The rough "up" direction in C (need not be unit; normalized before use). The default is the
  /// optical frame's −y (y points down in the image) for a camera looking at a table.
  Eigen::Vector3d up_C{0.0, -1.0, 0.0};
  /// Which side of a plane is up.
  enum class UpSide {
    /// The sensor's side (d > 0): a camera image, the sensor looking down at the table. Among
    /// qualifying planes the one with the most points above wins.
    kSensor,
    /// The side the objects stand on (the side with more feet, see min_feet). Among qualifying
    /// planes the one with the most feet wins.
    kObjects,
    // Either way, of qualifying planes parallel to the winner (normals within
    // parallel_tolerance) the highest is the support: a table above a floor.
  };
  UpSide up_side = UpSide::kSensor;
  /// With UpSide::kObjects: the sensor at the origin is known to have seen the support's top, so
  /// a plane is oriented toward it (d > 0) and qualifies only with feet on that side; otherwise
  /// each plane is oriented toward the side with more feet.
  bool sensor_sees_top = false;
  /// A plane qualifies only when objects stand on it: at least min_feet points (of the input,
  /// none an inlier of a plane tried) at height in (min_height, foot_height] on its up side whose
  /// projection lies inside the convex hull of its inliers, at least foot_margin from the hull's
  /// edge. The faces of a box seen alone touch one another only at the hull's edge, so the
  /// largest face of a lone object carries no feet and is no support.
  int min_feet = 5;
  double foot_height = 0.03;
  double foot_margin = 0.02;
  double parallel_tolerance = 15.0 * 3.14159265358979323846 / 180.0;
  /// `above` holds the points with min_height < n·p + d <= max_height.
  double min_height = 0.005;
  double max_height = 0.5;

  /// False (with the field and the bad value in `error`, if not null) unless distance_threshold
  /// > 0, 0 <= normal_distance_weight <= 1, max_iterations >= 1, max_planes >= 1,
  /// 0 < min_inlier_fraction <= 1, 0 <= max_tilt <= pi, up_C finite and non-zero,
  /// 0 <= min_height < max_height, min_feet >= 0, min_height < foot_height, foot_margin >= 0,
  /// 0 <= parallel_tolerance <= pi/2, all finite.
  bool IsValid(std::string* error) const;
};

/// The supporting plane and what stands on it.
struct SupportResult {
  bool found = false;
  /// (nhat_C, d) with nhat_C · p_CQ + d = 0 on the plane, |nhat_C| = 1, oriented up (UpSide:
  /// toward the sensor, d > 0, or toward the objects). Zero when not found.
  Eigen::Vector4d plane = Eigen::Vector4d::Zero();
  /// Indices into the input cloud of the plane's inliers, ascending.
  std::vector<int> inliers;
  /// Input points (with their normals) at height in (min_height, max_height] above the plane,
  /// in input order. All input points when no plane is found.
  PointCloud above;
  /// above.points[k] is input point above_indices[k] (ascending).
  std::vector<int> above_indices;
  /// One line for people: the planes tried and why the chosen one won, or why none qualified.
  std::string message;
};

/// Finds the dominant plane that supports objects in `cloud` (points p_CQ with normals, e.g. from
/// CleanCloud). Up to max_planes planes are extracted by RANSAC (each on the points the previous
/// ones left); each is oriented up (up_side), and qualifies with enough inliers, feet standing on
/// it and a normal near up_C. With UpSide::kSensor the qualifying plane with the most points
/// above it (within (min_height, max_height]) wins, as the objects stand on it: a table beats a
/// wall (points behind or beside it). With UpSide::kObjects the one with the most feet wins.
/// Either way the highest of the qualifying planes parallel to the winner is the support (a
/// table above a floor). Ties: more inliers, then the plane found first.
/// Deterministic: PCL's sample-consensus models seed their boost::mt19937 with the fixed 12345
/// (SACSegmentation's `random` flag is left false); std::rand is not used, so no seed option.
/// No qualifying plane (e.g. one object alone, or an empty cloud) is not an error: found = false,
/// above = the whole input, and message says so. Throws std::invalid_argument for invalid options
/// or a non-empty cloud without one normal per point.
SupportResult FindSupport(const PointCloud& cloud, const SupportOptions& options = {});

/// `cloud` split by a known support plane (nhat_C, d), e.g. one FindSupport found in a sample of
/// it: found = true, the plane normalized (with d > 0 for UpSide::kSensor, else as oriented),
/// inliers the points within distance_threshold of it (by distance alone: points need no normals;
/// normals are copied into `above` when the cloud has them), `above` by height as FindSupport does.
/// Throws std::invalid_argument for invalid options or a plane that is not finite with a non-zero
/// normal.
SupportResult SplitBySupport(const PointCloud& cloud, const Eigen::Vector4d& plane,
                             const SupportOptions& options = {});

}  // namespace perception
