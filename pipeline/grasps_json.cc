#include "pipeline/grasps_json.h"

#include <cmath>

#include "model/pose.h"

namespace pipeline {
namespace {

// Rounds away the last bits of noise so that files are stable to read and diff (0.1 µm, 1e-12).
double Clean(double v, double quantum) { return std::round(v / quantum) * quantum; }
// Clean(v, quantum), or null when v is not finite (a quantity that is not known).
nlohmann::ordered_json FiniteOrNull(double v, double quantum) {
  return std::isfinite(v) ? nlohmann::ordered_json(Clean(v, quantum)) : nlohmann::ordered_json();
}
nlohmann::ordered_json CleanVec(const Eigen::Vector3d& v, double quantum) {
  return {Clean(v.x(), quantum), Clean(v.y(), quantum), Clean(v.z(), quantum)};
}

}  // namespace

nlohmann::ordered_json PoseJson(const Eigen::Isometry3d& X) {
  const auto q = model::QuaternionXyzw(X.linear());
  nlohmann::ordered_json j;
  j["position"] = CleanVec(X.translation(), 1e-9);
  j["orientation"] = {Clean(q[0], 1e-12), Clean(q[1], 1e-12), Clean(q[2], 1e-12),
                      Clean(q[3], 1e-12)};
  return j;
}

nlohmann::ordered_json GraspsJson(const GraspsFileInfo& info,
                                  const std::vector<planning::ObjectPlan>& plans,
                                  const hand::HandModel& hand) {
  nlohmann::ordered_json root;
  root["format"] = "primgrasp-grasps-1";
  root["source"] = info.source;
  root["hand"] = info.hand;
  root["frame"] = info.frame;
  root["seed"] = info.seed;
  if (info.arm) {
    root["arm"] = {{"model", info.arm->model},
                   {"base", PoseJson(info.arm->X_WB)},
                   {"tool", PoseJson(info.arm->X_FH)}};
  }
  root["objects"] = nlohmann::ordered_json::array();
  for (const auto& plan : plans) {
    nlohmann::ordered_json o;
    o["name"] = plan.object;
    nlohmann::ordered_json stats;
    stats["generated"] = plan.stats.generated;
    stats["tested"] = plan.stats.tested;
    stats["evaluated"] = plan.stats.evaluated;
    stats["force_closure"] = plan.stats.force_closure;
    stats["seconds"] = info.reproducible ? 0.0 : Clean(plan.stats.seconds, 1e-6);
    nlohmann::ordered_json discarded;
    // The contract's order first, then any reason a later stage adds.
    for (const char* reason : {"collision_at_start", "no_contact", "blocked"}) {
      const auto it = plan.stats.discarded.find(reason);
      discarded[reason] = it == plan.stats.discarded.end() ? 0 : it->second;
    }
    for (const auto& [reason, count] : plan.stats.discarded) {
      if (!discarded.contains(reason)) discarded[reason] = count;
    }
    stats["discarded"] = discarded;
    o["stats"] = stats;
    o["graspable"] = plan.graspable;
    if (!plan.graspable) o["reason"] = plan.reason;
    o["weight"] = Clean(plan.weight, 1e-9);
    o["grip"] = FiniteOrNull(plan.grip, 1e-9);
    o["up"] = plan.up_W ? CleanVec(*plan.up_W, 1e-12) : nlohmann::ordered_json();
    if (!plan.checks.empty()) o["checked_on"] = plan.checked_on;
    o["grasps"] = nlohmann::ordered_json::array();
    int rank = 1;
    for (size_t i = 0; i < plan.ranked.size(); ++i) {
      const auto& g = plan.ranked[i];
      nlohmann::ordered_json j;
      j["rank"] = rank++;
      j["epsilon"] = Clean(g.quality.epsilon, 1e-12);
      j["volume"] = Clean(g.quality.volume, 1e-15);
      j["force_closure"] = g.quality.force_closure;
      j["lift"] = plan.up_W ? nlohmann::ordered_json(Clean(g.quality.lift, 1e-12))
                            : nlohmann::ordered_json();
      j["holds_weight"] = planning::WeightKnown(plan)
                              ? nlohmann::ordered_json(planning::HoldsWeight(plan, g.quality))
                              : nlohmann::ordered_json();
      j["primitive"] = g.candidate.primitive;
      j["rule"] = g.candidate.rule;
      j["preshape"] = g.candidate.preshape;
      // A parallel jaw's opening at the start (pinch rules); other grasps open to the preshape.
      if (g.candidate.opening > 0) j["opening"] = g.candidate.opening;
      j["start_pose"] = PoseJson(g.candidate.X_WH_start);
      j["pose"] = PoseJson(g.X_WH);
      nlohmann::ordered_json dofs = nlohmann::ordered_json::array();
      for (int d = 0; d < g.dofs.size(); ++d) dofs.push_back(Clean(g.dofs[d], 1e-12));
      j["dofs"] = dofs;
      nlohmann::ordered_json joints;
      for (size_t k = 0; k < hand.joints().size(); ++k) {
        if (hand.joints()[k].type == hand::Joint::Type::kFixed) continue;
        joints[hand.joints()[k].name] = Clean(g.closed.q[k], 1e-12);
      }
      j["joints"] = joints;
      j["contacts"] = nlohmann::ordered_json::array();
      for (const auto& c : g.contacts) {
        nlohmann::ordered_json cj;
        cj["link"] = c.link;
        cj["position"] = CleanVec(c.contact.p_W, 1e-9);
        cj["normal"] = CleanVec(c.contact.nhat_W, 1e-12);
        cj["friction"] = c.contact.friction;
        j["contacts"].push_back(cj);
      }
      j["wrench_contacts"] = g.quality.wrench_contacts;
      j["weakest"] = nlohmann::ordered_json::array();
      for (int k = 0; k < 6; ++k) j["weakest"].push_back(Clean(g.quality.weakest[k], 1e-12));
      j["backoffs"] = g.backoffs;
      if (info.arm) {
        j["arm_joints"] = nlohmann::ordered_json::array();
        for (int k = 0; k < g.arm_joints.size(); ++k) {
          j["arm_joints"].push_back(Clean(g.arm_joints[k], 1e-12));
        }
      }
      if (i < plan.checks.size()) {
        const planning::CrossCheck& c = plan.checks[i];
        j["robust_epsilon"] = Clean(c.robust_epsilon, 1e-12);
        j["holding_friction"] = FiniteOrNull(c.holding_friction, 1e-12);
        if (c.tested) {
          j["check"] = {{"outcome", planning::OutcomeName(c.outcome)},
                        {"force_closure", c.quality.force_closure},
                        {"epsilon", Clean(c.quality.epsilon, 1e-12)}};
          j["check"]["holding_friction"] = FiniteOrNull(c.check_friction, 1e-12);
          j["check"]["critical_contacts"] = c.critical_contacts;
          j["check"]["bare_force_closure"] = c.bare_force_closure;
          j["check"]["clear"] = c.clear;
          j["check"]["shifted_holds"] = c.shifted_holds;
        } else {
          j["check"] = nullptr;
        }
      }
      o["grasps"].push_back(j);
    }
    root["objects"].push_back(o);
  }
  return root;
}

std::string GraspsJsonText(const model::Scene& scene, const std::string& source, unsigned seed,
                           bool reproducible, const std::vector<planning::ObjectPlan>& plans,
                           const hand::HandModel& hand) {
  GraspsFileInfo info;
  info.source = source;
  info.hand = hand.name();
  info.frame = scene.frame;
  info.seed = seed;
  info.reproducible = reproducible;
  info.arm = scene.arm;
  return GraspsJson(info, plans, hand).dump(1) + "\n";
}

}  // namespace pipeline
