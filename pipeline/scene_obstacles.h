#pragma once
/// @file
/// What the grasp scenes of a fitted cloud's targets collide with: each target's obstacle voxels
/// (the octree of the cloud around it, without the table's own cells) and the collision trees of
/// the scene's meshes, built once and shared between the targets (docs/planner.md, "Planning from
/// a cloud").

#include <Eigen/Geometry>
#include <optional>
#include <vector>

#include "model/scene.h"
#include "perception/obstacle_map.h"
#include "pipeline/grasp_scene.h"
#include "planning/planner.h"

namespace pipeline {

/// m around the target's mesh in which the octree's voxels are collided with (the hand's reach).
constexpr double kDefaultRoiMargin = 0.35;

/// The box around `scene`'s object (its bounds grown by `margin`, m) in which a plan of a cloud
/// collides the hand with the octree's voxels.
Eigen::AlignedBox3d RegionOfInterest(const planning::GraspScene& scene, double margin);

/// m above the table's plane: the octree's cells whose centre is lower are the table's own (its
/// points' cells stand up to a cell above the fitted plane, and the support fit takes the bottom
/// centimetre of what stands on it), which the table box already stands for.
constexpr double kTableCellsHeight = 0.01;

/// Removes from `voxels` the cells whose centre is less than `height` above `table` (or below it);
/// returns how many.
int DropTableCells(const planning::SupportPlane& table, double height,
                   model::OccupiedVoxels* voxels);

/// Moves each map's voxels into its grasp scene, without the table's cells (DropTableCells with
/// kTableCellsHeight) when `table` is set, and builds them for collision tests there
/// (planning::BuildVoxelObstacles, once per target for its plan and its cross-check), on
/// `threads` threads; adds the count dropped to each map's message. Throws
/// std::invalid_argument unless there is one scene per map.
void AttachObstacleVoxels(std::vector<perception::ObstacleMapResult>* maps,
                          std::vector<planning::GraspScene>* scenes,
                          const std::optional<planning::SupportPlane>& table, int threads);

/// Builds the collision tree of each object and obstacle mesh of `tested` once
/// (planning::BuildCollisionMesh, on `threads` threads) and shares them between the grasp scenes
/// of `targets` (scenes[i], made by MakeGraspScene(tested, tested.objects[targets[i]], cache)): an
/// object is one target's object and every other target's obstacle. Throws std::invalid_argument
/// unless there is one scene per target.
void AttachCollisionMeshes(const model::Scene& tested, const std::vector<int>& targets,
                           std::vector<planning::GraspScene>* scenes, const MeshCache* cache,
                           int threads);

/// What the targets' grasp scenes collide with, as BuildSceneObstacles built it.
struct SceneObstacles {
  /// The scene's octree (one cast of the cloud with its labels), for obstacles.bt.
  std::optional<perception::SceneObstacleMap> scene_map;
  /// One per target (its tree only for a single target, the one obstacles.bt holds), voxels moved
  /// into its grasp scene.
  std::vector<perception::ObstacleMapResult> maps;
  /// The tasks' times (s), summed: the octrees' (the scene's cast and each target's map) and the
  /// meshes' collision trees'. They run side by side.
  double seconds_octrees = 0, seconds_meshes = 0;
};

/// Builds the obstacles of the grasp scenes of `targets` (scenes[i] is targets[i]'s, made by
/// MakeGraspScene(tested, ...)) as tasks on `threads` threads: the scene's octree (a
/// SceneObstacleMap of `cloud` and `labels`; `map_options.threads` is replaced), each mesh's
/// collision tree (built and shared as AttachCollisionMeshes does), and, once the octree is cast,
/// each target's obstacle map (SceneObstacleMap::For in its RegionOfInterest grown by
/// `roi_margin`) with its voxels attached (as AttachObstacleVoxels does, without the cells of
/// `table`). The result does not depend on `threads`. Throws std::invalid_argument unless there is
/// one scene per target.
SceneObstacles BuildSceneObstacles(const perception::PointCloud& cloud,
                                   const std::vector<int>& labels, const model::Scene& tested,
                                   const std::vector<int>& targets,
                                   perception::ObstacleMapOptions map_options, double roi_margin,
                                   const std::optional<planning::SupportPlane>& table,
                                   std::vector<planning::GraspScene>* scenes,
                                   const MeshCache* cache, int threads);

}  // namespace pipeline
