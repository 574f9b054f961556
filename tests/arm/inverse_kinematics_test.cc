#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "arm/arm_model.h"
#include "tests/common/test_util.h"

namespace arm {
namespace {

constexpr double kPoseTol = 1e-9;  // IK then FK: roundoff only
constexpr double kJointTol =
    1e-6;  // the original q among the solutions (acos near ±1 loses digits)
constexpr double kDeg = M_PI / 180;

const ArmModel& Puma() {
  static const ArmModel arm = ArmModel::Load(std::string(PRIMGRASP_DATA_DIR) + "/arms/puma560");
  return arm;
}

JointVector RandomWithinLimits(const ArmModel& arm, std::mt19937* rng) {
  JointVector q;
  for (int i = 0; i < 6; ++i) {
    std::uniform_real_distribution<double> u(arm.joints()[i].lower, arm.joints()[i].upper);
    q[i] = u(*rng);
  }
  return q;
}

// Whether some solution equals q (exactly as joint values, and also modulo 2π).
bool Contains(const std::vector<JointVector>& solutions, const JointVector& q, bool modulo_2pi) {
  for (const auto& s : solutions) {
    double worst = 0;
    for (int i = 0; i < 6; ++i) {
      const double d = s[i] - q[i];
      worst = std::max(worst, std::abs(modulo_2pi ? std::remainder(d, 2 * M_PI) : d));
    }
    if (worst < kJointTol) return true;
  }
  return false;
}

TEST(ForwardKinematicsTest, ZeroPosePutsTheFlangeAtTheReferencePoint) {
  const Eigen::Isometry3d X_BF = Puma().ForwardKinematics(JointVector::Zero());
  // puma560.md: (0.4521, -0.15, 0.4318); y is -d3 = -0.15005 exactly.
  EXPECT_TRUE(testing_util::CompareMatrices(X_BF.translation(),
                                            Eigen::Vector3d(0.4521, -0.15005, 0.4318), 1e-12));
  EXPECT_NEAR(X_BF.translation().y(), -0.15, 1e-4);
  EXPECT_TRUE(testing_util::CompareMatrices(X_BF.linear(), Eigen::Matrix3d::Identity(), 1e-12));
}

TEST(ForwardKinematicsTest, WaistTurnsTheFlangeAboutBaseZ) {
  JointVector q = JointVector::Zero();
  q[0] = 90 * kDeg;
  const Eigen::Isometry3d X_BF = Puma().ForwardKinematics(q);
  EXPECT_TRUE(testing_util::CompareMatrices(X_BF.translation(),
                                            Eigen::Vector3d(0.15005, 0.4521, 0.4318), 1e-12));
  const std::vector<Eigen::Isometry3d> X_BL = Puma().LinkPoses(q);
  ASSERT_EQ(X_BL.size(), 7u);
  EXPECT_TRUE(testing_util::IsometryNear(X_BL.back(), X_BF, 1e-15, 1e-15));
  EXPECT_TRUE(testing_util::IsometryNear(X_BL[0], Eigen::Isometry3d::Identity(), 0, 0));
  // The elbow (frame 2) lies a2 out along the turned x axis, at shoulder height.
  EXPECT_TRUE(
      testing_util::CompareMatrices(X_BL[2].translation(), Eigen::Vector3d(0, 0.4318, 0), 1e-12));
}

TEST(ForwardKinematicsTest, RejectsNonFiniteJoints) {
  JointVector q = JointVector::Zero();
  q[2] = std::nan("");
  EXPECT_THROW_MESSAGE(Puma().ForwardKinematics(q), "q must be finite");
}

TEST(InverseKinematicsTest, EverySolutionReproducesRandomReachablePoses) {
  const ArmModel& arm = Puma();
  std::mt19937 rng(7);
  int total = 0, poses = 0, most = 0;
  for (int trial = 0; trial < 500; ++trial) {
    const JointVector q = RandomWithinLimits(arm, &rng);
    const Eigen::Isometry3d X_BF = arm.ForwardKinematics(q);
    const std::vector<JointVector> solutions = arm.InverseKinematics(X_BF);
    ASSERT_FALSE(solutions.empty()) << ToString(q);
    for (const auto& s : solutions) {
      ASSERT_TRUE(testing_util::IsometryNear(arm.ForwardKinematics(s), X_BF, kPoseTol, kPoseTol))
          << "from " << ToString(q) << " solution " << ToString(s);
    }
    EXPECT_TRUE(Contains(solutions, q, /*modulo_2pi=*/true)) << ToString(q);
    // Values are wrapped into the limits where they fit, so q itself comes back.
    EXPECT_TRUE(Contains(solutions, q, /*modulo_2pi=*/false)) << ToString(q);
    total += static_cast<int>(solutions.size());
    most = std::max(most, static_cast<int>(solutions.size()));
    ++poses;
  }
  // Up to 8 configurations, each at most twice (joint 6 spans 532 degrees).
  EXPECT_LE(most, 16);
  // Away from the workspace boundary all 8 configurations exist.
  EXPECT_GE(total, 8 * poses);
}

TEST(InverseKinematicsTest, GenericPoseHasEightDistinctConfigurations) {
  const ArmModel& arm = Puma();
  JointVector q;
  q << 0.3, 0.4, -0.6, 0.5, 0.7, 0.2;
  const std::vector<JointVector> solutions = arm.InverseKinematics(arm.ForwardKinematics(q));
  // Distinct configurations: the same joints 1-5 (joint 6 differing by 2π is the same posture).
  std::vector<JointVector> configurations;
  for (const auto& s : solutions) {
    bool seen = false;
    for (const auto& c : configurations)
      seen = seen || (c.head<5>() - s.head<5>()).cwiseAbs().maxCoeff() < kJointTol;
    if (!seen) configurations.push_back(s);
  }
  EXPECT_EQ(configurations.size(), 8u);
  // Joint 6 fits its ±266° twice exactly when |q6| >= 94°: a solution within the limits then
  // has its twin with q6 -+ 2π, and otherwise none.
  for (const auto& s : solutions) {
    if (!arm.WithinLimits(s)) continue;
    JointVector twin = s;
    twin[5] -= std::copysign(2 * M_PI, s[5]);
    bool has_twin = false;
    for (const auto& t : solutions) has_twin = has_twin || (t - twin).cwiseAbs().maxCoeff() < 1e-12;
    EXPECT_EQ(has_twin, std::abs(s[5]) >= 94 * kDeg) << ToString(s);
  }
}

TEST(InverseKinematicsTest, JointSixOutsidePlusMinus180IsRecovered) {
  const ArmModel& arm = Puma();
  JointVector q;
  q << -0.2, 1.0, -1.2, 0.3, -0.8, 250 * kDeg;
  const auto solutions = arm.InverseKinematics(arm.ForwardKinematics(q));
  EXPECT_TRUE(Contains(solutions, q, /*modulo_2pi=*/false));
}

TEST(InverseKinematicsTest, SingularWristIsDeterministicAndExact) {
  const ArmModel& arm = Puma();
  JointVector q;
  q << 0.4, 0.6, -0.9, 0.7, 0.0, 0.3;  // θ5 = 0: only q4 + q6 matters
  const Eigen::Isometry3d X_BF = arm.ForwardKinematics(q);
  const auto solutions = arm.InverseKinematics(X_BF);
  ASSERT_FALSE(solutions.empty());
  for (const auto& s : solutions) {
    EXPECT_TRUE(testing_util::IsometryNear(arm.ForwardKinematics(s), X_BF, kPoseTol, kPoseTol));
  }
  // Which q4 is chosen: 0 in every solution with θ5 = 0, and q6 carries q4 + q6.
  bool found = false;
  for (const auto& s : solutions) {
    if (std::abs(s[4]) < 1e-9 && (s.head<3>() - q.head<3>()).cwiseAbs().maxCoeff() < kJointTol) {
      EXPECT_NEAR(s[3], 0, 1e-12);
      EXPECT_NEAR(std::remainder(s[5] - (q[3] + q[5]), 2 * M_PI), 0, kJointTol);
      found = true;
    }
  }
  EXPECT_TRUE(found);
  // Same input, same output.
  const auto again = arm.InverseKinematics(X_BF);
  ASSERT_EQ(again.size(), solutions.size());
  for (size_t i = 0; i < again.size(); ++i) EXPECT_EQ(again[i], solutions[i]);
}

TEST(InverseKinematicsTest, UnreachablePoseGivesNoSolution) {
  const ArmModel& arm = Puma();
  Eigen::Isometry3d X_BF = Eigen::Isometry3d::Identity();
  X_BF.translation() << 2.0, 0, 0;  // reach is about 0.86 m
  EXPECT_TRUE(arm.InverseKinematics(X_BF).empty());
  X_BF.translation() << 0.3, 1.2, 1.1;
  EXPECT_TRUE(arm.InverseKinematics(X_BF).empty());
  // Inside the offset cylinder about joint 1 (radius d3 = 0.15 m): no shoulder angle reaches it.
  X_BF.translation() << 0.05, 0.02, 0.3;
  EXPECT_TRUE(arm.InverseKinematics(X_BF).empty());
  X_BF.translation() << std::nan(""), 0, 0;
  EXPECT_TRUE(arm.InverseKinematics(X_BF).empty());
}

TEST(InverseKinematicsTest, FullStretchGivesTheStraightArm) {
  const ArmModel& arm = Puma();
  // Elbow straight: θ3 = -φ puts the forearm in line with the upper arm (|(X1,Y1)| maximal).
  JointVector q = JointVector::Zero();
  q[1] = 0.5;
  q[2] = -std::atan2(0.4318, 0.0203);  // θ3 = -φ: a3 c3 - d4 s3 = ρ
  const Eigen::Isometry3d X_BF = arm.ForwardKinematics(q);
  const auto solutions = arm.InverseKinematics(X_BF);
  ASSERT_FALSE(solutions.empty());
  for (const auto& s : solutions) {
    EXPECT_TRUE(testing_util::IsometryNear(arm.ForwardKinematics(s), X_BF, 1e-8, 1e-8));
  }
  // Pushed 1 mm further out along the arm: out of reach.
  Eigen::Isometry3d beyond = X_BF;
  const Eigen::Vector3d shoulder_to_wrist = X_BF.translation() - Eigen::Vector3d(0, -0.15005, 0);
  beyond.translation() += 1e-3 * shoulder_to_wrist.normalized();
  EXPECT_TRUE(arm.InverseKinematics(beyond).empty());
}

TEST(JointLimitsTest, WithinLimitsFiltersSolutions) {
  const ArmModel& arm = Puma();
  JointVector q = JointVector::Zero();
  EXPECT_TRUE(arm.WithinLimits(q));
  q[0] = 161 * kDeg;
  EXPECT_FALSE(arm.WithinLimits(q));
  q[0] = 159 * kDeg;
  q[1] = 224 * kDeg;
  q[2] = -224 * kDeg;
  q[3] = 169 * kDeg;
  q[4] = -99 * kDeg;
  q[5] = 265 * kDeg;
  EXPECT_TRUE(arm.WithinLimits(q));
  q[4] = 101 * kDeg;
  EXPECT_FALSE(arm.WithinLimits(q));
  q[4] = std::nan("");
  EXPECT_FALSE(arm.WithinLimits(q));

  // On random reachable poses some solutions break joint limits, and the filter keeps exactly
  // those that do not.
  std::mt19937 rng(11);
  int filtered = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const auto solutions =
        arm.InverseKinematics(arm.ForwardKinematics(RandomWithinLimits(arm, &rng)));
    for (const auto& s : solutions) {
      bool inside = true;
      for (int i = 0; i < 6; ++i)
        inside = inside && s[i] >= arm.lower()[i] - 1e-9 && s[i] <= arm.upper()[i] + 1e-9;
      EXPECT_EQ(arm.WithinLimits(s), inside);
      filtered += inside ? 0 : 1;
    }
  }
  EXPECT_GT(filtered, 0);  // the limits do remove some of the 8 configurations
}

TEST(JointLimitsTest, WrapIntoLimitsListsEveryTurn) {
  const ArmModel& arm = Puma();
  JointVector q = JointVector::Zero();
  q[5] = 0.5;  // ±266°: 0.5 ± 2π are both out (two turns need |q6| >= 94°)
  auto wrapped = arm.WrapIntoLimits(q);
  ASSERT_EQ(wrapped.size(), 1u);
  EXPECT_EQ(wrapped[0], q);  // kept as it is
  q[5] = 2.0;                // 2 - 2π = -4.28 fits, 2 + 2π does not
  wrapped = arm.WrapIntoLimits(q);
  ASSERT_EQ(wrapped.size(), 2u);
  EXPECT_NEAR(wrapped[0][5], 2.0 - 2 * M_PI, 1e-15);
  EXPECT_EQ(wrapped[1][5], 2.0);
  q[5] = -100 * kDeg;  // -100 + 360 = 260 fits: two
  EXPECT_EQ(arm.WrapIntoLimits(q).size(), 2u);
  q[5] = 5.0;  // beyond +266°: only 5 - 2π
  wrapped = arm.WrapIntoLimits(q);
  ASSERT_EQ(wrapped.size(), 1u);
  EXPECT_NEAR(wrapped[0][5], 5.0 - 2 * M_PI, 1e-15);
  q[5] = 0;
  q[1] = -170 * kDeg;  // joint 2 range -45..225: -170 + 360 = 190 fits
  wrapped = arm.WrapIntoLimits(q);
  ASSERT_EQ(wrapped.size(), 1u);  // and q6 = 0 only as 0: ±360° is out of ±266°
  EXPECT_NEAR(wrapped[0][1], 190 * kDeg, 1e-12);
  q[1] = 0;
  q[0] = 170 * kDeg;  // joint 1 range ±160: 170 - 360 = -190 does not fit
  EXPECT_TRUE(arm.WrapIntoLimits(q).empty());
}

TEST(NearestSolutionTest, PicksTheClosestAndTheFirstAtTies) {
  std::vector<JointVector> solutions(3, JointVector::Zero());
  solutions[0][0] = 1.0;
  solutions[1][0] = -0.5;
  solutions[2][0] = 0.5;
  JointVector previous = JointVector::Zero();
  EXPECT_EQ(NearestSolution(solutions, previous), 1u);  // |-0.5| ties |0.5|: the first
  previous[0] = 0.9;
  EXPECT_EQ(NearestSolution(solutions, previous), 0u);
  EXPECT_FALSE(NearestSolution({}, previous).has_value());
  previous[0] = std::nan("");
  EXPECT_THROW_MESSAGE(NearestSolution(solutions, previous), "finite");
}

TEST(NearestSolutionTest, SmallMotionKeepsTheSameConfiguration) {
  const ArmModel& arm = Puma();
  JointVector q;
  q << 0.3, 0.4, -0.6, 0.5, 0.7, 2.9;
  JointVector moved = q;
  moved += JointVector::Constant(1e-3);
  const auto solutions = arm.InverseKinematics(arm.ForwardKinematics(moved));
  const auto best = NearestSolution(solutions, q);
  ASSERT_TRUE(best.has_value());
  EXPECT_LT((solutions[*best] - moved).cwiseAbs().maxCoeff(), kJointTol);
}

}  // namespace
}  // namespace arm
