#include "pipeline/simulate.h"

#include <stdexcept>
#include <thread>

#include "hand/hand_model.h"
#include "model/parallel_for.h"
#include "model/scene.h"
#include "pipeline/evaluate.h"
#include "pipeline/plan_options.h"

namespace pipeline {

GraspsSimulation SimulateGraspsFile(const std::string& grasps_path, const std::string& model_path,
                                    const SimulateOptions& options) {
  std::string error;
  if (!options.physics.IsValid(&error)) throw std::invalid_argument("physics options: " + error);
  if (options.top < 0)
    throw std::invalid_argument("top: must be >= 0; got " + std::to_string(options.top));
  GraspsSimulation out;
  out.file = ReadGraspsFile(grasps_path);
  const model::Scene scene = model::LoadScene(model_path);
  const hand::HandModel hand = LoadHand(options.hand_dir, options.hand_material);
  CheckGraspsForScene(out.file, grasps_path, scene, model_path, hand);
  struct Job {
    const ListedGrasp* grasp;
    const std::string* object;
  };
  std::vector<Job> jobs;
  for (auto& o : out.file.objects) {
    if (options.top > 0 && static_cast<int>(o.grasps.size()) > options.top)
      o.grasps.resize(options.top);
    for (const auto& g : o.grasps) jobs.push_back({&g, &o.name});
  }
  // A jaw's finger needs a force: --jaw-force, or its joint's URDF effort limit.
  for (const hand::Dof& dof : hand.dofs()) {
    const hand::Joint& j = hand.joints()[dof.joint];
    if (j.type == hand::Joint::Type::kPrismatic && options.physics.jaw_force <= 0 &&
        j.effort <= 0) {
      throw std::runtime_error(hand::ResolveHandDir(options.hand_dir) + "/hand.urdf: joint '" +
                               j.name +
                               "': <limit effort> is 0, so the jaw has no force (use --jaw-force)");
    }
  }
  // The scene's gravity direction is checked once, before any work.
  try {
    physics::BuildMjcf(scene, hand, Eigen::Isometry3d::Identity(),
                       Eigen::VectorXd::Zero(hand.dofs().size()), options.physics);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(model_path + ": " + e.what());
  }
  out.results.resize(jobs.size());
  if (options.keep_xml) out.models.resize(jobs.size());
  const int workers =
      options.threads > 0 ? options.threads : static_cast<int>(std::thread::hardware_concurrency());
  model::ParallelFor(static_cast<int>(jobs.size()), workers, [&](int i) {
    const planning::GraspCandidate& c = jobs[i].grasp->candidate;
    const physics::MjcfScene mjcf = physics::BuildMjcf(
        scene, hand, c.X_WH_start, hand::JawOpeningDofs(hand, hand.Preshape(c.preshape), c.opening),
        options.physics, options.close_to_plan ? jobs[i].grasp->dofs : std::nullopt);
    const bool in_scene = model::FindObject(scene, *jobs[i].object) != nullptr;
    out.results[i] = physics::SimulateGrasp(
        mjcf, options.physics,
        in_scene ? std::optional<std::string>(*jobs[i].object) : std::nullopt);
    if (options.keep_xml) out.models[i] = mjcf.xml;
  });
  return out;
}

nlohmann::ordered_json SimulationJson(const GraspsSimulation& simulation) {
  return PerGraspJson(simulation.file, [&](size_t i, nlohmann::ordered_json* jg) {
    const physics::SimulationResult& r = simulation.results[i];
    (*jg)["object"] = r.object ? nlohmann::ordered_json(*r.object) : nullptr;
    (*jg)["held"] = r.held;
    (*jg)["slip"] = r.slip;
    (*jg)["slip_deg"] = r.slip_deg;
    (*jg)["lost_at"] = r.lost_at ? nlohmann::ordered_json(*r.lost_at) : nullptr;
    (*jg)["phase"] = r.phase;
    (*jg)["contacts"] = r.contacts;
    (*jg)["stopped_by"] = r.stopped_by ? nlohmann::ordered_json(*r.stopped_by) : nullptr;
    (*jg)["unstable"] = r.unstable;
  });
}

}  // namespace pipeline
