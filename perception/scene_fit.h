#pragma once
/// @file
/// The whole perception pipeline on one recorded cloud: load, clean, support, objects,
/// primitives and meshes (stages 1-6 of docs/perception.md), as one call that keeps what every
/// stage said. The obstacle map (stage 7) is built per target from its `cloud` and `labels`
/// (perception/obstacle_map.h).

#include <optional>
#include <string>
#include <vector>

#include "model/mesh.h"
#include "model/scene.h"
#include "perception/clean_cloud.h"
#include "perception/clusters.h"
#include "perception/fit_primitives.h"
#include "perception/load_cloud.h"
#include "perception/object_mesh.h"
#include "perception/obstacle_map.h"
#include "perception/point_cloud.h"
#include "perception/support_plane.h"

namespace perception {

/// Every stage's options. Lengths in metres, in the sensor frame C.
struct SceneFitOptions {
  LoadOptions load;
  CleanOptions clean;
  SupportOptions support;
  /// FindSupport's RANSAC runs on every k-th cleaned point, k chosen to give about this many
  /// (0: all); the plane then splits the whole cloud (SplitBySupport).
  int support_sample_points = 5000;
  /// view_bounds, when not set and border_rule is true, is taken from the cleaned cloud
  /// (ViewBounds): clusters cut by the image border become obstacles.
  ClusterOptions cluster;
  /// FitSceneFile turns it off for unorganized files (scans, not camera images).
  bool border_rule = true;
  FitOptions fit;
  ObjectMeshOptions mesh;
  /// The support plane becomes an obstacle box this thick, its top face on the plane.
  double table_thickness = 0.02;
  /// With a support plane, a cluster whose 95th-percentile height above it is below this is too
  /// flat to grasp (a sheet lying on the table, a ragged table edge) and becomes an obstacle.
  double min_object_height = 0.015;
  /// Points of the support's inliers (or of no cluster) within this distance of an object's
  /// fitted primitives are labelled as that object: the RANSAC plane takes the bottom centimetre
  /// of everything standing on it, and as obstacles those points would wall the object's base in.
  double relabel_distance = 0.005;
  /// Threads for the per-point statistics off the support plane and for the objects' primitives
  /// and meshes (>= 1); the result does not depend on it.
  int threads = 1;
  /// Objects that touch: a cluster whose fit has primitives standing on the support side by side
  /// becomes one object each (SplitTouching, with fit.distance_threshold, cluster.min_size and
  /// min_object_height); false keeps every cluster one object.
  bool split_touching = true;
  /// Objects that stand on others: a cluster with a level top face that something stands on
  /// becomes the object below and the objects on the face, each fitted on the face's plane
  /// (SplitStacked, with fit.distance_threshold, cluster.min_size and min_object_height, before
  /// the fit and the touching split); false keeps every cluster whole.
  bool split_stacked = true;
  /// Split each fitted cluster (each stacked part) at the concave creases where objects meet
  /// when several of its convex pieces stand on its plane (SplitConvex, with
  /// fit.distance_threshold, cluster.min_size and min_object_height) and the pieces' primitives
  /// explain 5% more of its points than its own (before the touching split); and take from
  /// each obstacle too large to grasp, off the image border and on the support, its standing
  /// convex pieces within the object bounds whose primitives explain 85% of their points.
  bool split_creases = true;
  /// Skip the meshes (stage 6), e.g. for `primgrasp fit`, which does not need them.
  bool build_meshes = true;
  /// Where the sensor was, in the cloud's frame (m). Not set: FitSceneFile takes the file's PCD
  /// VIEWPOINT origin, FitCloud the frame's origin; and when the support found lies above that
  /// point (so the sensor could not have seen its top), a point sensor_estimate_height above the
  /// support's inliers' centroid. The cloud is fitted with the sensor at the origin (normals,
  /// range crop and view-dependent tests are relative to it) and the results moved back.
  std::optional<Eigen::Vector3d> sensor_C;
  double sensor_estimate_height = 1.0;
  /// A rough up direction in the cloud's frame given by the user (need not be unit), which may be
  /// wrong by up to up_hint_tilt: planes are oriented toward the objects standing on them and
  /// qualify within up_hint_tilt of it. Not set: a camera image seen from the sensor at the
  /// origin (LooksLikeCameraImage) keeps `support` as it is (up toward the sensor, within its
  /// max_tilt of its up_C); any other cloud (a z-up world frame, a laser scan, a lone object
  /// seen from anywhere) takes up from the data alone (SupportOptions::UpSide::kObjects, any
  /// tilt, at least four planes tried).
  std::optional<Eigen::Vector3d> up_C;
  /// The name of the cloud's frame, SceneFitResult::scene.frame ("sensor": the sensor's own).
  std::string frame = "sensor";
  double up_hint_tilt = 40.0 * 3.14159265358979323846 / 180.0;

