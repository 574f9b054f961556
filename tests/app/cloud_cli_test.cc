// `primgrasp fit` and `primgrasp plan CLOUD` end to end, on a scene from the project's generator
// and on the recorded clouds in ../shared/data/clouds.

#include <algorithm>
#include <filesystem>
#include <string>
#include <tuple>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "hand/hand_model.h"
#include "model/scene.h"
#include "perception/obstacle_map.h"
#include "tests/common/cli_runner.h"
#include "tests/common/test_util.h"

namespace {

namespace fs = std::filesystem;
using CloudCliTest = testing_util::CliTest;

// How far (m) the closed hand of each grasp reaches below the top face of the table box of
// `scene` (0 when no vertex of its collision meshes is below it). The box's +z is the plane's
// normal, toward the objects.
double DeepestBelowTable(const nlohmann::json& grasps, const model::Scene& scene) {
  const model::SceneObject* table = nullptr;
  for (const auto& o : scene.obstacles) table = o.name == "table" ? &o : table;
  EXPECT_NE(table, nullptr);
  if (!table) return 1;
  const model::Primitive& top = table->primitives.at(0);
  const Eigen::Vector3d n = top.X_WP.linear().col(2);
  const Eigen::Vector3d p_top =
      top.X_WP.translation() + 0.5 * std::get<model::Box>(top.shape).size().z() * n;
  const hand::HandModel hand = hand::HandModel::Load(hand::BundledHandDir());
  double deepest = 0;
  for (const auto& o : grasps["objects"]) {
    for (const auto& g : o["grasps"]) {
      hand::HandState s = hand::StateFromDofs(hand, Eigen::VectorXd::Zero(hand.dofs().size()));
      for (const auto& [joint, value] : g["joints"].items()) {
        s.q[hand.JointIndex(joint)] = value.get<double>();
      }
      const auto& p = g["pose"]["position"];
      const auto& q = g["pose"]["orientation"];
      Eigen::Isometry3d X_WH = Eigen::Isometry3d::Identity();
      X_WH.linear() = Eigen::Quaterniond(q[3].get<double>(), q[0].get<double>(),
                                         q[1].get<double>(), q[2].get<double>())
                          .normalized()
                          .toRotationMatrix();
      X_WH.translation() = Eigen::Vector3d(p[0], p[1], p[2]);
      for (const auto& v : hand::PosedHandMesh(hand, s).Transformed(X_WH).vertices) {
        deepest = std::max(deepest, -n.dot(v - p_top));
      }
    }
  }
  return deepest;
}

// Robust ranking (the default): each force-closure grasp of a plan from a cloud is checked on the
// primitives (every grasp when none of those holds there too) and ranked by the check's force
// closure, the weight (not known for the Barrett hand: `holds_weight` null), the bare check's, the
// check's clearance, its critical contacts (fewer first), then the worse epsilon; the leading
// grasps (up to 5 holding on the check, bare and clear alike) then by how many shifted starts hold
// (more first); the fields are added, the contract's are all there. With a table: no start pose
// comes from below it, and the support rules are there.
void ExpectRobustRankingAndStartsFromAbove(const nlohmann::json& grasps,
                                           const model::Scene& fitted) {
  int support_rules = 0;
  Eigen::Vector3d up = Eigen::Vector3d::Zero();  // the table box's +z, toward the objects
  for (const auto& o : fitted.obstacles) {
    if (o.name == "table") up = o.primitives.at(0).X_WP.linear().col(2);
  }
  const bool table = up.norm() > 0.5;
  for (const auto& o : grasps["objects"]) {
    EXPECT_EQ(o["checked_on"], "primitives");
    bool agree = false;  // some grasp holds on both models
    for (const auto& g : o["grasps"]) agree |= g["robust_epsilon"].get<double>() > 0;
    // The leading grasps: those the shifted starts reorder.
    const auto& list = o["grasps"];
    size_t leaders = 0;
    auto bare = [&](size_t i) { return list[i]["check"]["bare_force_closure"].get<bool>(); };
    // Clearance orders only the grasps that hold on the check.
    auto clear = [&](size_t i) {
      return list[i]["check"]["clear"].get<bool>() ||
             !list[i]["check"]["force_closure"].get<bool>();
    };
    while (leaders < std::min<size_t>(5, list.size()) && list[leaders]["check"].is_object() &&
           list[leaders]["check"]["force_closure"].get<bool>() && bare(leaders) == bare(0) &&
           clear(leaders) == clear(0)) {
      ++leaders;
    }
    // (holds, holds bare, clear, -critical, robust); over the leaders, the least of theirs.
    using Key = std::tuple<bool, bool, bool, int, double>;
    Key previous{true, true, true, 0, 1e9};
    for (size_t i = 0; i < list.size(); ++i) {
      const auto& g = list[i];
      if (g["check"].is_object()) {
        const int shifted = g["check"]["shifted_holds"].get<int>();
        EXPECT_TRUE(shifted >= 0 && shifted <= 4) << shifted;
        if (i >= leaders || leaders < 2) {
          EXPECT_EQ(shifted, 0) << "rank " << i + 1;
        }
        if (i > 0 && i < leaders) {
          EXPECT_LE(shifted, list[i - 1]["check"]["shifted_holds"].get<int>()) << "rank " << i + 1;
        }
      }
      for (const char* field : {"rank", "epsilon", "volume", "force_closure", "primitive", "rule",
                                "preshape", "start_pose", "pose", "dofs", "joints", "contacts",
                                "weakest", "backoffs"}) {
        EXPECT_TRUE(g.contains(field)) << field;
      }
      const double robust = g["robust_epsilon"].get<double>();
      EXPECT_LE(robust, g["epsilon"].get<double>());
      if (g["force_closure"].get<bool>() || !agree) {
        ASSERT_TRUE(g["check"].is_object());
        EXPECT_LE(robust, g["check"]["epsilon"].get<double>());
        const Key key{g["check"]["force_closure"].get<bool>(), bare(i), clear(i),
                      -g["check"]["critical_contacts"].get<int>(), robust};
        if (i < leaders) {
          previous = i == 0 ? key : std::min(previous, key);
        } else {
          EXPECT_LE(key, previous) << "rank " << i + 1;
          previous = key;
        }
      } else {
        EXPECT_TRUE(g["check"].is_null());
        EXPECT_EQ(robust, 0);
        const Key key{false, false, false, 0, 0};
        EXPECT_LE(key, previous);
        previous = key;
      }
      support_rules += g["rule"].get<std::string>().rfind("support_", 0) == 0;
      const auto& q = g["start_pose"]["orientation"];
      const Eigen::Vector3d z_H = Eigen::Quaterniond(q[3].get<double>(), q[0].get<double>(),
                                                     q[1].get<double>(), q[2].get<double>())
                                      .normalized()
                                      .toRotationMatrix()
                                      .col(2);
      if (table) {
        EXPECT_LE(up.dot(z_H), std::sin(10 * M_PI / 180)) << g["rule"];
      }
    }
  }
  if (table) {
    EXPECT_GT(support_rules, 0);
  }
}

TEST_F(CloudCliTest, PlanOnAGeneratedSceneWritesEverythingAndNoGraspGoesThroughTheTable) {
  ASSERT_EQ(Primgrasp("generate --seed 11 --objects 2 --out scene").exit_code, 0);
  const auto r =
      Primgrasp("plan scene/cloud.pcd --out out --threads 2 --reproducible --no-volume --top 3");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("F-C found"), std::string::npos);
  const auto grasps = nlohmann::json::parse(ReadText(dir_ / "out/grasps.json"));
  EXPECT_EQ(grasps["frame"], "sensor");
  EXPECT_EQ(grasps["source"], "scene/cloud.pcd");
  const model::Scene fitted = model::LoadScene((dir_ / "out/scene.yaml").string());
  EXPECT_EQ(fitted.frame, "sensor");
  ASSERT_EQ(grasps["objects"].size(), fitted.objects.size());
  ASSERT_GE(fitted.objects.size(), 1u);
  int force_closure = 0;
  for (const auto& o : fitted.objects) {
    EXPECT_TRUE(fs::exists(dir_ / "out" / (o.name + ".ply"))) << o.name;
    EXPECT_EQ(o.mesh_path, fs::absolute(dir_ / "out" / (o.name + ".ply")).lexically_normal());
  }
  for (const auto& o : grasps["objects"]) force_closure += o["stats"]["force_closure"].get<int>();
  EXPECT_GT(force_closure, 0);
  ExpectRobustRankingAndStartsFromAbove(grasps, fitted);
  EXPECT_GT(fs::file_size(dir_ / "out/fit.png"), 1000u);
  EXPECT_GT(fs::file_size(dir_ / "out/object_1_best.png"), 1000u);
  // The octree reads back, and holds the table.
  EXPECT_GT(perception::LoadObstacleVoxels((dir_ / "out/obstacles.bt").string()).size(), 1000u);
  // The table is a box in the scene and voxels in the octree: the closed hands stay above it
  // (the octree's cells are 5 mm, centred on the table's points: the hand can touch them).
  EXPECT_LT(DeepestBelowTable(grasps, fitted), 1e-3);

