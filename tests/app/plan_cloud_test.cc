// plan CLOUD's helpers: the collision trees of a scene's meshes, built once and shared by every
// target's grasp scene.

#include "app/plan_cloud.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

#include "app/plan_common.h"
#include "hand/hand_model.h"
#include "model/shapes.h"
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
  for (int t : targets) scenes.push_back(app::MakeGraspScene(scene, scene.objects[t]));
  app::AttachCollisionMeshes(scene, targets, &scenes, nullptr, 2);
  // MakeGraspScene's order: the other objects, then the obstacles.
  ASSERT_NE(scenes[0].object_built, nullptr);
  ASSERT_EQ(scenes[0].obstacles_built.size(), 2u);
  ASSERT_EQ(scenes[1].obstacles_built.size(), 2u);
  EXPECT_EQ(scenes[0].object_built, scenes[1].obstacles_built[0]);  // the can
  EXPECT_EQ(scenes[1].object_built, scenes[0].obstacles_built[0]);  // the box
  EXPECT_EQ(scenes[0].obstacles_built[1], scenes[1].obstacles_built[1]);  // the table
  EXPECT_NE(scenes[0].object_built, scenes[1].object_built);

  std::vector<planning::GraspScene> one_short(1);
  EXPECT_THROW(app::AttachCollisionMeshes(scene, targets, &one_short, nullptr, 1),
               std::invalid_argument);
}

TEST(AttachCollisionMeshesTest, SharedTreesPlanExactlyAsTreesBuiltPerTester) {
  const model::Scene scene = TwoObjectsOnATable();
  const hand::HandModel hand = hand::HandModel::Load(hand::BundledHandDir());
  planning::PlannerOptions options;
  options.threads = 2;
  const planning::GraspScene own = app::MakeGraspScene(scene, scene.objects[0]);
  std::vector<planning::GraspScene> shared = {own};
  app::AttachCollisionMeshes(scene, {0}, &shared, nullptr, 2);
  const planning::ObjectPlan a = app::PlanOne(scene.objects[0], own, hand, options);
  const planning::ObjectPlan b = app::PlanOne(scene.objects[0], shared[0], hand, options);
  ASSERT_GT(a.stats.force_closure, 0);
  ASSERT_EQ(a.ranked.size(), b.ranked.size());
  EXPECT_EQ(a.stats.force_closure, b.stats.force_closure);
  for (size_t i = 0; i < a.ranked.size(); ++i) {
    EXPECT_EQ(a.ranked[i].outcome, b.ranked[i].outcome) << "rank " << i + 1;
    EXPECT_EQ(a.ranked[i].quality.epsilon, b.ranked[i].quality.epsilon) << "rank " << i + 1;
    EXPECT_TRUE(a.ranked[i].X_WH.isApprox(b.ranked[i].X_WH, 0)) << "rank " << i + 1;
  }
}

}  // namespace
