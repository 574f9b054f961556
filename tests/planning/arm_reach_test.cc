#include "planning/arm_reach.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "tests/common/test_util.h"

namespace planning {
namespace {

constexpr double kPoseTol = 1e-9;   // FK after IK: roundoff only
constexpr double kJointTol = 1e-6;  // the same configuration

const arm::ArmModel& Puma() {
  static const arm::ArmModel a =
      arm::ArmModel::Load(std::string(PRIMGRASP_DATA_DIR) + "/arms/puma560");
  return a;
}

// The base 0.67 m above the floor, turned 30° about z; the Barrett palm 0.139 m out of the
// flange (docs/arm.md).
Eigen::Isometry3d BasePose() {
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  X_WB.translation() << 0.1, 0.2, 0.67;
  X_WB.linear() = Eigen::AngleAxisd(M_PI / 6, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return X_WB;
}

Eigen::Isometry3d ToolPose() {
  Eigen::Isometry3d X_FH = Eigen::Isometry3d::Identity();
  X_FH.translation() << 0, 0, 0.139;
  return X_FH;
}

arm::JointVector Q0() {
  arm::JointVector q;
  q << 0.3, 0.4, -0.6, 0.5, 0.7, 0.2;
  return q;
}

Eigen::Isometry3d PalmAt(const arm::JointVector& q) {
  return BasePose() * Puma().ForwardKinematics(q) * ToolPose();
}

bool SameConfiguration(const arm::JointVector& a, const arm::JointVector& b) {
  return (a - b).cwiseAbs().maxCoeff() < kJointTol;
}

TEST(ArmReachTest, ReachablePoseWithoutObstaclesMatchesFk) {
  const ArmReach reach(Puma(), BasePose(), ToolPose(), {});
  const Eigen::Isometry3d X_WH = PalmAt(Q0());
  ReachStats stats;
  const auto any = reach.Reach(X_WH, nullptr, &stats);
  ASSERT_TRUE(any.has_value());
  EXPECT_TRUE(Puma().WithinLimits(any->q));
  EXPECT_TRUE(testing_util::IsometryNear(BasePose() * Puma().ForwardKinematics(any->q) * ToolPose(),
                                         X_WH, kPoseTol, kPoseTol));
  EXPECT_TRUE(testing_util::IsometryNear(any->X_WF, BasePose() * Puma().ForwardKinematics(any->q),
                                         1e-15, 1e-15));
  EXPECT_GE(stats.ik_solutions, 8);
  EXPECT_GE(stats.within_limits, 1);
  EXPECT_EQ(stats.collision_free, stats.within_limits);
  // Nearest the previous configuration: that very one.
  const Eigen::VectorXd previous = Q0();
  const auto near = reach.Reach(X_WH, &previous);
  ASSERT_TRUE(near.has_value());
  EXPECT_TRUE(SameConfiguration(near->q, Q0())) << arm::ToString(near->q);
  EXPECT_TRUE(testing_util::IsometryNear(reach.FlangePose(X_WH), Puma().ForwardKinematics(Q0()),
                                         kPoseTol, kPoseTol));
}

// A thin wall across the upper arm of Q0, halfway along it; as a box primitive or as a mesh.
class WallTest : public ::testing::TestWithParam<bool> {};

TEST_P(WallTest, WallThroughTheArmRemovesTheCollidingSolutions) {
  const bool as_mesh = GetParam();
  const arm::JointVector q0 = Q0();
  const Eigen::Isometry3d X_WH = PalmAt(q0);
  Eigen::Isometry3d X_B2_mid = Puma().LinkPoses(q0)[2];
  X_B2_mid.translate(Eigen::Vector3d(-0.4318 / 2, 0, 0));
  const Eigen::Isometry3d X_WWall = BasePose() * X_B2_mid;
  const model::Box wall(0.02, 0.3, 0.3);  // thin along the upper arm
  std::vector<model::TriangleMesh> meshes;
  std::vector<model::Primitive> primitives;
  if (as_mesh) {
    meshes.push_back(model::Tessellate(wall).Transformed(X_WWall));
  } else {
    primitives.push_back({"wall", wall, X_WWall, std::nullopt, std::nullopt});
  }
  const ArmReach free_reach(Puma(), BasePose(), ToolPose(), {});
  const ArmReach reach(Puma(), BasePose(), ToolPose(), meshes, primitives);

  // Q0 itself now hits the wall with its upper arm (link 2).
  const std::vector<int> hits = reach.CollidingLinks(q0);
  ASSERT_FALSE(hits.empty());
  EXPECT_EQ(hits.front(), 2);
  EXPECT_TRUE(free_reach.CollidingLinks(q0).empty());

  const auto all = free_reach.FreeSolutions(X_WH);
  const auto left = reach.FreeSolutions(X_WH);
  EXPECT_LT(left.size(), all.size());
  ASSERT_FALSE(left.empty());
  for (const auto& q : left) {
    EXPECT_FALSE(SameConfiguration(q, q0));
    EXPECT_TRUE(reach.CollidingLinks(q).empty()) << arm::ToString(q);
  }
  // Every solution removed collides; every one kept was there before.
  for (const auto& q : all) {
    bool kept = false;
    for (const auto& k : left) kept = kept || SameConfiguration(q, k);
    EXPECT_EQ(kept, reach.CollidingLinks(q).empty()) << arm::ToString(q);
  }

  const Eigen::VectorXd previous = q0;
  ReachStats stats;
  const auto solution = reach.Reach(X_WH, &previous, &stats);
  ASSERT_TRUE(solution.has_value());
  EXPECT_FALSE(SameConfiguration(solution->q, q0));
  EXPECT_TRUE(reach.CollidingLinks(solution->q).empty());
  EXPECT_EQ(stats.collision_free, static_cast<int>(left.size()));
  EXPECT_LT(stats.collision_free, stats.within_limits);
  // The nearest of those left.
  const auto nearest = arm::NearestSolution(left, q0);
  ASSERT_TRUE(nearest.has_value());
  EXPECT_TRUE(SameConfiguration(solution->q, left[*nearest]));
  // Without stats the early-stopping search gives the same answer.
  const auto quick = reach.Reach(X_WH, &previous);
  ASSERT_TRUE(quick.has_value());
  EXPECT_EQ(quick->q, solution->q);
}

INSTANTIATE_TEST_SUITE_P(BoxOrMesh, WallTest, ::testing::Values(false, true),
                         [](const auto& info) { return info.param ? "Mesh" : "Primitive"; });

// The approach of a grasp: 21 palm poses 0.1 m back along -z_H to the final one.
std::vector<Eigen::Isometry3d> Approach(const Eigen::Isometry3d& X_WH_final) {
  std::vector<Eigen::Isometry3d> path;
  for (int k = 20; k >= 0; --k) {
    Eigen::Isometry3d X = X_WH_final;
    X.translate(Eigen::Vector3d(0, 0, -0.1 * k / 20));
    path.push_back(X);
  }
  return path;
}

TEST(ArmReachTest, ApproachPathIsContinuousAndEndsAtTheGrasp) {
  const ArmReach reach(Puma(), BasePose(), ToolPose(), {});
  const auto path = Approach(PalmAt(Q0()));
  // Start in Q0's configuration at the first pose of the approach.
  const Eigen::VectorXd q0 = Q0();
  const auto first = reach.Reach(path.front(), &q0);
  ASSERT_TRUE(first.has_value());
  const Eigen::VectorXd start = first->q;
  constexpr double kMaxStep = 0.1;  // rad per 5 mm step: far more than this is a jump
  const auto motion = reach.ReachPath(path, &start, kMaxStep);
  ASSERT_TRUE(motion.has_value());
  ASSERT_EQ(motion->size(), path.size());
  for (size_t k = 0; k < path.size(); ++k) {
    EXPECT_TRUE(
        testing_util::IsometryNear((*motion)[k].X_WF * ToolPose(), path[k], kPoseTol, kPoseTol));
    if (k > 0) {
      EXPECT_LT(((*motion)[k].q - (*motion)[k - 1].q).cwiseAbs().maxCoeff(), kMaxStep);
    }
  }
  // It stays in Q0's configuration and arrives at Q0.
  EXPECT_TRUE(SameConfiguration(motion->back().q, Q0()));
  // A path that starts out of reach fails, and so does one whose steps move a joint by more
  // than the allowed step.
  std::vector<Eigen::Isometry3d> far = path;
  far.front().translation() += Eigen::Vector3d(2, 0, 0);
  EXPECT_FALSE(reach.ReachPath(far, &start).has_value());
  EXPECT_FALSE(reach.ReachPath(path, &start, 1e-6).has_value());
  EXPECT_TRUE(reach.ReachPath(path, nullptr).has_value());
  EXPECT_THROW_MESSAGE(reach.ReachPath(path, &start, 0), "max_joint_step must be > 0");
}

TEST(ArmReachTest, ObstacleAroundTheWristBlocksEverySolution) {
  const Eigen::Isometry3d X_WH = PalmAt(Q0());
  const Eigen::Isometry3d X_WF = BasePose() * Puma().ForwardKinematics(Q0());
  // Every solution has its wrist centre at F: a ball of 3 cm there meets the wrist of all.
  const ArmReach reach(Puma(), BasePose(), ToolPose(), {},
                       {{"ball", model::Sphere(0.03), X_WF, std::nullopt, std::nullopt}});
  ReachStats stats;
  EXPECT_FALSE(reach.Reach(X_WH, nullptr, &stats).has_value());
  EXPECT_GE(stats.within_limits, 1);
  EXPECT_EQ(stats.collision_free, 0);
  EXPECT_TRUE(reach.FreeSolutions(X_WH).empty());
}

TEST(ArmReachTest, UnreachablePoseGivesNullopt) {
  const ArmReach reach(Puma(), BasePose(), ToolPose(), {});
  Eigen::Isometry3d X_WH = Eigen::Isometry3d::Identity();
  X_WH.translation() = BasePose().translation() + Eigen::Vector3d(2.0, 0, 0);
  ReachStats stats;
  EXPECT_FALSE(reach.Reach(X_WH, nullptr, &stats).has_value());
  EXPECT_EQ(stats.ik_solutions, 0);
  const Eigen::VectorXd previous = Q0();
  EXPECT_FALSE(reach.Reach(X_WH, &previous).has_value());
}

TEST(ArmReachTest, BadInputThrowsNamingIt) {
  const ArmReach reach(Puma(), BasePose(), ToolPose(), {});
  const Eigen::VectorXd five = Eigen::VectorXd::Zero(5);
  EXPECT_THROW_MESSAGE(reach.Reach(PalmAt(Q0()), &five), "q_previous must hold 6 finite");
  Eigen::Isometry3d sheared = Eigen::Isometry3d::Identity();
  sheared.linear()(0, 1) = 0.5;
  EXPECT_THROW_MESSAGE(ArmReach(Puma(), sheared, ToolPose(), {}), "X_WB must be a finite rigid");
  model::TriangleMesh broken;
  broken.vertices = {Eigen::Vector3d::Zero()};
  broken.triangles = {Eigen::Vector3i(0, 1, 2)};
  EXPECT_THROW_MESSAGE(ArmReach(Puma(), BasePose(), ToolPose(), {broken}), "obstacle mesh 0");
}

TEST(ArmReachTest, ConcurrentQueriesGiveTheSerialAnswers) {
  const Eigen::Isometry3d X_WWall = BasePose() * Eigen::Translation3d(0.3, 0.2, -0.1) *
                                    Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX());
  const ArmReach reach(
      Puma(), BasePose(), ToolPose(), {},
      {{"block", model::Box(0.3, 0.05, 0.4), X_WWall, std::nullopt, std::nullopt}});
  std::mt19937 rng(3);
  std::vector<Eigen::Isometry3d> poses;
  for (int i = 0; i < 200; ++i) {
    arm::JointVector q;
    for (int j = 0; j < 6; ++j)
      q[j] = std::uniform_real_distribution<double>(Puma().lower()[j], Puma().upper()[j])(rng);
    poses.push_back(PalmAt(q));
  }
  auto run = [&](size_t begin, size_t step, std::vector<std::optional<ArmSolution>>* out) {
    for (size_t i = begin; i < poses.size(); i += step) (*out)[i] = reach.Reach(poses[i], nullptr);
  };
  std::vector<std::optional<ArmSolution>> serial(poses.size()), parallel(poses.size());
  run(0, 1, &serial);
  std::thread a(run, 0, 2, &parallel), b(run, 1, 2, &parallel);
  a.join();
  b.join();
  int reached = 0;
  for (size_t i = 0; i < poses.size(); ++i) {
    ASSERT_EQ(serial[i].has_value(), parallel[i].has_value());
    if (serial[i]) {
      EXPECT_EQ(serial[i]->q, parallel[i]->q);
    }
    reached += serial[i] ? 1 : 0;
  }
  EXPECT_GT(reached, 0);
  EXPECT_LT(reached, 200);  // the block stops some
}

}  // namespace
}  // namespace planning
