#include "pipeline/plan_scene.h"

#include <stdexcept>

#include "pipeline/grasp_scene.h"

namespace pipeline {

std::vector<int> SelectTargets(const model::Scene& scene, const std::string& source,
                               const std::string& object) {
  std::vector<int> targets;
  for (size_t i = 0; i < scene.objects.size(); ++i) {
    if (object == "all" || scene.objects[i].name == object) targets.push_back(static_cast<int>(i));
  }
  if (targets.empty()) {
    std::string known;
    for (const auto& o : scene.objects) known += (known.empty() ? "" : ", ") + o.name;
    throw std::invalid_argument(source + ": no object named '" + object +
                                "' (objects: " + (known.empty() ? "none" : known) + ")");
  }
  return targets;
}

planning::ObjectPlan PlanOne(const model::SceneObject& object, const planning::GraspScene& scene,
                             const hand::HandModel& hand, const planning::PlannerOptions& options,
                             const ProgressCallback& progress) {
  const std::string label = "planning " + object.name;
  return planning::PlanObject(object.name, object.primitives, hand, scene, options,
                              [&](int d, int n) {
                                if (progress) progress(label, d, n);
                              });
}

ScenePlan PlanScene(const model::Scene& scene, const std::string& source,
                    const hand::HandModel& hand, const PlanOptions& s) {
  planning::PlannerOptions options = MakePlannerOptions(s);
  if (s.support) options.generation.support = SupportOf(scene);
  ScenePlan out;
  out.targets = SelectTargets(scene, source, s.object);
  for (int t : out.targets) {
    out.grasp_scenes.push_back(MakeGraspScene(scene, scene.objects[t]));
    planning::PlannerOptions own = options;  // on the plane it stands on
    if (s.support) own.generation.support = SupportOf(scene, scene.objects[t]);
    out.plans.push_back(PlanOne(scene.objects[t], out.grasp_scenes.back(), hand, own, s.progress));
  }
  return out;
}

}  // namespace pipeline
