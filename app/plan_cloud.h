#pragma once
// `primgrasp plan CLOUD`: fit the cloud, then plan every object against its reconstructed mesh,
// the table and the octree of everything else (docs/planner.md, "Planning from a cloud").

#include <optional>
#include <string>
#include <vector>

#include "app/cloud_common.h"
#include "app/plan_common.h"
#include "perception/obstacle_map.h"

namespace app {

/// m around the target's mesh in which the octree's voxels are collided with (the hand's reach).
constexpr double kDefaultRoiMargin = 0.35;

struct CloudPlanSettings {
  CloudSettings cloud;
  double octree_resolution = 0.005;  ///< m.
  std::string unknown = "occupied";  ///< What the octree's unknown space behind obstacles is.
  /// m around the target's mesh in which the octree's voxels are collided with (the hand's reach).
  double roi_margin = kDefaultRoiMargin;
  /// What grasps are tested on: "reconstructed" (the completed mesh) or "primitives" (the fitted
  /// primitives' tessellation).
  std::string object_mesh = "reconstructed";
  /// How grasps are ranked: "robust" (each force-closure grasp executed again on the other model of
  /// the object, the reconstructed mesh or the primitives, and ranked by the worse epsilon) or
  /// "mesh" (by the epsilon on the tested model alone).
  std::string ranking = "robust";
};

/// Adds --octree-resolution and --unknown (and the cloud settings) to `sub`.
void AddCloudPlanSettings(CLI::App* sub, CloudPlanSettings* settings);

/// The box around `scene`'s object (its bounds grown by `margin`, m) in which plan CLOUD collides
/// the hand with the octree's voxels.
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
  /// One per target (its tree only for a single target, the one plan CLOUD writes), voxels moved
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

/// Object `t` of a fitted scene planned as plan CLOUD plans it: in `scene` (its grasp scene, with
/// its obstacles) from fitted.objects[t]'s primitives; with cs.ranking "robust", every
/// force-closure grasp checked on the object's other model of `tested` (the scene the grasps are
/// tested on) and the grasps ranked by the worse epsilon (planning::CrossCheckAndRank). Meshes
/// come from `cache` where it holds them.
planning::ObjectPlan PlanFittedObject(const model::Scene& fitted, const model::Scene& tested, int t,
                                      const planning::GraspScene& scene,
                                      const hand::HandModel& hand,
                                      const planning::PlannerOptions& options,
                                      const CloudPlanSettings& cs,
                                      const MeshCache* cache = nullptr);

/// Plans grasps of the objects in the cloud at `path`. Returns the exit code.
int PlanCloud(const std::string& path, const PlanSettings& settings,
              const CloudPlanSettings& cloud_settings);

}  // namespace app
