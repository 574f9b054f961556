// pipeline::PlanCloud as a library call: a cloud in memory plans as its file does, a sensor pose
// of identity changes nothing, and the result holds what `plan CLOUD` writes.

#include "pipeline/plan_cloud.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <limits>
#include <string>

#include "perception/load_cloud.h"
#include "pipeline/grasps_json.h"
#include "sim/pcd_writer.h"
#include "sim/scene_generator.h"
#include "tests/common/test_util.h"

namespace {

namespace fs = std::filesystem;

// A generated frame of one object written as cloud.pcd, and quick plan options.
class PlanCloudTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("primgrasp_plan_cloud_test_" +
            std::to_string(::testing::UnitTest::GetInstance()->current_test_info()->line()));
    fs::create_directories(dir_);
    sim::GeneratorOptions g;
    g.min_objects = g.max_objects = 1;
    cloud_path_ = (dir_ / "cloud.pcd").string();
    sim::WritePcd(sim::GenerateScene(g, 3).cloud, cloud_path_);
    options_.density = "coarse";
    options_.volume = false;
    options_.threads = 2;
    cloud_options_.mesh_dir = dir_.string();
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string Json(const pipeline::CloudPlan& r) const {
    return pipeline::GraspsJsonText(r.fit.scene, "cloud", 0, true, r.plans, hand_);
  }

  fs::path dir_;
  std::string cloud_path_;
  const hand::HandModel hand_ = pipeline::LoadHand("", "");
  pipeline::PlanOptions options_;
  pipeline::CloudPlanOptions cloud_options_;
};

TEST_F(PlanCloudTest, PointsInMemoryPlanAsTheirFileDoes) {
  const pipeline::CloudPlan from_file =
      pipeline::PlanCloud(cloud_path_, hand_, options_, cloud_options_);
  ASSERT_EQ(from_file.plans.size(), from_file.targets.size());
  ASSERT_FALSE(from_file.plans.empty());
  ASSERT_TRUE(from_file.obstacle_map.has_value());
  // The fit's message, then one line per target.
  EXPECT_EQ(from_file.messages.size(), 1 + from_file.targets.size());
  for (const auto& o : from_file.fit.scene.objects) {
    EXPECT_EQ(fs::path(o.mesh_path).parent_path(), fs::absolute(dir_)) << o.name;
    EXPECT_EQ(from_file.meshes.count(o.mesh_path), 1u) << o.name;
    EXPECT_FALSE(fs::exists(o.mesh_path)) << "PlanCloud writes no file";
  }

  const perception::PointCloud points = perception::LoadCloud(cloud_path_).cloud;
  const pipeline::CloudPlan from_points =
      pipeline::PlanCloud(points, hand_, options_, cloud_options_);
  EXPECT_EQ(Json(from_points), Json(from_file));
  const pipeline::CloudPlan with_identity =
      pipeline::PlanCloud(points, hand_, options_, cloud_options_, Eigen::Isometry3d::Identity());
  EXPECT_EQ(Json(with_identity), Json(from_file));
}

TEST_F(PlanCloudTest, TheMessageCallbackIsToldEachLineAsItsStepEnds) {
  std::vector<std::string> told;
  cloud_options_.message = [&](const std::string& line) { told.push_back(line); };
  const pipeline::CloudPlan r = pipeline::PlanCloud(cloud_path_, hand_, options_, cloud_options_);
  EXPECT_EQ(told, r.messages);
}

TEST_F(PlanCloudTest, BadInputThrowsNamingIt) {
  const perception::PointCloud points = perception::LoadCloud(cloud_path_).cloud;
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
  X_WC.translation().x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW_MESSAGE(pipeline::PlanCloud(points, hand_, options_, cloud_options_, X_WC, "cam"),
                       "cam: X_WC");
  // OctoMap keys 1e-9 m voxels only within 33 um of the origin: the map would hold no point.
  for (const double resolution :
       {-1.0, 0.0, 1e-9, 0.001, 5.0, std::numeric_limits<double>::quiet_NaN()}) {
    cloud_options_.octree_resolution = resolution;
    EXPECT_THROW_MESSAGE(pipeline::PlanCloud(cloud_path_, hand_, options_, cloud_options_),
                         "CloudPlanOptions: octree_resolution \\(--octree-resolution\\) must "
                         "be in \\[0\\.002, 0\\.05\\] m");
  }
  cloud_options_.octree_resolution = 0.005;
  cloud_options_.ranking = "best";
  EXPECT_THROW_MESSAGE(pipeline::PlanCloud(points, hand_, options_, cloud_options_),
                       "CloudPlanOptions: ranking must be \"robust\" or \"mesh\"; got \"best\"");
  cloud_options_.ranking = "robust";
  cloud_options_.ranking_without = "critical,size";
  EXPECT_THROW_MESSAGE(pipeline::PlanCloud(points, hand_, options_, cloud_options_),
                       "CloudPlanOptions: ranking_without: unknown key \"size\"");
  cloud_options_.ranking = "mesh";
  cloud_options_.ranking_without = "critical";
  EXPECT_THROW_MESSAGE(pipeline::PlanCloud(points, hand_, options_, cloud_options_),
                       "ranking_without is for ranking \"robust\"; got ranking \"mesh\"");
  cloud_options_.ranking = "robust";
  cloud_options_.ranking_without = "";
  options_.object = "nothing";
  EXPECT_THROW_MESSAGE(pipeline::PlanCloud(cloud_path_, hand_, options_, cloud_options_),
                       "no object named 'nothing'");
}

}  // namespace
