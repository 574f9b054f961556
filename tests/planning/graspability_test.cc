#include "planning/graspability.h"

#include <gtest/gtest.h>

#include <cmath>

#include "model/mesh.h"
#include "planning/planner.h"
#include "tests/common/test_util.h"
#include "tests/planning/barrett.h"

namespace planning {
namespace {

const SupportPlane kTable{};      // z = 0, normal +z
constexpr double kPlastic = 0.3;  // plastic links on a plastic object
constexpr double kRubber = 1.0;   // rubber links on plastic

model::Primitive At(const std::string& name, const model::Shape& shape, const Eigen::Vector3d& p,
                    const Eigen::Matrix3d& R = Eigen::Matrix3d::Identity()) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = R;
  X.translation() = p;
  return model::Primitive{name, shape, X, std::nullopt, std::nullopt};
}

// A box of `size` resting on the table.
model::Primitive BoxOnTable(const Eigen::Vector3d& size) {
  return At("box", model::Box(size), Eigen::Vector3d(0, 0, size.z() / 2));
}

// A cone of base radius r and half-angle `deg` standing on its base on the table.
model::Primitive UprightCone(double r, double deg) {
  const double h = r / std::tan(deg * M_PI / 180);
  return At("body", model::Cone(r, h), Eigen::Vector3d(0, 0, h / 2));
}

TEST(GraspabilityTest, BarrettSpanIsTheOpenCylindricalFingertipsDistance) {
  // Thumb tip and finger tips of the open cylindrical preshape: 2 x 158 mm across the palm, 25 mm
  // apart sideways (docs/hand.md).
  EXPECT_NEAR(HandSpan(Barrett()), 0.317, 0.001);  // 0.3172
}

TEST(GraspabilityTest, MostFrictionIsTheGrippiestContactLink) {
  EXPECT_DOUBLE_EQ(MostFriction(Barrett(), "plastic"), 0.3);
  EXPECT_DOUBLE_EQ(MostFriction(Barrett(), "glass"), 0.2);
  hand::HandModel rubber = Barrett();
  rubber.SetLinkMaterial("rubber");
  EXPECT_DOUBLE_EQ(MostFriction(rubber, "glass"), 1.0);
}

TEST(GraspabilityTest, ABoxWiderThanTheSpanEveryWayIsNotGraspable) {
  const double span = HandSpan(Barrett());
  const Graspability wide =
      AssessGraspability({BoxOnTable(Eigen::Vector3d(0.32, 0.35, 0.1))}, span, kPlastic, kTable);
  EXPECT_FALSE(wide.graspable);
  EXPECT_NE(wide.reason.find("narrowest width 0.320 m exceeds the hand's span"), std::string::npos)
      << wide.reason;
  // 30 cm across holds on the true shape (the open fingertips reach past its edges).
  EXPECT_TRUE(
      AssessGraspability({BoxOnTable(Eigen::Vector3d(0.3, 0.3, 0.3))}, span, kPlastic, kTable)
          .graspable);
  // 32 cm tall but 6 cm across: the height does not count, the fingers span the 6 cm.
  const Graspability carton =
      AssessGraspability({BoxOnTable(Eigen::Vector3d(0.06, 0.4, 0.32))}, span, kPlastic, kTable);
  EXPECT_TRUE(carton.graspable);
  EXPECT_EQ(carton.reason, "");
}

TEST(GraspabilityTest, TheSpanIsMeasuredAcrossTheSupportWhateverTheYaw) {
  const double span = HandSpan(Barrett());
  const Eigen::Matrix3d yaw = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  // 0.33 x 0.5 footprint turned 17°, lying on its 0.2 face: too wide; on its side it is not.
  EXPECT_FALSE(AssessGraspability({At("b", model::Box(0.33, 0.5, 0.2), {0, 0, 0.1}, yaw)}, span,
                                  kPlastic, kTable)
                   .graspable);
  EXPECT_TRUE(AssessGraspability({At("b", model::Box(0.2, 0.5, 0.33), {0, 0, 0.165}, yaw)}, span,
                                 kPlastic, kTable)
                  .graspable);
}

TEST(GraspabilityTest, AnUprightConeSteeperThanTheFrictionConeIsNotGraspable) {
  const double span = HandSpan(Barrett());
  const Graspability steep = AssessGraspability({UprightCone(0.03, 40)}, span, kPlastic, kTable);
  EXPECT_FALSE(steep.graspable);
  EXPECT_NE(steep.reason.find("half-angle 40.0° steeper than the friction cone (atan 0.3 = 16.7°)"),
            std::string::npos)
      << steep.reason;
  // Rubber's friction cone (45°) is wider than the cone: contacts can lift it.
  EXPECT_TRUE(AssessGraspability({UprightCone(0.03, 40)}, span, kRubber, kTable).graspable);
  // Narrower than the friction cone, or off the table, or without a support: graspable.
  EXPECT_TRUE(AssessGraspability({UprightCone(0.03, 16)}, span, kPlastic, kTable).graspable);
  model::Primitive raised = UprightCone(0.03, 40);
  raised.X_WP.translation().z() += 0.05;
  EXPECT_TRUE(AssessGraspability({raised}, span, kPlastic, kTable).graspable);
  EXPECT_TRUE(AssessGraspability({UprightCone(0.03, 40)}, span, kPlastic, std::nullopt).graspable);
}

TEST(GraspabilityTest, ALyingConeIsNotRuledOut) {
  // Lying on its side, the base face is free: a palm on it can push the cone along its axis.
  const double h = 0.03 / std::tan(40 * M_PI / 180);
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();
  EXPECT_TRUE(AssessGraspability({At("c", model::Cone(0.03, h), {0, 0, 0.03}, R)},
                                 HandSpan(Barrett()), kPlastic, kTable)
                  .graspable);
}

TEST(GraspabilityTest, AConeWithinTheFrictionConeIsNotBoundByItsBaseWidth) {
  // A lying cone 9.6 cm across its base (9.3 cm its narrowest width), 18 cm long (half-angle 14.9
  // degrees), and a jaw of 8 cm: a pinch across its side nearer the apex holds with plastic's
  // friction (atan 0.3 = 16.7 degrees), not with glass's (atan 0.2 = 11.3 degrees), where the
  // base's width rules it out.
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const model::Primitive lying = At("c", model::Cone(0.048, 0.18), {0, 0, 0.048}, R);
  EXPECT_TRUE(AssessGraspability({lying}, 0.08, kPlastic, kTable).graspable);
  const Graspability glass = AssessGraspability({lying}, 0.08, 0.2, kTable);
  EXPECT_FALSE(glass.graspable);
  EXPECT_NE(glass.reason.find("narrowest width 0.093 m exceeds the hand's span 0.080 m"),
            std::string::npos)
      << glass.reason;
  // Standing, the same: its top is narrow enough, and friction lifts it.
  EXPECT_TRUE(AssessGraspability({UprightCone(0.048, 14.9)}, 0.08, kPlastic, kTable).graspable);
  EXPECT_FALSE(AssessGraspability({UprightCone(0.048, 14.9)}, 0.08, 0.2, kTable).graspable);
}

TEST(GraspabilityTest, AFlaskIsGraspableByItsNeckAndNamesEachPartWhenNot) {
  const double span = HandSpan(Barrett());
  const model::Primitive body = UprightCone(0.05, 14);  // glass: atan 0.2 = 11.3°
  const double top = 0.05 / std::tan(14 * M_PI / 180);
  const model::Primitive neck = At("neck", model::Cylinder(0.015, 0.04), {0, 0, top - 0.01});
  EXPECT_TRUE(AssessGraspability({body, neck}, span, 0.2, kTable).graspable);
  const model::Primitive wide = At("lid", model::Box(0.4, 0.4, 0.01), {0, 0, top});
  const Graspability g = AssessGraspability({body, wide}, span, 0.2, kTable);
  EXPECT_FALSE(g.graspable);
  EXPECT_NE(g.reason.find("body: a cone standing on its base"), std::string::npos) << g.reason;
  EXPECT_NE(g.reason.find("; lid: narrowest width 0.400 m"), std::string::npos) << g.reason;
}

TEST(GraspabilityTest, RejectsBadInput) {
  EXPECT_THROW_MESSAGE(AssessGraspability({}, 0.3, kPlastic, kTable), "no primitives");
  EXPECT_THROW_MESSAGE(AssessGraspability({UprightCone(0.03, 10)}, 0, kPlastic, kTable),
                       "span must be finite and > 0");
  EXPECT_THROW_MESSAGE(AssessGraspability({UprightCone(0.03, 10)}, 0.3, -1, kTable),
                       "mu must be finite and >= 0");
}

// The planner on true shapes: a cone it cannot hold is reported, with no first grasp; a 6 cm box
// is graspable and planned with force closure.
GraspScene SceneOf(const model::Primitive& p) {
  GraspScene s;
  s.object_W = model::Tessellate(p.shape, 48).Transformed(p.X_WP);
  s.object_material = "plastic";
  s.center_W = p.X_WP.translation();
  for (const auto& v : s.object_W.vertices) {
    s.torque_scale = std::max(s.torque_scale, (v - s.center_W).norm());
  }
  Eigen::Isometry3d X_WT = Eigen::Isometry3d::Identity();
  X_WT.translation().z() = -0.01;
  s.obstacles_W.push_back(model::Tessellate(model::Box(1.2, 0.8, 0.02)).Transformed(X_WT));
  return s;
}

TEST(GraspabilityTest, ThePlannerReportsWhatItCannotHoldAndPlansWhatItCan) {
  PlannerOptions options;
  options.generation.support = kTable;
  options.tester.compute_volume = false;
  const model::Primitive cone = UprightCone(0.03, 40);
  const ObjectPlan steep = PlanObject("cone", {cone}, Barrett(), SceneOf(cone), options);
  EXPECT_FALSE(steep.graspable);
  EXPECT_TRUE(steep.ranked.empty());
  EXPECT_EQ(steep.stats.force_closure, 0);  // the truth agrees: nothing holds it
  const model::Primitive box = BoxOnTable(Eigen::Vector3d(0.06, 0.06, 0.06));
  const ObjectPlan cube = PlanObject("box", {box}, Barrett(), SceneOf(box), options);
  EXPECT_TRUE(cube.graspable);
  ASSERT_FALSE(cube.ranked.empty());
  EXPECT_TRUE(cube.ranked[0].quality.force_closure);
}

}  // namespace
}  // namespace planning
