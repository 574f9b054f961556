#pragma once
/// @file
/// The plan of a primitive model or world: every selected object planned in its grasp scene (its
/// mesh or primitives against every other object and obstacle, and the arm when the scene has
/// one), as `primgrasp plan MODEL.yaml` runs it (docs/planner.md).

#include <string>
#include <vector>

#include "hand/hand_model.h"
#include "model/scene.h"
#include "pipeline/plan_options.h"
#include "planning/planner.h"

namespace pipeline {

/// Indices of the objects `object` selects ("all" or a name); throws naming `source` and the
/// known objects when there is none.
std::vector<int> SelectTargets(const model::Scene& scene, const std::string& source,
                               const std::string& object);

/// Plans one object in `scene`, telling `progress` (if set) as candidates are tested.
planning::ObjectPlan PlanOne(const model::SceneObject& object, const planning::GraspScene& scene,
                             const hand::HandModel& hand, const planning::PlannerOptions& options,
                             const ProgressCallback& progress = {});

/// What PlanScene gives: per target (scene.objects[targets[i]]), its grasp scene and its plan.
struct ScenePlan {
  std::vector<int> targets;
  std::vector<planning::GraspScene> grasp_scenes;
  std::vector<planning::ObjectPlan> plans;
};

/// Plans every object of `scene` that options.object selects, one after the other (each plan on
/// options.threads threads), with the support rules when options.support is set and the scene
/// has a table (SupportOf). `source` names the scene in errors. Throws std::invalid_argument for
/// invalid options or an unknown object, std::runtime_error for an object without geometry or a
/// mesh that cannot be read.
ScenePlan PlanScene(const model::Scene& scene, const std::string& source,
                    const hand::HandModel& hand, const PlanOptions& options);

}  // namespace pipeline
