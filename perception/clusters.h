#pragma once
/// @file
/// Stage 4 of perception: split the points above the support into objects and obstacles.

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "perception/point_cloud.h"

namespace perception {

/// Settings of ClusterObjects. Lengths in metres, in the cloud's frame.
struct ClusterOptions {
  /// Points closer than this are in one cluster (EuclideanClusters). 15 mm keeps
  /// a mug handle with its body under sensor noise (10 mm split it in generated views).
  double tolerance = 0.015;
  /// Clusters with fewer points are noise and dropped (counted in the message).
  int min_size = 100;
  /// Clusters with more points become obstacles (too many points to be one graspable object).
  int max_size = 100000;
  /// Clusters whose extent (the longest edge of their principal-axes bounding box) exceeds this
  /// are too large to grasp and become obstacles.
  double max_object_extent = 0.35;
  /// The edge of the view: a cluster with a point within border_margin (in units of x/z and y/z,
  /// about radians) of it is cut by the image border, so it may be larger than it looks, and
  /// becomes an obstacle. (min x/z, min y/z, max x/z, max y/z) of the whole cloud, e.g. from
  /// ViewBounds(); not set: no border rule.
  std::optional<Eigen::Vector4d> view_bounds;
  double border_margin = 0.01;

  /// False (with the field and the bad value in `error`, if not null) unless tolerance and
  /// max_object_extent are finite and > 0 and 1 <= min_size <= max_size.
  bool IsValid(std::string* error) const;
};

/// (min x/z, min y/z, max x/z, max y/z) over the points of `cloud` in front of the sensor
/// (z > 0): the image's extent in the cloud's frame C. nullopt for no such point.
std::optional<Eigen::Vector4d> ViewBounds(const PointCloud& cloud);

/// Whether a point of `cloud` at `indices` (in front of the sensor, z > 0) is within `margin`
/// (in units of x/z and y/z) of the edge of `bounds` (ViewBounds' order): the border rule of
/// ClusterObjects.
bool TouchesViewBorder(const PointCloud& cloud, const std::vector<int>& indices,
                       const Eigen::Vector4d& bounds, double margin);

/// The connected components of `points` under "closer than `tolerance`" (m), the clusters
/// pcl::EuclideanClusterExtraction finds: two points are neighbours when their squared distance,
/// summed in single precision as its kd-tree sums it, is below the tolerance's square. Each
/// component's indices ascend; components are ordered by their first index. A point that is not
/// finite, or so far out that the grid cannot index it (beyond 1e15 tolerances), is a component
/// of its own (PCL would still join exact copies of the latter). A grid of cells a tolerance wide holds the points, so only
/// the pairs in one cell or in touching cells are compared (PCL searches a kd-tree for every
/// point's neighbours, ~80 of them at 15 mm in a 3 mm voxel cloud, where connecting two points
/// needs one). Throws std::invalid_argument unless the tolerance is finite and > 0.
std::vector<std::vector<int>> EuclideanClusters(const std::vector<Eigen::Vector3f>& points,
                                                double tolerance);

/// The clusters, split by size.
struct ClusterResult {
  /// Graspable clusters: points (and normals, when the input has them) in input order.
  std::vector<PointCloud> objects;
  /// Clusters too large to grasp; obstacle_reasons[i] says why obstacles[i] is one.
  std::vector<PointCloud> obstacles;
  std::vector<std::string> obstacle_reasons;
  /// The input indices of each object's and obstacle's points (ascending): objects[i].points[k]
  /// is above.points[object_indices[i][k]].
  std::vector<std::vector<int>> object_indices;
  std::vector<std::vector<int>> obstacle_indices;
  /// Per obstacle: true when the image border is all that makes it one (it is small enough to
  /// grasp, but may be larger than it looks).
  std::vector<bool> obstacle_cut_only;
  /// Per obstacle: true when it touches the image border (ClusterOptions::view_bounds).
  std::vector<bool> obstacle_on_border;
  /// The view bounds the border rule used (ClusterOptions::view_bounds), if any.
  std::optional<Eigen::Vector4d> view_bounds;
  /// One line for people: counts of objects, obstacles and dropped noise points.
  std::string message;
};

/// The longest edge of the bounding box of cloud's points `indices` aligned with their principal
/// axes (m): unlike an axis-aligned box it does not change when the object turns. The size
/// ClusterOptions::max_object_extent bounds.
double ClusterExtent(const PointCloud& cloud, const std::vector<int>& indices);

/// Euclidean clustering of `above` (e.g. SupportResult::above). Objects and obstacles are each
/// ordered by point count, largest first; ties by centroid x ascending, then by the first point's
/// input index. Deterministic. An empty input or nothing above min_size gives no clusters (not an
/// error). Throws std::invalid_argument for invalid options or normals not one per point.
ClusterResult ClusterObjects(const PointCloud& above, const ClusterOptions& options = {});

}  // namespace perception
