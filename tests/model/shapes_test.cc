#include "model/shapes.h"

#include <cmath>

#include <gtest/gtest.h>

#include "tests/common/test_util.h"

namespace model {
namespace {

TEST(ShapesTest, RejectNonPositiveAndNonFiniteSizes) {
  EXPECT_THROW_MESSAGE(Sphere(0.0), "Sphere: radius must be finite and > 0; got 0");
  EXPECT_THROW_MESSAGE(Cylinder(-0.02, 0.1), "Cylinder: radius .* got -0.02");
  EXPECT_THROW_MESSAGE(Cone(0.02, NAN), "Cone: height .* got nan");
  EXPECT_THROW_MESSAGE(Box(0.1, INFINITY, 0.1), R"(Box: size\[1\] .* got inf)");
}

TEST(ShapesTest, VolumesAndCentroidsMatchFormulas) {
  constexpr double kTol = 1e-15;
  EXPECT_NEAR(Volume(Sphere(0.1)), 4.0 / 3.0 * M_PI * 1e-3, kTol);
  EXPECT_NEAR(Volume(Cylinder(0.1, 0.2)), M_PI * 0.01 * 0.2, kTol);
  EXPECT_NEAR(Volume(Cone(0.1, 0.3)), M_PI * 0.01 * 0.1, kTol);
  EXPECT_NEAR(Volume(Box(0.1, 0.2, 0.3)), 0.006, kTol);
  // The cone's centroid is a quarter of the height above its base: -h/2 + h/4 = -h/4.
  EXPECT_NEAR(Centroid(Cone(0.1, 0.4)).z(), -0.1, kTol);
  EXPECT_EQ(TypeName(Shape(Box(1, 1, 1))), "box");
}

}  // namespace
}  // namespace model
