#include "viz/camera.h"

#include <gtest/gtest.h>

#include <random>

#include "tests/common/test_util.h"

namespace viz {
namespace {

constexpr double kPixelTol = 1e-9;  // pure arithmetic, round-off only

TEST(CameraTest, LookAtPutsTargetAtImageCentre) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> uni(-2, 2);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::Vector3d eye(uni(rng), uni(rng), uni(rng));
    const Eigen::Vector3d target(uni(rng), uni(rng), uni(rng));
    const Camera c = Camera::LookAt(eye, target, Eigen::Vector3d::UnitZ(), 641, 480, 0.8);
    const auto uv = c.Project(target);
    ASSERT_TRUE(uv.has_value());
    EXPECT_NEAR(uv->x(), 320.0, kPixelTol);
    EXPECT_NEAR(uv->y(), 239.5, kPixelTol);
    EXPECT_TRUE(c.IsValid(nullptr));
  }
}

TEST(CameraTest, LookAtKeepsUpUpAndRightRight) {
  // From -y looking at the origin with +z up: +z is up in the image, +x is to the right.
  const Camera c = Camera::LookAt(Eigen::Vector3d(0, -1, 0), Eigen::Vector3d::Zero(),
                                  Eigen::Vector3d::UnitZ(), 100, 100, 0.6);
  const auto above = c.Project(Eigen::Vector3d(0, 0, 0.1));
  const auto right = c.Project(Eigen::Vector3d(0.1, 0, 0));
  ASSERT_TRUE(above && right);
  EXPECT_LT(above->y(), c.cy);
  EXPECT_NEAR(above->x(), c.cx, kPixelTol);
  EXPECT_GT(right->x(), c.cx);
  EXPECT_NEAR(right->y(), c.cy, kPixelTol);
}

TEST(CameraTest, LookAtFocalLengthMatchesVerticalFov) {
  const double fov = 0.9;
  const Camera c = Camera::LookAt(Eigen::Vector3d(0, 0, 3), Eigen::Vector3d::Zero(),
                                  Eigen::Vector3d::UnitY(), 200, 120, fov);
  // A point at the top edge of the fov lands on the top edge of the image (v = -0.5).
  const Eigen::Vector3d top(0, 3 * std::tan(fov / 2), 0);
  const auto uv = c.Project(top);
  ASSERT_TRUE(uv.has_value());
  EXPECT_NEAR(uv->y(), -0.5, 1e-9);
}

TEST(CameraTest, ProjectRejectsPointsBehindOrAtTheCamera) {
  const Camera c = Camera::LookAt(Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, 1),
                                  Eigen::Vector3d::UnitY(), 64, 48, 0.6);
  EXPECT_FALSE(c.Project(Eigen::Vector3d(0, 0, -1)).has_value());
  EXPECT_FALSE(c.Project(Eigen::Vector3d(0.2, 0, 0)).has_value());
  EXPECT_TRUE(c.Project(Eigen::Vector3d(0.2, 0, 0.5)).has_value());
}

TEST(CameraTest, FitKeepsEveryCornerInsideTheMarginAndTouchesIt) {
  constexpr double kMargin = 0.05;  // Camera::Fit's documented margin
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> uni(-1, 1), size(0.01, 0.5);
  for (int trial = 0; trial < 100; ++trial) {
    const Eigen::Vector3d lo(uni(rng), uni(rng), uni(rng));
    const Eigen::AlignedBox3d box(lo, lo + Eigen::Vector3d(size(rng), size(rng), size(rng)));
    Eigen::Vector3d view(uni(rng), uni(rng), uni(rng));
    if (view.norm() < 0.1 || std::abs(view.normalized().z()) > 0.99) continue;
    const int w = 320, h = 200;
    const Camera c = Camera::Fit(box, view, Eigen::Vector3d::UnitZ(), w, h);
    EXPECT_NEAR((c.X_WC.linear().col(2) - view.normalized()).norm(), 0, 1e-12);
    double worst = 0;  // largest corner offset as a fraction of the allowed half size
    for (int i = 0; i < 8; ++i) {
      const auto uv = c.Project(box.corner(static_cast<Eigen::AlignedBox3d::CornerType>(i)));
      ASSERT_TRUE(uv.has_value());
      worst = std::max({worst, std::abs(uv->x() - c.cx) / ((0.5 - kMargin) * w),
                        std::abs(uv->y() - c.cy) / ((0.5 - kMargin) * h)});
    }
    EXPECT_NEAR(worst, 1.0, 1e-9) << "trial " << trial;
  }
}

TEST(CameraTest, FitRejectsEmptyBounds) {
  EXPECT_THROW_MESSAGE(Camera::Fit(Eigen::AlignedBox3d(), Eigen::Vector3d(1, 0, 0),
                                   Eigen::Vector3d::UnitZ(), 10, 10),
                       "Camera::Fit: bounds must be non-empty");
}

TEST(CameraTest, LookAtRejectsUpAlongTheView) {
  EXPECT_THROW_MESSAGE(Camera::LookAt(Eigen::Vector3d(0, 0, 1), Eigen::Vector3d::Zero(),
                                      Eigen::Vector3d(0, 0, 2), 10, 10),
                       "up \\[0, 0, 2\\] is parallel to the view direction");
  EXPECT_THROW_MESSAGE(Camera::LookAt(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
                                      Eigen::Vector3d::UnitZ(), 10, 10),
                       "eye and target must be finite and distinct");
  EXPECT_THROW_MESSAGE(Camera::LookAt(Eigen::Vector3d(0, 0, 1), Eigen::Vector3d::Zero(),
                                      Eigen::Vector3d::UnitY(), 0, 10),
                       "image size must be in \\[1, 16384\\]; got 0x10");
}

TEST(CameraTest, IsValidNamesTheBadIntrinsics) {
  Camera c;
  c.fx = -1;
  std::string error;
  EXPECT_FALSE(c.IsValid(&error));
  EXPECT_NE(error.find("fx and fy must be finite and > 0"), std::string::npos) << error;
  EXPECT_NE(error.find("fx=-1"), std::string::npos) << error;
  c = Camera();
  c.X_WC.linear() *= 2;
  EXPECT_FALSE(c.IsValid(&error));
  EXPECT_NE(error.find("rigid"), std::string::npos) << error;
}

}  // namespace
}  // namespace viz
