// Plans the mug bundled with primgrasp: plan_mug [MODEL.yaml]
#include <iostream>
#include <string>

#include "hand/hand_model.h"
#include "model/data_dir.h"
#include "model/scene.h"
#include "pipeline/plan_options.h"
#include "pipeline/plan_scene.h"

int main(int argc, char** argv) {
  const std::string path =
      argc > 1 ? argv[1] : model::FindBundledDir("models", "mug.yaml", "the mug") + "/mug.yaml";
  const model::Scene scene = model::LoadScene(path);
  const hand::HandModel hand = pipeline::LoadHand("", "");  // the bundled Barrett hand
  pipeline::PlanOptions options;
  options.threads = 2;
  const pipeline::ScenePlan plan = pipeline::PlanScene(scene, path, hand, options);
  for (const auto& p : plan.plans) {
    std::cout << p.object << ": " << p.ranked.size() << " grasps, " << p.stats.force_closure
              << " force-closure\n";
  }
}
