#include "model/signed_distance.h"

#include <gtest/gtest.h>

#include <cmath>

namespace model {
namespace {

constexpr double kTol = 1e-12;

TEST(SignedDistanceTest, SphereCylinderBoxAreExactInsideAndOut) {
  EXPECT_NEAR(SignedDistance(Sphere(0.05), {0.08, 0, 0}), 0.03, kTol);
  EXPECT_NEAR(SignedDistance(Sphere(0.05), {0, 0.01, 0}), -0.04, kTol);
  const Cylinder c(0.04, 0.10);
  EXPECT_NEAR(SignedDistance(c, {0.05, 0, 0}), 0.01, kTol);                      // side
  EXPECT_NEAR(SignedDistance(c, {0, 0, -0.07}), 0.02, kTol);                     // below the cap
  EXPECT_NEAR(SignedDistance(c, {0.05, 0, 0.06}), std::sqrt(2.0) * 0.01, kTol);  // the rim
  EXPECT_NEAR(SignedDistance(c, {0.03, 0, 0.0}), -0.01, kTol);                   // nearer the side
  EXPECT_NEAR(SignedDistance(c, {0.0, 0, 0.045}), -0.005, kTol);                 // nearer the cap
  const Box b(0.08, 0.06, 0.10);
  EXPECT_NEAR(SignedDistance(b, Eigen::Vector3d::Zero()), -0.03, kTol);
  EXPECT_NEAR(SignedDistance(b, {0.05, 0.04, 0}), std::sqrt(2.0) * 0.01, kTol);
  EXPECT_NEAR(SignedDistance(b, {0, 0, 0.05}), 0.0, kTol);
}

TEST(SignedDistanceTest, ConeIsExactAtApexBaseAndSlant) {
  const Cone k(1.0, 2.0);                                     // base z = -1 radius 1, apex z = +1
  EXPECT_NEAR(SignedDistance(k, {0, 0, 1.5}), 0.5, kTol);     // above the apex
  EXPECT_NEAR(SignedDistance(k, {0, 0, -1.25}), 0.25, kTol);  // below the base
  EXPECT_NEAR(SignedDistance(k, {1.0, 0, -1.0}), 0.0, kTol);  // on the rim
  EXPECT_NEAR(SignedDistance(k, {0, 0, 0}), -1.0 / std::sqrt(5.0), kTol);  // inside: the slant
  EXPECT_NEAR(SignedDistance(k, {0, 0, -0.9}), -0.1, kTol);                // inside: the base
  // Outside the slant, along its normal (2, 1)/sqrt(5) from its midpoint (0.5, 0).
  const Eigen::Vector2d q = Eigen::Vector2d(0.5, 0) + 0.1 * Eigen::Vector2d(2, 1).normalized();
  EXPECT_NEAR(SignedDistance(k, {0, q.x(), q.y()}), 0.1, kTol);
}

TEST(SignedDistanceTest, PosedPrimitiveUsesItsPose) {
  Primitive p{"b", Sphere(0.05), Eigen::Isometry3d::Identity(), {}, {}};
  p.X_WP.translation() << 1, 2, 3;
  EXPECT_NEAR(SignedDistance(p, {1.1, 2, 3}), 0.05, kTol);
}

}  // namespace
}  // namespace model
