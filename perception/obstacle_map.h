#pragma once
/// @file
/// Stage 7 of perception: an OctoMap occupancy octree of everything that is not the target object,
/// built from rays cast from the sensor, and the voxels the planner must keep the hand out of.
/// No OctoMap type appears here: the octree stays behind ObstacleMap, and the planner gets
/// model::OccupiedVoxels (docs/perception.md, "Obstacles").

#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "model/voxels.h"
#include "perception/point_cloud.h"

namespace perception {

/// What a scene point is, for the obstacle map.
enum class PointLabel : std::uint8_t {
  kObstacle = 0,  ///< Anything not grasped: clutter, other objects, walls.
  kTarget = 1,    ///< The object to grasp: its rays clear space, its points are not obstacles.
  kSupport = 2,  ///< The support plane: an obstacle, but its shadow is not (it is under the table).
};

/// Settings of BuildObstacleMap. Lengths in metres, in the sensor frame C.
struct ObstacleMapOptions {
  /// Edge of the octree's finest voxels.
  double resolution = 0.005;
  /// Points farther than this from the sensor are not obstacles; their rays clear space up to
  /// this range.
  double max_range = 2.0;
  /// Add the shadow voxels (unknown space behind obstacle points) to the exported voxels.
  bool unknown_occupied = true;
  /// How far behind an obstacle point its shadow reaches (along the ray).
  double shadow_depth = 0.15;
  /// When set, only voxels whose centre is in this box are exported, and shadows end at its edge
  /// (typically a box around the target, a little larger than the hand's reach). The octree
  /// itself always holds the whole scene.
  std::optional<Eigen::AlignedBox3d> roi_C;
  /// Threads that cast the rays (the map is the same for any count).
  int threads = 1;
  /// Where the sensor was (the rays' origin), in the cloud's frame.
  Eigen::Vector3d sensor_C = Eigen::Vector3d::Zero();

  /// False (with the field and the bad value in `error`, if not null) unless resolution, max_range
  /// are finite and > 0, shadow_depth finite and >= 0, the ROI (if set) finite and not empty, and
  /// threads >= 1.
  bool IsValid(std::string* error) const;
};

/// What the octree knows of a point.
enum class Occupancy { kUnknown, kFree, kOccupied };

/// The observed octree (an octomap::OcTree, binary: every node free or occupied). Movable.
class ObstacleMap {
 public:
  /// An empty map (every point unknown) of the given resolution (m); throws
  /// std::invalid_argument unless it is finite and > 0.
  explicit ObstacleMap(double resolution = 0.005);
  ~ObstacleMap();
  ObstacleMap(ObstacleMap&&) noexcept;
  ObstacleMap& operator=(ObstacleMap&&) noexcept;

