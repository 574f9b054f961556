// The planner with a parallel jaw (the bundled Franka hand): the pinch rules, closing both pads,
// and what does not fit the opening.

#include <gtest/gtest.h>

#include <algorithm>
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

// A box_pinch from 12 cm above the top face of a box of `size` centred at the origin, the jaw
// opened to 7 cm, its pads closing along x.
GraspCandidate PinchFromAbove(const Eigen::Vector3d& size) {
  GraspCandidate c;
  c.primitive = "box";
  c.rule = "box_pinch";
  c.preshape = "open";
  c.opening = 0.07;
  c.p_W_target = Eigen::Vector3d(0, 0, size.z() / 2);
  c.X_WH_start.linear() =
      model::RotationFromZX(-Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitX());
  c.X_WH_start.translation() = c.p_W_target + Eigen::Vector3d(0, 0, 0.12);
  return c;
}

TEST(JawPlannerTest, ABox5cmWideIsPinchedByBothPadsWithForceClosure) {
  const Eigen::Vector3d size(0.05, 0.03, 0.1);
  const GraspTester tester(Franka(), BoxScene(size), TesterOptions{});
  // From above onto the top face, the pads closing along x across the 5 cm width.
  const GraspCandidate c = PinchFromAbove(size);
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

TEST(JawPlannerTest, APinchAcrossABoxLiftsTheFrictionPerNewtonOfGrip) {
  // The pads on the box's +-x faces: an edge of each cone points up (t1 = z), and the two pads'
  // vertical forces balance about the centre, so a newton of grip lifts mu = 0.3 N.
  const Eigen::Vector3d size(0.05, 0.03, 0.1);
  GraspScene scene = BoxScene(size);
  scene.up_W = Eigen::Vector3d::UnitZ();
  const GraspTester tester(Franka(), scene, TesterOptions{});
  const GraspCandidate c = PinchFromAbove(size);
  const GraspResult r = tester.Test(c);
  ASSERT_EQ(r.outcome, Outcome::kEvaluated);
  ASSERT_TRUE(r.quality.force_closure) << r.quality.reason;
  EXPECT_NEAR(r.quality.lift, 0.3, 1e-9);
  // Without an up, or without the lift asked for, there is none.
  EXPECT_EQ(GraspTester(Franka(), BoxScene(size), TesterOptions{}).Test(c).quality.lift, 0);
  TesterOptions no_lift;
  no_lift.compute_lift = false;
  EXPECT_EQ(GraspTester(Franka(), scene, no_lift).Test(c).quality.lift, 0);
}

TEST(JawPlannerTest, TheGraspsThatHoldTheWeightRankFirst) {
  // A 6 x 4 x 12 cm plastic box standing on a table (its top at z = -0.06, the box's foot).
  const Eigen::Vector3d size(0.06, 0.04, 0.12);
  GraspScene scene = BoxScene(size);
  Eigen::Isometry3d X_WT = Eigen::Isometry3d::Identity();
  X_WT.translation().z() = -0.06 - 0.01;
  scene.obstacles_W.push_back(model::Tessellate(model::Box(1.2, 0.8, 0.02)).Transformed(X_WT));
  PlannerOptions o;
  o.tester.compute_volume = true;
  SupportPlane table;
  table.p_W = Eigen::Vector3d(0, 0, -0.06);
  o.generation.support = table;
  o.object_density = 0;  // no weight: the plain order
  const std::vector<model::Primitive> box = {Make("box", model::Box(size.x(), size.y(), size.z()))};
  const ObjectPlan plain = PlanObject("box", box, Franka(), scene, o);
  EXPECT_DOUBLE_EQ(plain.grip, 40);  // two fingers of 20 N (hand.urdf)
  ASSERT_TRUE(plain.up_W.has_value());
  EXPECT_FALSE(WeightKnown(plain));
  // A density at which some force-closure grasps hold the weight and some do not: the median
  // grasp's lift x grip / 1.5.
  std::vector<double> lifts;
  for (const auto& r : plain.ranked) {
    if (r.quality.force_closure) lifts.push_back(r.quality.lift);
  }
  ASSERT_GE(lifts.size(), 4u);
  std::sort(lifts.begin(), lifts.end());
  const double volume = size.prod();
  const double weight = lifts[lifts.size() / 2] * 40 / kWeightMargin;
  EXPECT_GT(lifts.front() * 40 / kWeightMargin, 0);
  ASSERT_LT(lifts.front(), lifts.back());
  o.object_density = weight / (volume * 9.81);
  const ObjectPlan heavy = PlanObject("box", box, Franka(), scene, o);
  EXPECT_NEAR(heavy.weight, weight, 1e-12);
  ASSERT_TRUE(WeightKnown(heavy));
  ASSERT_EQ(heavy.ranked.size(), plain.ranked.size());  // the same grasps, reordered
  int holders = 0;
  bool seen_other = false;
  for (const auto& r : heavy.ranked) {
    const bool holds = HoldsWeight(heavy, r.quality);
    EXPECT_EQ(holds, r.quality.force_closure && r.quality.lift * 40 >= kWeightMargin * weight);
    EXPECT_FALSE(holds && seen_other) << "a grasp that holds the weight after one that does not";
    seen_other = seen_other || !holds;
    holders += holds;
  }
  EXPECT_GT(holders, 0);
  EXPECT_LT(holders, static_cast<int>(lifts.size()));
  // Each group keeps the plain order (epsilon, volume, generation).
  for (size_t i = 1; i < heavy.ranked.size(); ++i) {
    const auto& a = heavy.ranked[i - 1];
    const auto& b = heavy.ranked[i];
    if (HoldsWeight(heavy, a.quality) == HoldsWeight(heavy, b.quality)) {
      EXPECT_GE(a.quality.epsilon, b.quality.epsilon);
    }
  }
  // Left out of the ranking, the weight orders nothing.
  o.ranking.weight = false;
  const ObjectPlan unordered = PlanObject("box", box, Franka(), scene, o);
  ASSERT_EQ(unordered.ranked.size(), plain.ranked.size());
  for (size_t i = 0; i < plain.ranked.size(); ++i) {
    EXPECT_EQ(unordered.ranked[i].candidate.X_WH_start.matrix(),
              plain.ranked[i].candidate.X_WH_start.matrix());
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
