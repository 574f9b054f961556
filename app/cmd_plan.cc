// `primgrasp plan MODEL.yaml --out DIR`: the paper's planner on a hand-made primitive model.

#include <memory>
#include <string>

#include "app/commands.h"
#include "app/plan_cloud.h"
#include "app/plan_common.h"
#include "model/scene.h"
#include "pipeline/cloud_options.h"

namespace app {
namespace {

struct PlanArgs {
  std::string model_path;
  PlanSettings settings;
  pipeline::CloudPlanOptions cloud;
};

int RunPlan(const PlanArgs& args) {
  if (pipeline::IsCloudPath(args.model_path)) {
    return RunPlanCloud(args.model_path, args.settings, args.cloud);
  }
  const model::Scene scene = model::LoadScene(args.model_path);
  return RunPlanScene(scene, args.model_path, args.settings);
}

}  // namespace

void AddPlanCommand(CLI::App& app, Runner* runner) {
  auto args = std::make_shared<PlanArgs>();
  auto* sub = app.add_subcommand(
      "plan",
      "Plan grasps of the objects of a primitive model (YAML, docs/model_format.md) or of a "
      "recorded cloud (PCD/PLY, fitted first): generate candidates by the paper's rules, test each "
      "against the object's mesh and the obstacles, rank by epsilon. Writes DIR/grasps.json and "
      "pictures (and for a cloud DIR/scene.yaml, DIR/obstacles.bt, DIR/<object>.ply); prints a "
      "Table I style summary.");
  sub->add_option("input", args->model_path, "Model file (.yaml) or cloud (.pcd, .ply)")
      ->required();
  AddPlanSettings(sub, &args->settings);
  AddCloudPlanSettings(sub, &args->cloud);
  sub->callback([args, runner] { *runner = [args] { return RunPlan(*args); }; });
}

}  // namespace app
