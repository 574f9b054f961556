#pragma once
// The planner's pictures (headless PNG): <object>_candidates.png, the primitives with every start
// position, approach and thumb arrow (the paper's Fig. 4 and first column of Fig. 5), and
// <object>_best.png, the best grasps with the hand closed on the object's mesh (Fig. 5).

#include <string>
#include <vector>

#include "hand/hand_model.h"
#include "model/scene.h"
#include "planning/planner.h"

namespace app {

/// Writes both pictures of one object into `out_dir`; returns their paths.
std::vector<std::string> WritePlanPictures(const model::SceneObject& object,
                                           const planning::GraspScene& scene,
                                           const planning::ObjectPlan& plan,
                                           const hand::HandModel& hand, int top,
                                           const std::string& out_dir);

}  // namespace app
