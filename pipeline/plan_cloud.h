#pragma once
/// @file
/// The plan of a recorded cloud: fit it (perception), then plan every selected object against its
/// reconstructed mesh, the table and the octree of everything else, and with the robust ranking
/// check each force-closure grasp on the object's other model (docs/planner.md, "Planning from a
/// cloud"). Writes no file: the result holds what `primgrasp plan CLOUD` writes.

#include <Eigen/Geometry>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "hand/hand_model.h"
#include "model/scene.h"
#include "perception/obstacle_map.h"
#include "perception/point_cloud.h"
#include "perception/scene_fit.h"
#include "pipeline/cloud_options.h"
#include "pipeline/grasp_scene.h"
#include "pipeline/plan_options.h"
#include "pipeline/scene_obstacles.h"
#include "planning/planner.h"

namespace pipeline {

/// The obstacle octree's resolutions a cloud's plan accepts, m. Finer than 2 mm the map's voxels
/// grow as the cube of 1/resolution (the 640x480 frame of generate --seed 1002: 1.9 GB and 15 s
/// at 2 mm, more than 8 GB at 1 mm) while the hand's links are centimetres thick; coarser than
/// 5 cm a voxel is as large as the objects grasped, and the map no longer has the gaps fingers
/// close through. OctoMap's keys would drop every point of a 1e-9 m map.
constexpr double kMinOctreeResolution = 0.002;
constexpr double kMaxOctreeResolution = 0.05;

struct CloudPlanOptions {
  CloudOptions cloud;
  /// m, in [kMinOctreeResolution, kMaxOctreeResolution].
  double octree_resolution = 0.005;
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
  /// With ranking "robust": the keys of the ranking left out, a comma-separated list of "check",
  /// "weight", "bare", "clear", "critical", "epsilon", "friction", "shifted"
  /// (planning::RankingKeys; to measure what each earns; "weight" also leaves the plan's own
  /// order); empty: none.
  std::string ranking_without;
  /// The folder the objects' meshes are named in: object i's mesh_path is
  /// <mesh_dir>/<name>.ply, absolute (empty: the current folder). The caller writes them there
  /// (CloudPlan::fit.objects[i].mesh.mesh_C) when it writes the scene.
  std::string mesh_dir;
  /// Told each line for people as its step ends (the fit's message, each target's obstacles);
  /// empty: nobody. CloudPlan::messages holds them too.
  std::function<void(const std::string&)> message;

  /// False (with the field and the bad value in `error`, if not null) unless octree_resolution
  /// is in [kMinOctreeResolution, kMaxOctreeResolution], unknown is "occupied" or "free",
  /// object_mesh "reconstructed" or "primitives", ranking "robust" or "mesh", ranking_without
  /// names keys (and only with "robust"), and roi_margin finite and >= 0. The cloud options are
  /// checked where they are used (MakeFitOptions).
  bool IsValid(std::string* error) const;
};

/// What PlanCloud gives.
struct CloudPlan {
  /// The fit; fit.scene's objects name their meshes (CloudPlanOptions::mesh_dir).
  perception::SceneFitResult fit;
  /// Indices of the planned objects in fit.scene.objects.
  std::vector<int> targets;
  /// The scene grasps were tested on: fit.scene, without the mesh paths with object_mesh
  /// "primitives".
  model::Scene tested;
  /// The objects' meshes as a PLY file holds them (single-precision vertices), by mesh path: a
  /// plan of the written scene.yaml is this plan.
  MeshCache meshes;
  /// Per target: its grasp scene (with its obstacles) and its plan.
  std::vector<planning::GraspScene> grasp_scenes;
  std::vector<planning::ObjectPlan> plans;
  /// The obstacles of the targets' grasp scenes.
  SceneObstacles obstacles;
  /// The octree obstacles.bt holds: the target's map for a single target, else the map of
  /// everything that is not an object.
  std::optional<perception::ObstacleMap> obstacle_map;
  /// The fit's message, then one line per target ("<name> obstacles: ...").
  std::vector<std::string> messages;
  double seconds_obstacles = 0;  ///< Wall time of BuildSceneObstacles.
};

/// Object `t` of a fitted scene planned as PlanCloud plans it: in `scene` (its grasp scene, with
/// its obstacles) from fitted.objects[t]'s primitives; with cs.ranking "robust", every
/// force-closure grasp checked on the object's other model of `tested` (the scene the grasps are
/// tested on) and the grasps ranked by the worse epsilon (planning::CrossCheckAndRank). Meshes
/// come from `cache` where it holds them.
planning::ObjectPlan PlanFittedObject(const model::Scene& fitted, const model::Scene& tested, int t,
                                      const planning::GraspScene& scene,
                                      const hand::HandModel& hand,
                                      const planning::PlannerOptions& options,
                                      const CloudPlanOptions& cs, const MeshCache* cache = nullptr,
                                      const ProgressCallback& progress = {});

/// Fits the cloud file at `path` (perception::FitSceneFile) and plans its objects. Throws
/// std::invalid_argument for invalid options (naming the command-line option where there is one),
/// std::runtime_error
/// for a bad file or when the fit finds no graspable object.
CloudPlan PlanCloud(const std::string& path, const hand::HandModel& hand,
                    const PlanOptions& options, const CloudPlanOptions& cloud_options);

/// Fits the points `cloud` (perception::FitCloud) and plans its objects, in the points' own frame
/// W (named cloud_options.cloud.frame). `X_WC`, the sensor's pose in W, gives where the sensor
/// was (the fit's sensor_C; its orientation is not needed: up comes from the data); without it
/// the sensor is at W's origin or estimated (perception::SceneFitOptions::sensor_C). `source`
/// names the points in errors. Throws as the other PlanCloud does.
CloudPlan PlanCloud(const perception::PointCloud& cloud, const hand::HandModel& hand,
                    const PlanOptions& options, const CloudPlanOptions& cloud_options,
                    const std::optional<Eigen::Isometry3d>& X_WC = std::nullopt,
                    const std::string& source = "points");

}  // namespace pipeline
