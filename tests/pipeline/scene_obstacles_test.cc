// The helpers of a cloud's plan: the obstacle cells (the table's own cells are dropped: the table
// box stands for them), and the collision trees of a scene's meshes, built once and shared by every
// target's grasp scene.

#include "pipeline/scene_obstacles.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "hand/hand_model.h"
#include "model/shapes.h"
#include "pipeline/grasp_scene.h"
#include "pipeline/plan_scene.h"
#include "planning/planner.h"

namespace {

model::SceneObject Object(const std::string& name, model::Shape shape, double x, double z) {
  model::SceneObject o;
  o.name = name;
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(x, 0, z);
  o.primitives.push_back(model::Primitive{"body", shape, X, std::nullopt, std::nullopt});
  return o;
}

// A can and a box 15 cm apart on a table.
model::Scene TwoObjectsOnATable() {
  model::Scene s;
  s.objects.push_back(Object("can", model::Cylinder(0.035, 0.12), 0.0, 0.06));
  s.objects.push_back(Object("box", model::Box(0.06, 0.05, 0.1), 0.15, 0.05));
  s.obstacles.push_back(Object("table", model::Box(0.8, 0.8, 0.02), 0.0, -0.01));
  return s;
}

TEST(AttachCollisionMeshesTest, EachMeshIsBuiltOnceAndSharedBetweenTheTargets) {
  const model::Scene scene = TwoObjectsOnATable();
  const std::vector<int> targets = {0, 1};
  std::vector<planning::GraspScene> scenes;
  for (int t : targets) scenes.push_back(pipeline::MakeGraspScene(scene, scene.objects[t]));
  pipeline::AttachCollisionMeshes(scene, targets, &scenes, nullptr, 2);
  // MakeGraspScene's order: the other objects, then the obstacles.
  ASSERT_NE(scenes[0].object_built, nullptr);
  ASSERT_EQ(scenes[0].obstacles_built.size(), 2u);
  ASSERT_EQ(scenes[1].obstacles_built.size(), 2u);
  EXPECT_EQ(scenes[0].object_built, scenes[1].obstacles_built[0]);        // the can
  EXPECT_EQ(scenes[1].object_built, scenes[0].obstacles_built[0]);        // the box
  EXPECT_EQ(scenes[0].obstacles_built[1], scenes[1].obstacles_built[1]);  // the table
  EXPECT_NE(scenes[0].object_built, scenes[1].object_built);

  std::vector<planning::GraspScene> one_short(1);
  EXPECT_THROW(pipeline::AttachCollisionMeshes(scene, targets, &one_short, nullptr, 1),
               std::invalid_argument);
}

TEST(AttachCollisionMeshesTest, SharedTreesPlanExactlyAsTreesBuiltPerTester) {
  const model::Scene scene = TwoObjectsOnATable();
  const hand::HandModel hand = hand::HandModel::Load(hand::BundledHandDir());
  planning::PlannerOptions options;
  options.threads = 2;
  const planning::GraspScene own = pipeline::MakeGraspScene(scene, scene.objects[0]);
  std::vector<planning::GraspScene> shared = {own};
  pipeline::AttachCollisionMeshes(scene, {0}, &shared, nullptr, 2);
  const planning::ObjectPlan a = pipeline::PlanOne(scene.objects[0], own, hand, options);
  const planning::ObjectPlan b = pipeline::PlanOne(scene.objects[0], shared[0], hand, options);
  ASSERT_GT(a.stats.force_closure, 0);
  ASSERT_EQ(a.ranked.size(), b.ranked.size());
  EXPECT_EQ(a.stats.force_closure, b.stats.force_closure);
  for (size_t i = 0; i < a.ranked.size(); ++i) {
    EXPECT_EQ(a.ranked[i].outcome, b.ranked[i].outcome) << "rank " << i + 1;
    EXPECT_EQ(a.ranked[i].quality.epsilon, b.ranked[i].quality.epsilon) << "rank " << i + 1;
    EXPECT_TRUE(a.ranked[i].X_WH.isApprox(b.ranked[i].X_WH, 0)) << "rank " << i + 1;
  }
}

// The can, the box and the table 80 cm in front of the sensor, and a cloud of their tessellations'
// vertices labelled as a fit labels them.
struct SceneWithCloud {
  model::Scene scene;
  perception::PointCloud cloud;
  std::vector<int> labels;
  SceneWithCloud() {
    scene.objects.push_back(Object("can", model::Cylinder(0.035, 0.12), 0.0, 0.86));
    scene.objects.push_back(Object("box", model::Box(0.06, 0.05, 0.1), 0.15, 0.85));
    scene.obstacles.push_back(Object("table", model::Box(0.8, 0.8, 0.02), 0.0, 0.79));
    auto add = [&](const model::SceneObject& o, int label) {
      const model::Primitive& p = o.primitives[0];
      for (const auto& v : model::Tessellate(p.shape, 48).vertices) {
        cloud.points.push_back((p.X_WP * v).cast<float>());
        labels.push_back(label);
      }
    };
    add(scene.objects[0], 0);
    add(scene.objects[1], 1);
    add(scene.obstacles[0], perception::kSupportOwner);
  }
};

// A can resting on a box: its support is the box's top face under the can; the box's, and an
// object whose rests_on names nothing, the table's top.
TEST(SupportOfTest, AnObjectRestingOnABoxStandsOnTheBoxTop) {
  const auto at = [](double x, double y, double z, double yaw) {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    X.translation() = Eigen::Vector3d(x, y, z);
    return X;
  };
  model::Scene scene;
  model::SceneObject table{"table", "wood", "", std::nullopt, {}, ""};
  table.primitives.push_back({"top", model::Box(1, 1, 0.02), at(0, 0, -0.01, 0), {}, {}});
  scene.obstacles.push_back(table);
  model::SceneObject box{"box", "wood", "", std::nullopt, {}, ""};
  box.primitives.push_back({"body", model::Box(0.2, 0.1, 0.05), at(0, 0, 0.025, 0.4), {}, {}});
  model::SceneObject can{"can", "metal", "", std::nullopt, {}, "box"};
  can.primitives.push_back({"body", model::Cylinder(0.03, 0.1), at(0.02, 0.01, 0.1, 0), {}, {}});
  scene.objects = {box, can};
  const auto under_can = pipeline::SupportOf(scene, scene.objects[1]);
  ASSERT_TRUE(under_can.has_value());
  EXPECT_TRUE(under_can->nhat_W.isApprox(Eigen::Vector3d::UnitZ(), 1e-12));
  EXPECT_NEAR(under_can->p_W.z(), 0.05, 1e-9) << "the box's top";
  EXPECT_NEAR(under_can->p_W.x(), 0.02, 1e-9) << "under the can";
  EXPECT_NEAR(under_can->p_W.y(), 0.01, 1e-9);
  const auto under_box = pipeline::SupportOf(scene, scene.objects[0]);
  ASSERT_TRUE(under_box.has_value());
  EXPECT_NEAR(under_box->p_W.z(), 0, 1e-9) << "the table's top";
  scene.objects[1].rests_on = "stool";
  EXPECT_NEAR(pipeline::SupportOf(scene, scene.objects[1])->p_W.z(), 0, 1e-9);
  scene.obstacles.clear();
  scene.objects[1].rests_on = "box";
  EXPECT_FALSE(pipeline::SupportOf(scene, scene.objects[1]).has_value()) << "no table";
}

TEST(BuildSceneObstaclesTest, GivesWhatTheStepsGiveOnAnyThreadCount) {
  const SceneWithCloud f;
  const std::vector<int> targets = {0, 1};
  auto scenes = [&] {
    std::vector<planning::GraspScene> s;
    for (int t : targets) s.push_back(pipeline::MakeGraspScene(f.scene, f.scene.objects[t]));
    return s;
  };
  // The steps one after the other.
  std::vector<planning::GraspScene> stepwise = scenes();
  const perception::SceneObstacleMap map(f.cloud, f.labels, perception::ObstacleMapOptions{});
  std::vector<perception::ObstacleMapResult> maps;
  for (size_t i = 0; i < targets.size(); ++i) {
    maps.push_back(map.For(
        targets[i], pipeline::RegionOfInterest(stepwise[i], pipeline::kDefaultRoiMargin), false));
  }
  const auto table = pipeline::SupportOf(f.scene);
  pipeline::AttachObstacleVoxels(&maps, &stepwise, table, 1);
  pipeline::AttachCollisionMeshes(f.scene, targets, &stepwise, nullptr, 1);
  for (int threads : {1, 2, 5}) {
    std::vector<planning::GraspScene> tasks = scenes();
    const pipeline::SceneObstacles o =
        pipeline::BuildSceneObstacles(f.cloud, f.labels, f.scene, targets, {},
                                      pipeline::kDefaultRoiMargin, table, &tasks, nullptr, threads);
    ASSERT_TRUE(o.scene_map.has_value());
    ASSERT_EQ(o.maps.size(), 2u);
    for (size_t i = 0; i < targets.size(); ++i) {
      EXPECT_EQ(o.maps[i].message, maps[i].message) << threads;
      EXPECT_EQ(tasks[i].obstacle_voxels_W.centers_W, stepwise[i].obstacle_voxels_W.centers_W);
      ASSERT_NE(tasks[i].obstacle_voxels_built, nullptr);
      ASSERT_NE(tasks[i].object_built, nullptr);
      EXPECT_EQ(tasks[i].obstacles_built.size(), 2u);  // the other object and the table
    }
    EXPECT_GT(tasks[0].obstacle_voxels_W.centers_W.size(), 100u);
    EXPECT_EQ(tasks[0].object_built, tasks[1].obstacles_built[0]);  // the can's tree, shared
  }
  std::vector<planning::GraspScene> one_short(1);
  EXPECT_THROW(
      pipeline::BuildSceneObstacles(f.cloud, f.labels, f.scene, targets, {},
                                    pipeline::kDefaultRoiMargin, table, &one_short, nullptr, 2),
      std::invalid_argument);
}

}  // namespace

