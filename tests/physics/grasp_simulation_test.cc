#include "physics/grasp_simulation.h"

#include <gtest/gtest.h>

#include <iostream>

#include "hand/hand_model.h"

namespace physics {
namespace {

// A 6 x 8 x 10 cm box standing on the table plane z = 0 (added by BuildMjcf: no obstacles).
model::Scene BoxScene(const std::string& material) {
  model::Scene scene;
  model::SceneObject box;
  box.name = "box";
  box.material = material;
  model::Primitive p{"body", model::Box(0.06, 0.08, 0.1), Eigen::Isometry3d::Identity(), {}, {}};
  p.X_WP.translation() = Eigen::Vector3d(0, 0, 0.05);
  box.primitives.push_back(p);
  scene.objects.push_back(box);
  return scene;
}

// The palm 5 cm from the box's -x face at half its height, approaching along +x_W, the thumb
// (+x_H) along +y_W: the fingers close across the box's y faces, 8 cm apart.
Eigen::Isometry3d FromTheSide() {
  Eigen::Isometry3d X_WH = Eigen::Isometry3d::Identity();
  X_WH.linear().col(0) = Eigen::Vector3d::UnitY();
  X_WH.linear().col(1) = Eigen::Vector3d::UnitZ();
  X_WH.linear().col(2) = Eigen::Vector3d::UnitX();
  X_WH.translation() = Eigen::Vector3d(-0.08, 0, 0.05);
  return X_WH;
}

// The palm 20 cm above the table (10 cm above the box), approaching along -z_W, x_H along x_W.
Eigen::Isometry3d FromAbove(const Eigen::Vector3d& x_W) {
  Eigen::Isometry3d X_WH = Eigen::Isometry3d::Identity();
  X_WH.linear().col(0) = x_W;
  X_WH.linear().col(2) = -Eigen::Vector3d::UnitZ();
  X_WH.linear().col(1) = X_WH.linear().col(2).cross(x_W);
  X_WH.translation() = Eigen::Vector3d(0, 0, 0.2);
  return X_WH;
}

void Print(const char* what, const SimulationResult& r) {
  std::cout << what << ": held " << r.held << " object " << r.object.value_or("-") << " contacts "
            << r.contacts << " slip " << r.slip << " m " << r.slip_deg << " deg lost_at "
            << r.lost_at.value_or(-1) << " phase " << r.phase << " unstable " << r.unstable
            << " simulated " << r.simulated << " s\n";
}

TEST(GraspSimulationTest, PinchedBoxIsHeld) {
  const hand::HandModel hand = hand::HandModel::Load(hand::BundledHandDir());
  const PhysicsOptions options;
  const MjcfScene scene =
      BuildMjcf(BoxScene("plastic"), hand, FromTheSide(), hand.Preshape("cylindrical"), options);
  const SimulationResult r = SimulateGrasp(scene, options, std::string("box"));
  Print("pinched", r);
  EXPECT_TRUE(r.held);
  // The palm's approach stops on the box, not on the table the box stands on.
  EXPECT_EQ(r.stopped_by.value_or("none"), "box");
}

// The same grasp with every finger stopped short: its closed targets where the fingers had
// closed on the box, less the angle that moves each fingertip 2 cm back.
TEST(GraspSimulationTest, HandStopped2cmShortDoesNotHold) {
  const hand::HandModel hand = hand::HandModel::Load(hand::BundledHandDir());
  const PhysicsOptions options;
  MjcfScene scene =
      BuildMjcf(BoxScene("plastic"), hand, FromTheSide(), hand.Preshape("cylindrical"), options);
  const SimulationResult grasp = SimulateGrasp(scene, options, std::string("box"));
  ASSERT_TRUE(grasp.held);
  // Actuators after the slides: spread, then proximal and distal of each finger (the URDF tree).
  ASSERT_EQ(grasp.closed_joints.size(), 7u);
  hand::HandState closed = hand::StateFromDofs(hand, hand.Preshape("cylindrical"));
  const std::vector<std::string> driven = {"f1_spread", "f1_proximal", "f1_distal", "f2_proximal",
                                           "f2_distal", "f3_proximal", "f3_distal"};
  for (size_t u = 0; u < driven.size(); ++u)
    closed.q[hand.JointIndex(driven[u])] = grasp.closed_joints[u];
  const std::vector<Eigen::Vector3d> tips = hand::FingertipPoints(hand, closed);
  double back = 0;
  hand::HandState opened = closed;
  for (; back < 1; back += 0.01) {
    opened = closed;
    for (const auto& f : hand.fingers()) {
      opened.q[f.proximal_joint] -= back;
      opened.q[f.distal_joint] -= back / 3;
    }
    const std::vector<Eigen::Vector3d> now = hand::FingertipPoints(hand, opened);
    bool all = true;
    for (size_t k = 0; k < tips.size(); ++k) all = all && (now[k] - tips[k]).norm() >= 0.02;
    if (all) break;
  }
  for (size_t u = 1; u < driven.size(); ++u) {
    scene.actuator_closed[u] = opened.q[hand.JointIndex(driven[u])];
    scene.actuator_contact[u] = scene.actuator_closed[u];
  }
  const SimulationResult r = SimulateGrasp(scene, options, std::string("box"));
  Print("stopped short", r);
  EXPECT_FALSE(r.held);
  EXPECT_GT(r.slip, options.held_distance);
}

// From above, two fingertips close on one face of the box near its top and the thumb's on the
// other, each finger with the same motor torque. The worm gears hold each finger where it
// stopped, so the thumb stays opposite the two and the box is lifted level. Back-driven, the two
// fingers push the thumb open, and the box turns out of the hand in the lift.
TEST(GraspSimulationTest, TheGearsHoldTheThumbAgainstTwoFingers) {
  const hand::HandModel hand = hand::HandModel::Load(hand::BundledHandDir());
  const Eigen::Isometry3d X_WH = FromAbove(Eigen::Vector3d::UnitY());  // the thumb along +y_W
  PhysicsOptions options;
  const MjcfScene scene =
      BuildMjcf(BoxScene("plastic"), hand, X_WH, hand.Preshape("cylindrical"), options);
  // Every finger joint is geared; the spread (the first actuator) is not.
  EXPECT_EQ(scene.actuator_gear, std::vector<bool>({false, true, true, true, true, true, true}));
  const SimulationResult geared = SimulateGrasp(scene, options, std::string("box"));
  options.gear_hold_torque = 0;
  const SimulationResult driven = SimulateGrasp(scene, options, std::string("box"));
  Print("gears hold", geared);
  Print("back-driven", driven);
  // closed_joints: spread, f1 proximal, f1 distal, f2 proximal, f2 distal, f3 proximal, f3 distal.
  ASSERT_EQ(geared.closed_joints.size(), 7u);
  ASSERT_EQ(driven.closed_joints.size(), 7u);
  EXPECT_NEAR(geared.closed_joints[5], geared.closed_joints[1], 0.05);
  EXPECT_TRUE(geared.held);
  EXPECT_LT(driven.closed_joints[5], driven.closed_joints[1] - 0.1);
  EXPECT_FALSE(driven.held);
}

// With a plan, each closing actuator's contact target is the plan's joint value (a distal joint
// its coupling's), kept between the preshape and the closed target; without, the closed target.
TEST(GraspSimulationTest, ThePlanSetsWhereTheFingersCloseTogether) {
  const hand::HandModel hand = hand::HandModel::Load(hand::BundledHandDir());
  const PhysicsOptions options;
  const Eigen::VectorXd preshape = hand.Preshape("cylindrical");
  Eigen::VectorXd planned = preshape;
  planned[1] = 1.2;  // f1 flexion
  planned[2] = 0.7;  // f2
  planned[3] = 9.0;  // f3, past its limit
  const MjcfScene free = BuildMjcf(BoxScene("plastic"), hand, FromTheSide(), preshape, options);
  const MjcfScene plan =
      BuildMjcf(BoxScene("plastic"), hand, FromTheSide(), preshape, options, planned);
  EXPECT_EQ(free.actuator_contact, free.actuator_closed);
  ASSERT_EQ(plan.actuator_contact.size(), 7u);
  EXPECT_EQ(plan.actuator_closed, free.actuator_closed);
  const hand::Joint& f1_distal = hand.joints()[hand.JointIndex("f1_distal")];
  EXPECT_DOUBLE_EQ(plan.actuator_contact[0], plan.actuator_start[0]);  // the spread holds
  EXPECT_DOUBLE_EQ(plan.actuator_contact[1], 1.2);
  EXPECT_DOUBLE_EQ(plan.actuator_contact[2], f1_distal.multiplier * 1.2 + f1_distal.offset);
  EXPECT_DOUBLE_EQ(plan.actuator_contact[3], 0.7);
  EXPECT_DOUBLE_EQ(plan.actuator_contact[5], plan.actuator_closed[5]);  // clamped to the limit
  EXPECT_THROW(BuildMjcf(BoxScene("plastic"), hand, FromTheSide(), preshape, options,
                         Eigen::VectorXd::Zero(2)),
               std::invalid_argument);
}

// The Franka Hand from above, open to 80 mm, pinches the box across its 6 cm faces with its
// rated finger force and lifts it; with 0.5 N a finger, friction cannot carry the box's 0.24 kg.
TEST(GraspSimulationTest, AJawPinchHoldsWithItsForceAndNotWithout) {
  const hand::HandModel hand = hand::HandModel::Load(hand::BundledHandDir("franka"));
  const Eigen::Isometry3d X_WH = FromAbove(Eigen::Vector3d::UnitX());  // pinch along x_W
  PhysicsOptions options;
  const MjcfScene scene =
      BuildMjcf(BoxScene("plastic"), hand, X_WH, hand.Preshape("open"), options);
  EXPECT_EQ(scene.actuator_gear, std::vector<bool>({false}));  // a jaw is force-driven both ways
  const SimulationResult r = SimulateGrasp(scene, options, std::string("box"));
  Print("jaw, rated force", r);
  EXPECT_TRUE(r.held);
  EXPECT_GE(r.contacts, 2);
  ASSERT_EQ(r.closed_joints.size(), 1u);         // the first finger's travel; the second mimics it
  EXPECT_NEAR(r.closed_joints[0], 0.03, 0.003);  // each pad 30 mm from the middle: on the faces
  options.jaw_force = 0.5;
  const MjcfScene weak = BuildMjcf(BoxScene("plastic"), hand, X_WH, hand.Preshape("open"), options);
  const SimulationResult w = SimulateGrasp(weak, options, std::string("box"));
  Print("jaw, 0.5 N", w);
  EXPECT_FALSE(w.held);
  EXPECT_GT(w.slip, options.held_distance);
}

// A 6 cm cylinder standing on the table, pinched from the side by the Franka Hand, each pad's
// long side along the cylinder's axis. The pads touch it along a line: with the boxes cut, at
// several points a pad, and the cylinder is lifted; uncut, MuJoCo gives one point a pad.
TEST(GraspSimulationTest, APadTouchesACylinderAlongALine) {
  const hand::HandModel hand = hand::HandModel::Load(hand::BundledHandDir("franka"));
  model::Scene scene;
  model::SceneObject can;
  can.name = "can";
  can.material = "plastic";
  model::Primitive p{"body", model::Cylinder(0.03, 0.1), Eigen::Isometry3d::Identity(), {}, {}};
  p.X_WP.translation() = Eigen::Vector3d(0, 0, 0.05);
  can.primitives.push_back(p);
  scene.objects.push_back(can);
  Eigen::Isometry3d X_WH = Eigen::Isometry3d::Identity();  // approach along +x_W, pinch along y_W
  X_WH.linear().col(0) = Eigen::Vector3d::UnitY();
  X_WH.linear().col(1) = Eigen::Vector3d::UnitZ();
  X_WH.linear().col(2) = Eigen::Vector3d::UnitX();
  X_WH.translation() = Eigen::Vector3d(-0.15, 0, 0.05);
  PhysicsOptions options;
  const SimulationResult cut = SimulateGrasp(
      BuildMjcf(scene, hand, X_WH, hand.Preshape("open"), options), options, std::string("can"));
  options.hand_box_split = 1;
  const SimulationResult whole = SimulateGrasp(
      BuildMjcf(scene, hand, X_WH, hand.Preshape("open"), options), options, std::string("can"));
  Print("cut pads", cut);
  Print("whole pads", whole);
  EXPECT_GE(cut.contacts, 4);
  EXPECT_TRUE(cut.held);
  EXPECT_LE(whole.contacts, 2);
}

TEST(GraspSimulationTest, FrictionlessBoxSlips) {
  const hand::HandModel hand = hand::HandModel::Load(hand::BundledHandDir());
  const PhysicsOptions options;
  const MjcfScene scene = BuildMjcf(BoxScene("frictionless"), hand, FromTheSide(),
                                    hand.Preshape("cylindrical"), options);
  const SimulationResult r = SimulateGrasp(scene, options, std::string("box"));
  Print("frictionless", r);
  EXPECT_FALSE(r.held);
  EXPECT_GT(r.slip, options.held_distance);
  EXPECT_GT(r.contacts, 0);  // it was touched, then slipped
}

TEST(GraspSimulationTest, SameModelSameResult) {
  const hand::HandModel hand = hand::HandModel::Load(hand::BundledHandDir());
  const PhysicsOptions options;
  const MjcfScene scene =
      BuildMjcf(BoxScene("glass"), hand, FromTheSide(), hand.Preshape("cylindrical"), options);
  const SimulationResult a = SimulateGrasp(scene, options, std::string("box"));
  const SimulationResult b = SimulateGrasp(scene, options, std::string("box"));
  EXPECT_EQ(a.slip, b.slip);
  EXPECT_EQ(a.slip_deg, b.slip_deg);
  EXPECT_EQ(a.held, b.held);
  EXPECT_EQ(a.closed_joints, b.closed_joints);
}

TEST(GraspSimulationTest, BadOptionsNamed) {
  PhysicsOptions options;
  options.density = -1;
  std::string error;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("density"), std::string::npos) << error;
}

}  // namespace
}  // namespace physics
