#include "model/pose.h"

#include <cmath>

#include <gtest/gtest.h>

#include "tests/common/test_util.h"

namespace model {
namespace {

TEST(PoseTest, QuaternionIsReadAsXyzw) {
  // 90 degrees about z: [0, 0, sin 45, cos 45].
  const double s = std::sqrt(0.5);
  const Eigen::Isometry3d X = MakePose(Eigen::Vector3d(1, 2, 3), {0, 0, s, s});
  EXPECT_TRUE(testing_util::CompareMatrices(X * Eigen::Vector3d(1, 0, 0),
                                            Eigen::Vector3d(1, 3, 3), 1e-12));
  const auto q = QuaternionXyzw(X.linear());
  EXPECT_NEAR(q[2], s, 1e-12);
  EXPECT_NEAR(q[3], s, 1e-12);
}

TEST(PoseTest, NormTolerance) {
  EXPECT_NO_THROW(MakePose(Eigen::Vector3d::Zero(), {0, 0, 0, 1.0005}));
  EXPECT_THROW_MESSAGE(MakePose(Eigen::Vector3d::Zero(), {0, 0, 0, 1.01}), "norm 1.01");
}

TEST(PoseTest, RotationFromZXIsRightHanded) {
  const Eigen::Matrix3d R = RotationFromZX(Eigen::Vector3d(0, 0, 2), Eigen::Vector3d(1, 1, 0));
  EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
  EXPECT_TRUE(testing_util::CompareMatrices(R.col(2), Eigen::Vector3d(0, 0, 1), 1e-12));
  EXPECT_THROW_MESSAGE(RotationFromZX(Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(0, 0, 3)),
                       "parallel");
}

}  // namespace
}  // namespace model
