// `primgrasp plan` on the workbench worlds (the paper's Table II): with the Puma 560 carrying the
// hand, grasps the arm cannot reach are discarded, the others are unchanged, and each records
// joints that put the palm where grasps.json says.

#include <gtest/gtest.h>

#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "arm/arm_model.h"
#include "model/scene.h"
#include "tests/common/cli_runner.h"
#include "tests/common/test_util.h"

namespace {

using WorldPlanTest = testing_util::CliTest;

Eigen::Isometry3d PoseOf(const nlohmann::json& j) {
  const auto& p = j["position"];
  const auto& q = j["orientation"];
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::Quaterniond(q[3].get<double>(), q[0].get<double>(), q[1].get<double>(),
                                  q[2].get<double>())
                   .normalized()
                   .toRotationMatrix();
  X.translation() = Eigen::Vector3d(p[0].get<double>(), p[1].get<double>(), p[2].get<double>());
  return X;
}

// The evaluated grasps of the first object, keyed by their start pose as written.
std::map<std::string, nlohmann::json> ByStart(const nlohmann::json& plan) {
  std::map<std::string, nlohmann::json> out;
  for (const auto& g : plan["objects"][0]["grasps"]) out[g["start_pose"].dump()] = g;
  return out;
}

class WorkbenchPlan : public WorldPlanTest, public ::testing::WithParamInterface<std::string> {};

TEST_P(WorkbenchPlan, WithTheArmTheGraspsAreASubsetAndTheJointsReachThePalm) {
  const std::string world =
      std::string(PRIMGRASP_DATA_DIR) + "/worlds/workbench_" + GetParam() + ".yaml";
  model::Scene without = model::LoadScene(world);
  ASSERT_TRUE(without.arm.has_value());
  const model::ArmMount mount = *without.arm;
  without.arm.reset();
  model::WriteScene(without, (dir_ / "no_arm.yaml").string());

  const auto a = Primgrasp("plan '" + world + "' --out arm --no-pictures --no-volume --threads 2");
  ASSERT_EQ(a.exit_code, 0) << a.err;
  const auto b = Primgrasp("plan no_arm.yaml --out free --no-pictures --no-volume --threads 2");
  ASSERT_EQ(b.exit_code, 0) << b.err;
  const auto with_arm = nlohmann::json::parse(ReadText(dir_ / "arm/grasps.json"));
  const auto free = nlohmann::json::parse(ReadText(dir_ / "free/grasps.json"));

  // The header names the arm; the discard reasons count the unreachable grasps.
  EXPECT_EQ(with_arm["arm"]["model"], "puma560");
  EXPECT_FALSE(free.contains("arm"));
  const auto& st = with_arm["objects"][0]["stats"];
  EXPECT_GT(st["discarded"]["unreachable"].get<int>(), 0);
  EXPECT_EQ(st["tested"], free["objects"][0]["stats"]["tested"]);

  // Every grasp found with the arm is found without it, with the same result.
  const auto free_grasps = ByStart(free);
  int force_closure = 0;
  const arm::ArmModel puma = arm::ArmModel::Load(arm::BundledArmDir("puma560"));
  for (const auto& g : with_arm["objects"][0]["grasps"]) {
    const auto it = free_grasps.find(g["start_pose"].dump());
    ASSERT_NE(it, free_grasps.end()) << g.dump();
    EXPECT_EQ(g["epsilon"], it->second["epsilon"]);
    EXPECT_EQ(g["pose"], it->second["pose"]);
    force_closure += g["force_closure"].get<bool>();
    // base · FK(arm_joints) · tool is the palm pose.
    ASSERT_EQ(g["arm_joints"].size(), 6u);
    arm::JointVector q;
    for (int k = 0; k < 6; ++k) q[k] = g["arm_joints"][k].get<double>();
    EXPECT_TRUE(puma.WithinLimits(q));
    const Eigen::Isometry3d X_WH = mount.X_WB * puma.ForwardKinematics(q) * mount.X_FH;
    EXPECT_TRUE(testing_util::IsometryNear(X_WH, PoseOf(g["pose"]), 1e-8, 1e-8)) << g.dump();
  }
  EXPECT_EQ(force_closure, st["force_closure"].get<int>());
  EXPECT_LE(st["force_closure"].get<int>(),
            free["objects"][0]["stats"]["force_closure"].get<int>());
}

INSTANTIATE_TEST_SUITE_P(Worlds, WorkbenchPlan,
                         ::testing::Values("mug", "phone", "flask", "airplane"));

}  // namespace
