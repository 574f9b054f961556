// The planner with a parallel jaw (the bundled Franka hand): the pinch rules, closing both pads,
// and what does not fit the opening.

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>

#include "model/mesh.h"
#include "model/pose.h"
#include "planning/graspability.h"
#include "planning/planner.h"
#include "tests/common/test_util.h"

namespace planning {
namespace {

constexpr double kOpening = 0.08;  // the Franka hand's full opening (docs/hand.md)
constexpr double kTol = 1e-9;      // exact geometry: only rounding error

const hand::HandModel& Franka() {
  static const hand::HandModel* hand =
      new hand::HandModel(hand::HandModel::Load(std::string(PRIMGRASP_DATA_DIR) + "/hands/franka"));
  return *hand;
}

model::Primitive Make(const std::string& name, const model::Shape& shape,
                      const Eigen::Isometry3d& X_WP = Eigen::Isometry3d::Identity()) {
  return model::Primitive{name, shape, X_WP, std::nullopt, std::nullopt};
}

GenerationOptions JawOptions() {
  GenerationOptions o;
  o.jaw_opening = kOpening;
  return o;
}

GraspScene BoxScene(const Eigen::Vector3d& size) {
  GraspScene s;
  s.object_W = model::Tessellate(model::Box(size.x(), size.y(), size.z()));
  s.object_material = "plastic";
  s.torque_scale = size.norm() / 2;
  return s;
}

TEST(JawPlannerTest, FrankaSpanIsItsFullOpening) {
  EXPECT_NEAR(HandSpan(Franka()), kOpening, kTol);
  EXPECT_TRUE(Franka().parallel_jaw());
}

TEST(JawPlannerTest, BoxPinchesCloseAcrossOnlyTheFacesThatFitAndOpenToTheWidthPlusAMargin) {
  const Eigen::Vector3d size(0.2, 0.05, 0.03);
  const auto cs = GenerateGrasps(Make("b", model::Box(size.x(), size.y(), size.z())), JawOptions());
  ASSERT_FALSE(cs.empty());
  std::set<int> across;
  for (const auto& c : cs) {
    EXPECT_EQ(c.rule, "box_pinch");
    EXPECT_EQ(c.preshape, "open");
    // x_H, the line the pads close along, is a box axis whose width fits; the approach is
    // along another axis.
    const Eigen::Vector3d x = c.X_WH_start.linear().col(0), z = c.X_WH_start.linear().col(2);
    int i = 0;
    x.cwiseAbs().maxCoeff(&i);
    EXPECT_NEAR(std::abs(x[i]), 1.0, kTol);
    EXPECT_LE(size[i], kOpening);
    EXPECT_NEAR(std::abs(z[i]), 0.0, kTol);
    EXPECT_NEAR(c.opening, std::min(kOpening, size[i] + 0.02), kTol);
    across.insert(i);
  }
  EXPECT_EQ(across, (std::set<int>{1, 2}));  // never across the 20 cm length
}

TEST(JawPlannerTest, RoundShapesArePinchedOnlyWhereTheirDiameterFits) {
  // A sphere wider than the opening gives nothing; a narrower one only sphere_pinch.
  EXPECT_TRUE(GenerateGrasps(Make("s", model::Sphere(0.05)), JawOptions()).empty());
  const auto spheres = GenerateGrasps(Make("s", model::Sphere(0.03)), JawOptions());
  ASSERT_FALSE(spheres.empty());
  for (const auto& c : spheres) EXPECT_EQ(c.rule, "sphere_pinch");
  // A squat cylinder 10 cm across and 6 cm tall: only side pinches along its axis.
  const auto squat = GenerateGrasps(Make("c", model::Cylinder(0.05, 0.06)), JawOptions());
  ASSERT_FALSE(squat.empty());
  for (const auto& c : squat) {
    EXPECT_EQ(c.rule, "cylinder_side_pinch");
    EXPECT_NEAR(std::abs(c.X_WH_start.linear().col(0).z()), 1.0, kTol);
    EXPECT_NEAR(c.opening, 0.08, kTol);
  }
  // A thin tall one: side pinches across the diameter, end pinches, no pinch along 20 cm.
  std::set<std::string> rules;
  for (const auto& c : GenerateGrasps(Make("c", model::Cylinder(0.02, 0.2)), JawOptions())) {
    rules.insert(c.rule);
    if (c.rule == "cylinder_side_pinch") {
      EXPECT_NEAR(c.X_WH_start.linear().col(0).z(), 0.0, kTol);
    }
    EXPECT_NEAR(c.opening, 0.06, kTol);
  }
  EXPECT_EQ(rules, (std::set<std::string>{"cylinder_end_pinch", "cylinder_side_pinch"}));
  // A cone: side pinches at the planes where its diameter fits (the base plane of a 12 cm base
  // does not).
  for (const auto& c : GenerateGrasps(Make("k", model::Cone(0.06, 0.15)), JawOptions())) {
    EXPECT_EQ(c.rule, "cone_side_pinch");
    EXPECT_LE(c.opening, kOpening + kTol);
  }
}

TEST(JawPlannerTest, ABox5cmWideIsPinchedByBothPadsWithForceClosure) {
  const Eigen::Vector3d size(0.05, 0.03, 0.1);
  const GraspTester tester(Franka(), BoxScene(size), TesterOptions{});
  // From above onto the top face, the pads closing along x across the 5 cm width.
  GraspCandidate c;
  c.primitive = "box";
  c.rule = "box_pinch";
  c.preshape = "open";
  c.opening = 0.07;
  c.p_W_target = Eigen::Vector3d(0, 0, size.z() / 2);
  c.X_WH_start.linear() =
      model::RotationFromZX(-Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitX());
  c.X_WH_start.translation() = c.p_W_target + Eigen::Vector3d(0, 0, 0.12);
  // The jaw opens to the candidate's width: each finger 35 mm out.
  const hand::HandState open = tester.OpenState(c);
  EXPECT_NEAR(open.q[Franka().fingers()[0].proximal_joint], 0.035, kTol);
  EXPECT_NEAR(open.q[Franka().fingers()[1].proximal_joint], 0.035, kTol);

  const GraspResult r = tester.Test(c);
  ASSERT_EQ(r.outcome, Outcome::kEvaluated);
  std::set<std::string> links;
  for (const auto& k : r.contacts) {
    links.insert(k.link);
    EXPECT_NEAR(k.contact.friction, 0.3, 1e-12);  // plastic on plastic
  }
  EXPECT_TRUE(links.count("panda_leftfinger_pad")) << r.contacts.size() << " contacts";
  EXPECT_TRUE(links.count("panda_rightfinger_pad"));
  EXPECT_TRUE(r.quality.force_closure) << r.quality.reason;
  // Each pad stopped on its face of the box, within the contact tolerance.
  constexpr double kStopTol = 1e-3;  // contact tolerance 0.5 mm, plus the bisection's last step
  for (const auto& f : Franka().fingers()) {
    EXPECT_NEAR(r.closed.q[f.proximal_joint], size.x() / 2, kStopTol);
  }
}

TEST(JawPlannerTest, AnObjectNarrowerThanTheOpeningIsPlannedWithForceClosure) {
  const Eigen::Vector3d size(0.06, 0.04, 0.12);
  PlannerOptions o;
  const ObjectPlan plan = PlanObject("box", {Make("box", model::Box(size.x(), size.y(), size.z()))},
                                     Franka(), BoxScene(size), o);
  EXPECT_TRUE(plan.graspable);
  ASSERT_FALSE(plan.ranked.empty());
  EXPECT_GT(plan.stats.force_closure, 0);
  EXPECT_TRUE(plan.ranked[0].quality.force_closure);
  for (const auto& r : plan.ranked) EXPECT_EQ(r.candidate.rule, "box_pinch");
}

TEST(JawPlannerTest, AConeWiderThanTheOpeningAtItsBaseIsPinchedNearerItsApex) {
  // 9.6 cm across the base, 18 cm long: half-angle 14.9 degrees, within plastic's friction cone.
  const model::Cone cone(0.048, 0.18);
  GraspScene s;
  s.object_W = model::Tessellate(cone, 48);
  s.object_material = "plastic";
  s.torque_scale = std::hypot(0.048, 0.09);
  PlannerOptions o;
  o.tester.compute_volume = false;
  const ObjectPlan plan = PlanObject("cone", {Make("body", cone)}, Franka(), s, o);
  EXPECT_TRUE(plan.graspable) << plan.reason;
  ASSERT_FALSE(plan.ranked.empty());
  EXPECT_TRUE(plan.ranked[0].quality.force_closure);
  for (const auto& r : plan.ranked) {
    EXPECT_EQ(r.candidate.rule, "cone_side_pinch");
    EXPECT_LE(r.candidate.opening, kOpening + kTol);
  }
}

TEST(JawPlannerTest, AnObjectWiderThanTheOpeningEveryWayIsUngraspableWithAReason) {
  const Eigen::Vector3d size(0.2, 0.15, 0.1);
  PlannerOptions o;
  const ObjectPlan plan =
      PlanObject("wide", {Make("body", model::Box(size.x(), size.y(), size.z()))}, Franka(),
                 BoxScene(size), o);
  EXPECT_FALSE(plan.graspable);
  EXPECT_TRUE(plan.ranked.empty());
  EXPECT_EQ(plan.stats.generated, 0);  // no width fits, so no pinch is generated
  EXPECT_NE(plan.reason.find("narrowest width 0.100 m exceeds the hand's span 0.080 m"),
            std::string::npos)
      << plan.reason;
}

}  // namespace
}  // namespace planning