  double resolution() const;
  /// The state of the leaf holding p_C (unknown outside the octree's range).
  Occupancy At(const Eigen::Vector3d& p_C) const;
  /// Leaves of the (pruned) tree, free and occupied.
  size_t num_leaves() const;
  /// The occupied leaves, split into cubes of the finest resolution, in C.
  model::OccupiedVoxels OccupiedLeaves() const;
  /// Writes the tree as an OctoMap binary file (.bt, which octovis shows), atomically: on failure
  /// nothing is left at `path` (nor a temporary file) and std::runtime_error names the file.
  void WriteBt(const std::string& path) const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
  friend struct ObstacleMapBuilder;
};

/// The map and the voxels to avoid.
struct ObstacleMapResult {
  ObstacleMap map;
  /// The occupied voxels at the finest resolution (the map's occupied leaves), plus, when
  /// unknown_occupied, the shadow voxels; only those in the ROI when one is set. Sorted by
  /// (x, y, z) of the centre.
  model::OccupiedVoxels voxels_C;
  int rays = 0;             ///< Rays cast: one per end voxel (truncated beyond max_range).
  int target_points = 0;    ///< Points labelled kTarget.
  int support_points = 0;   ///< Points labelled kSupport.
  int beyond_range = 0;     ///< Points beyond max_range (rays truncated, no endpoint).
  int occupied_voxels = 0;  ///< Of voxels_C, from the octree.
  int shadow_voxels = 0;    ///< Of voxels_C, from the shadows.
  /// One line for people: the counts above and the tree's size.
  std::string message;
};

/// The owner label SceneObstacleMap takes for a support-plane point. An object's points carry its
/// index (>= 0); every other negative label is an obstacle (clutter, walls, unassigned points).
/// Equal to perception::kSupport, so SceneFitResult::labels can be passed as they are.
constexpr int kSupportOwner = -2;

/// The octree of a whole scene, cast once, and from it the obstacle map of each of its objects
/// (docs/perception.md, "Obstacles"). Casting is the cost; a target only decides which end voxels
/// are occupied, so the maps of all targets cost one cast.
/// One ray is cast from the sensor origin to the centre of each end voxel (a voxel holding a
/// point; points beyond max_range clip their ray there and leave no end): the voxels it crosses are
/// free. An end voxel is occupied when it holds an obstacle or support point, or (in the map of a
/// target) a point of another object; an end voxel holding only the target's points is unknown
/// (the target's mesh stands for it). Where a ray's free voxels and an end voxel meet, occupied
/// wins (the end voxel is never free), as in OctoMap.
class SceneObstacleMap {
 public:
  /// `owners`: empty (every point an obstacle) or one per point of `scene_C` (points p_CQ in
  /// metres, the sensor at the origin of C; normals unused): an object index >= 0,
  /// kSupportOwner, or another negative value for an obstacle. options.roi_C is ignored (each
  /// target has its own). Deterministic. Throws std::invalid_argument for invalid options or
  /// owners not empty and not one per point.
  SceneObstacleMap(const PointCloud& scene_C, std::vector<int> owners,
                   const ObstacleMapOptions& options = {});
  ~SceneObstacleMap();
  SceneObstacleMap(SceneObstacleMap&&) noexcept;
  SceneObstacleMap& operator=(SceneObstacleMap&&) noexcept;

  /// The obstacle map of object `target`: the scene's octree with every other object's end voxels
  /// occupied, and its voxels (those in `roi_C`, when set) plus, when unknown_occupied, the
  /// shadows: along each obstacle ray (not the target's, not the support's) beyond its end voxel,
  /// up to shadow_depth or the ROI's edge, the voxels the octree does not know; a shadow stops at
  /// an occupied voxel or one holding target points. The target's own shadow is not counted
  /// (fingers wrap behind the object; the mesh stands for it), nor the support's (it is under the
  /// table, which the fitted scene has as an obstacle box). target < 0 (or an index no point
  /// has): no object is the target and every object's end voxels stay unknown, the map of what is
  /// not an object. with_map false leaves `map` empty (no tree is copied; the voxels are the
  /// same): MapFor(target) gives it when it is wanted.
  ObstacleMapResult For(int target, const std::optional<Eigen::AlignedBox3d>& roi_C,
                        bool with_map = true) const;
  /// The octree alone of For(target), cheaper (no voxels exported, no shadows), e.g. to write.
  ObstacleMap MapFor(int target) const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

/// The obstacle map of `scene_C` for one target: SceneObstacleMap(scene_C, owners,
/// options).For(0, options.roi_C) with kTarget points owned by object 0, kSupport points by
/// kSupportOwner and kObstacle points as obstacles. `labels` is empty (every point an obstacle)
/// or one per point. Throws std::invalid_argument for invalid options or labels not empty and
/// not one per point.
ObstacleMapResult BuildObstacleMap(const PointCloud& scene_C, const std::vector<PointLabel>& labels,
                                   const ObstacleMapOptions& options = {});

/// The occupied voxels (finest resolution) of an OctoMap binary file such as
/// ObstacleMap::WriteBt writes. Shadows are not in the file, so not in the result. Throws
/// std::runtime_error naming the file when it is missing or not a binary octree.
model::OccupiedVoxels LoadObstacleVoxels(const std::string& path);

}  // namespace perception