  /// False (with the stage, the field and the bad value in `error`, if not null) unless every
  /// stage's options are valid and table_thickness is finite and > 0.
  bool IsValid(std::string* error) const;
};

/// What each point of SceneFitResult::cloud is (labels).
enum CloudLabel : int {
  kUnassigned = -1,  ///< Above the support but in no cluster (noise), or beyond max_height.
  kSupport = -2,     ///< An inlier of the support plane (kSupportOwner of SceneObstacleMap).
  kObstacle = -3,    ///< In a cluster too large to grasp.
  // >= 0: in the object of that index.
};

/// One object found in the cloud.
struct FittedObject {
  /// Its points (p_C, with normals facing the sensor).
  PointCloud cloud;
  FitResult fit;
  ObjectMeshResult mesh;
  /// Support or unclustered points relabelled as this object (SceneFitOptions::relabel_distance).
  int relabelled = 0;
  /// The plane it was fitted standing on, (nhat_C, d) as SupportResult::plane: the support, or
  /// the top face of the object it stands on (the support's normal at the face's height). Not
  /// set without a support.
  std::optional<Eigen::Vector4d> support_plane;
  /// The object whose top face it stands on (an index into SceneFitResult::objects); -1 for the
  /// support, or for a face of points no object took.
  int resting_on = -1;
};

struct SceneFitResult {
  /// The fitted scene, in the cloud's frame (named SceneFitOptions::frame), metres: objects
  /// "object_1", "object_2", ... (in ClusterObjects' order, largest first, each cluster's parts
  /// together; then the objects standing on obstacles the image border cuts) with their primitives
  /// and fit statistics; obstacles: "table" (the support plane as a box, when found). Objects whose
  /// fit found no primitive are left out (counted in `message`).
  model::Scene scene;
  /// scene.objects[i] is objects[i].
  std::vector<FittedObject> objects;
  /// The cleaned cloud (all points, with normals) and what each point is: a CloudLabel, or the
  /// index of its object in `objects`.
  PointCloud cloud;
  std::vector<int> labels;
  LoadResult load;         ///< Its cloud moved out (empty); counts, units and message kept.
  CleanResult clean;       ///< Its cloud moved into `cloud`.
  SupportResult support;   ///< `above` emptied (see labels).
  ClusterResult clusters;  ///< Clouds emptied (see objects).
  /// The sensor position the cloud was fitted with (SceneFitOptions::sensor_C), in the cloud's
  /// frame, and where it came from: "given", "VIEWPOINT", "origin" or "estimated".
  Eigen::Vector3d sensor_C = Eigen::Vector3d::Zero();
  std::string sensor_source = "origin";
  /// Whether the cloud was taken as a camera image seen from the sensor (LooksLikeCameraImage):
  /// then up is the sensor's side and clusters cut by the image border are obstacles.
  bool camera_image = false;
  /// Wall time of each stage, s.
  double seconds_load = 0, seconds_clean = 0, seconds_support = 0, seconds_cluster = 0,
         seconds_fit = 0, seconds_mesh = 0;
  /// One line per stage for people.
  std::string message;
};

/// Whether `points` (relative to the sensor) look like one camera image taken by that sensor in
/// its optical frame: at least 99% in front of it (z > 0) and 95% within 50 degrees of its +z
/// axis (a depth camera's half-diagonal field of view is 35-45 degrees). A z-up world frame, a
/// laser scan around its scanner or a scan centred on its object does not.
bool LooksLikeCameraImage(const std::vector<Eigen::Vector3f>& points);

/// Runs stages 2-6 on a loaded cloud (LoadResult::cloud, metres, in the frame it was recorded in).
/// Deterministic. Throws std::invalid_argument for invalid options.
SceneFitResult FitCloud(const PointCloud& cloud, const SceneFitOptions& options = {});

/// Loads `path` (LoadCloud) and runs FitCloud. Throws what LoadCloud throws for a bad file.
SceneFitResult FitSceneFile(const std::string& path, const SceneFitOptions& options = {});

/// The support plane (nhat_C, d) as an obstacle box `thickness` thick whose top face lies on the
/// plane, covering the inliers' extent in the plane (their principal axes). Returns a box named
/// "top" in C.
model::Primitive SupportBox(const PointCloud& cloud, const std::vector<int>& inliers,
                            const Eigen::Vector4d& plane, double thickness);

}  // namespace perception