  // The same plan on one thread is byte-identical.
  ASSERT_EQ(Primgrasp("plan scene/cloud.pcd --out one --threads 1 --reproducible --no-volume "
                      "--no-pictures")
                .exit_code,
            0);
  EXPECT_EQ(ReadText(dir_ / "one/grasps.json"), ReadText(dir_ / "out/grasps.json"));
}

TEST_F(CloudCliTest, FitPrintsOrWritesTheSceneAndBadCloudsNameTheFile) {
  ASSERT_EQ(Primgrasp("generate --seed 4 --objects 1 --out scene").exit_code, 0);
  const auto printed = Primgrasp("fit scene/cloud.pcd");
  ASSERT_EQ(printed.exit_code, 0) << printed.err;
  Write("printed.yaml", printed.out);
  const model::Scene s = model::LoadScene((dir_ / "printed.yaml").string());
  EXPECT_EQ(s.frame, "sensor");
  ASSERT_EQ(s.objects.size(), 1u);
  ASSERT_FALSE(s.objects[0].primitives.empty());
  EXPECT_TRUE(s.objects[0].primitives[0].inliers.has_value());
  EXPECT_TRUE(s.objects[0].primitives[0].rms.has_value());
  ASSERT_EQ(s.obstacles.size(), 1u);
  EXPECT_EQ(s.obstacles[0].name, "table");
  const auto written = Primgrasp("fit scene/cloud.pcd -o fitted.yaml");
  ASSERT_EQ(written.exit_code, 0) << written.err;
  EXPECT_EQ(ReadText(dir_ / "fitted.yaml"), printed.out);  // deterministic
  const auto one = Primgrasp("fit scene/cloud.pcd --threads 1");
  ASSERT_EQ(one.exit_code, 0) << one.err;
  EXPECT_EQ(one.out, printed.out);  // the same on one thread as on all cores

  Write("garbled.pcd", "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4\n");
  for (const std::string bad : {"missing.pcd", "garbled.pcd"}) {
    const auto r = Primgrasp("plan " + bad + " --out bad");
    EXPECT_NE(r.exit_code, 0);
    EXPECT_NE(r.err.find(bad), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir_ / "bad/grasps.json"));
    EXPECT_NE(Primgrasp("fit " + bad + " -o bad.yaml").exit_code, 0);
    EXPECT_FALSE(fs::exists(dir_ / "bad.yaml"));
  }
  const auto units = Primgrasp("fit scene/cloud.pcd --units inch");
  EXPECT_NE(units.exit_code, 0);
  EXPECT_NE(units.err.find("--units"), std::string::npos) << units.err;
  // Bad numbers name the option the user gave and the value, for fit and plan alike.
  for (const std::string command : {"fit scene/cloud.pcd", "plan scene/cloud.pcd --out bad"}) {
    for (const std::string option : {"--voxel-size", "--max-range"}) {
      const auto r = Primgrasp(command + " " + option + " -1");
      EXPECT_NE(r.exit_code, 0) << command << " " << option;
      EXPECT_NE(r.err.find(option + ": "), std::string::npos) << r.err;
      EXPECT_NE(r.err.find("-1"), std::string::npos) << r.err;
    }
    const auto up = Primgrasp(command + " --up 0 0 0");
    EXPECT_NE(up.err.find("--up: "), std::string::npos) << up.err;
  }
  EXPECT_FALSE(fs::exists(dir_ / "bad/grasps.json"));
}