namespace pipeline {
namespace {

// A table tilted 20° about x, its top through (0, 0, 0.7); cells along its normal at `heights`.
struct TiltedTable {
  planning::SupportPlane plane;
  model::OccupiedVoxels cells;
  TiltedTable(const std::vector<double>& heights) {
    plane.p_W = Eigen::Vector3d(0, 0, 0.7);
    plane.nhat_W = Eigen::Vector3d(0, -std::sin(20 * M_PI / 180), std::cos(20 * M_PI / 180));
    const Eigen::Vector3d along(1, 0, 0);  // in the plane
    for (size_t i = 0; i < heights.size(); ++i) {
      cells.centers_W.push_back(plane.p_W + 0.01 * static_cast<double>(i) * along +
                                heights[i] * plane.nhat_W);
    }
  }
};

TEST(SceneObstaclesTest, DropTableCellsKeepsOnlyTheCellsACentimetreOrMoreAboveTheTable) {
  TiltedTable t({-0.012, -0.002, 0.0, 0.004, 0.0099, 0.0101, 0.03, 0.2});
  const std::vector<Eigen::Vector3d> above{t.cells.centers_W[5], t.cells.centers_W[6],
                                           t.cells.centers_W[7]};
  EXPECT_EQ(DropTableCells(t.plane, kTableCellsHeight, &t.cells), 5);
  EXPECT_EQ(t.cells.centers_W, above);  // in their order
  EXPECT_EQ(DropTableCells(t.plane, kTableCellsHeight, &t.cells), 0);
}

TEST(SceneObstaclesTest, AttachObstacleVoxelsDropsTheTableCellsOnlyWhenThereIsATable) {
  for (const bool table : {false, true}) {
    TiltedTable t({0.002, 0.004, 0.05});
    std::vector<perception::ObstacleMapResult> maps(1);
    maps[0].voxels_C = t.cells;
    std::vector<planning::GraspScene> scenes(1);
    AttachObstacleVoxels(&maps, &scenes, table ? std::optional(t.plane) : std::nullopt, 2);
    EXPECT_EQ(scenes[0].obstacle_voxels_W.size(), table ? 1u : 3u);
    EXPECT_TRUE(scenes[0].obstacle_voxels_built);
    if (table) {
      EXPECT_NE(maps[0].message.find("2 of the table's cells dropped"), std::string::npos);
    }
  }
  std::vector<perception::ObstacleMapResult> maps(2);
  std::vector<planning::GraspScene> scenes(1);
  EXPECT_THROW(AttachObstacleVoxels(&maps, &scenes, std::nullopt, 1), std::invalid_argument);
}

}  // namespace
}  // namespace pipeline
