#pragma once
// `primgrasp plan CLOUD`: fit the cloud, then plan every object against its reconstructed mesh,
// the table and the octree of everything else (docs/planner.md, "Planning from a cloud").

#include <string>

#include "app/cloud_common.h"
#include "app/plan_common.h"

namespace app {

struct CloudPlanSettings {
  CloudSettings cloud;
  double octree_resolution = 0.005;  ///< m.
  std::string unknown = "occupied";  ///< What the octree's unknown space behind obstacles is.
  /// m around the target's mesh in which the octree's voxels are collided with (the hand's reach).
  double roi_margin = 0.35;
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

/// Plans grasps of the objects in the cloud at `path`. Returns the exit code.
int PlanCloud(const std::string& path, const PlanSettings& settings,
              const CloudPlanSettings& cloud_settings);

}  // namespace app