class RecordedCloudPlan : public CloudCliTest,
                          public ::testing::WithParamInterface<std::string> {};

// Every recorded cloud plans; each with a table has it as an obstacle, and no closed hand reaches
// below its top.
TEST_P(RecordedCloudPlan, PlansAndNoHandGoesThroughTheTable) {
  const fs::path cloud = testing_util::SharedCloudPath(GetParam());
  SKIP_IF_SHARED_ABSENT(cloud.string());
  const auto r = Primgrasp("plan '" + cloud.string() + "' --out out --no-pictures --no-volume");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto grasps = nlohmann::json::parse(ReadText(dir_ / "out/grasps.json"));
  const model::Scene fitted = model::LoadScene((dir_ / "out/scene.yaml").string());
  ASSERT_GE(grasps["objects"].size(), 1u);
  int force_closure = 0;
  for (const auto& o : grasps["objects"]) force_closure += o["stats"]["force_closure"].get<int>();
  EXPECT_GT(force_closure, 0);
  ExpectRobustRankingAndStartsFromAbove(grasps, fitted);
  if (GetParam().rfind("gpd_krylon", 0) == 0) {
    EXPECT_TRUE(fitted.obstacles.empty());  // a single scanned object: no table
  } else {
    EXPECT_LT(DeepestBelowTable(grasps, fitted), 1e-3);
  }
}

INSTANTIATE_TEST_SUITE_P(Clouds, RecordedCloudPlan,
                         ::testing::Values("pcl_table_scene_mug_stereo_textured.pcd",
                                           "mosd_learn33_cylinders.pcd",
                                           "mosd_learn10_boxes.pcd", "gpd_krylon_spray_can.pcd"));

}  // namespace
