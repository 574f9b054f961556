#include "pipeline/evaluate.h"

#include <memory>
#include <stdexcept>
#include <thread>

#include "model/parallel_for.h"
#include "pipeline/grasp_scene.h"
#include "pipeline/plan_options.h"
#include "planning/grasp_tester.h"

namespace pipeline {

std::vector<Verdict> ExecuteGrasps(const GraspsFile& file, const model::Scene& scene,
                                   const hand::HandModel& hand, int threads) {
  // One tester per object of the scene: that object to touch, everything else an obstacle.
  std::vector<std::unique_ptr<planning::GraspTester>> testers;
  for (const auto& o : scene.objects) {
    testers.push_back(std::make_unique<planning::GraspTester>(hand, MakeGraspScene(scene, o),
                                                              planning::TesterOptions{}));
  }
  std::vector<const ListedGrasp*> all;
  for (const auto& o : file.objects) {
    for (const auto& g : o.grasps) all.push_back(&g);
  }
  std::vector<Verdict> verdicts(all.size());
  const int workers = threads > 0 ? threads : static_cast<int>(std::thread::hardware_concurrency());
  model::ParallelFor(static_cast<int>(all.size()), workers, [&](int i) {
    Verdict v;
    int best = -1;
    planning::GraspResult best_r;
    for (size_t k = 0; k < testers.size(); ++k) {
      planning::GraspResult r = testers[k]->Test(all[i]->candidate);
      if (k == 0) v.outcome = planning::OutcomeName(r.outcome);
      if (r.outcome != planning::Outcome::kEvaluated) continue;
      if (best < 0 || r.backoffs < best_r.backoffs ||
          (r.backoffs == best_r.backoffs && r.contacts.size() > best_r.contacts.size())) {
        best = static_cast<int>(k);
        best_r = std::move(r);
      }
    }
    if (best >= 0) {
      v.closed_on = scene.objects[best].name;
      v.outcome = planning::OutcomeName(best_r.outcome);
      v.force_closure = best_r.quality.force_closure;
      v.epsilon = best_r.quality.epsilon;
      v.contacts = static_cast<int>(best_r.contacts.size());
    }
    verdicts[i] = v;
  });
  return verdicts;
}

void CheckGraspsForScene(const GraspsFile& file, const std::string& grasps_path,
                         const model::Scene& scene, const std::string& model_path,
                         const hand::HandModel& hand) {
  if (file.frame != scene.frame) {
    throw std::runtime_error(grasps_path + ": frame: the grasps are in frame '" + file.frame +
                             "' but " + model_path + " is in frame '" + scene.frame + "'");
  }
  if (scene.objects.empty()) throw std::runtime_error(model_path + ": objects: none to grasp");
  if (file.hand != hand.name()) {
    throw std::runtime_error(grasps_path + ": hand: the grasps are for '" + file.hand +
                             "' but the hand loaded is '" + hand.name() + "' (use --hand)");
  }
  for (const auto& o : file.objects) {
    for (const auto& g : o.grasps) {
      if (!hand.preshapes().count(g.candidate.preshape)) {
        throw std::runtime_error(grasps_path + ": objects '" + o.name + "' rank " +
                                 std::to_string(g.rank) + ": preshape: '" + g.candidate.preshape +
                                 "' is not a preshape of " + hand.name());
      }
      if (g.dofs && g.dofs->size() != static_cast<Eigen::Index>(hand.dofs().size())) {
        throw std::runtime_error(
            grasps_path + ": objects '" + o.name + "' rank " + std::to_string(g.rank) +
            ": dofs: " + std::to_string(g.dofs->size()) + " values, but " + hand.name() + " has " +
            std::to_string(hand.dofs().size()) + " DOFs");
      }
    }
  }
}

GraspsEvaluation EvaluateGraspsFile(const std::string& grasps_path, const std::string& model_path,
                                    const EvaluateOptions& args) {
  GraspsEvaluation out;
  out.file = ReadGraspsFile(grasps_path);
  const model::Scene scene = model::LoadScene(model_path);
  const hand::HandModel hand = LoadHand(args.hand_dir, args.hand_material);
  CheckGraspsForScene(out.file, grasps_path, scene, model_path, hand);
  out.verdicts = ExecuteGrasps(out.file, scene, hand, args.threads);
  return out;
}

nlohmann::ordered_json PerGraspJson(
    const GraspsFile& file, const std::function<void(size_t, nlohmann::ordered_json*)>& fields) {
  size_t i = 0;
  nlohmann::ordered_json root;
  root["objects"] = nlohmann::ordered_json::array();
  for (const auto& o : file.objects) {
    nlohmann::ordered_json jo;
    jo["name"] = o.name;
    jo["grasps"] = nlohmann::ordered_json::array();
    for (const auto& g : o.grasps) {
      nlohmann::ordered_json jg;
      jg["rank"] = g.rank;
      fields(i++, &jg);
      jo["grasps"].push_back(jg);
    }
    root["objects"].push_back(jo);
  }
  return root;
}

nlohmann::ordered_json VerdictsJson(const GraspsEvaluation& evaluation) {
  return PerGraspJson(evaluation.file, [&](size_t i, nlohmann::ordered_json* jg) {
    const Verdict& v = evaluation.verdicts[i];
    (*jg)["closed_on"] = v.closed_on ? nlohmann::ordered_json(*v.closed_on) : nullptr;
    (*jg)["force_closure"] = v.force_closure;
    (*jg)["epsilon"] = v.epsilon;
    (*jg)["outcome"] = v.outcome;
    (*jg)["contacts"] = v.contacts;
  });
}

}  // namespace pipeline
