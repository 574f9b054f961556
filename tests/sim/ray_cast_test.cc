// Ray against each primitive, against hand-worked answers.

#include "sim/ray_cast.h"

#include <gtest/gtest.h>

#include <cmath>

#include "sim/random.h"
#include "tests/sim/sim_test_util.h"

namespace sim {
namespace {

constexpr double kExact = 1e-12;  // closed-form answers, double rounding only

using V = Eigen::Vector3d;

TEST(IntersectRayTest, SphereFrontAndFromInside) {
  const model::Sphere s(0.05);
  EXPECT_NEAR(IntersectRay(s, V(0, 0, -1), V(0, 0, 1)), 0.95, kExact);
  EXPECT_NEAR(IntersectRay(s, V(0, 0, -1), V(0, 0, 2)), 0.475, kExact);  // t in direction lengths
  EXPECT_NEAR(IntersectRay(s, V(0, 0, 0), V(1, 0, 0)), 0.05, kExact);    // exit point
  EXPECT_TRUE(std::isinf(IntersectRay(s, V(0, 0.051, -1), V(0, 0, 1))));
  EXPECT_TRUE(std::isinf(IntersectRay(s, V(0, 0, 1), V(0, 0, 1))));  // sphere behind
}

TEST(IntersectRayTest, CylinderCapsAndSide) {
  const model::Cylinder c(0.03, 0.1);
  EXPECT_NEAR(IntersectRay(c, V(0.01, 0, -1), V(0, 0, 1)), 1 - 0.05, kExact);  // bottom cap
  EXPECT_NEAR(IntersectRay(c, V(0, 0, 1), V(0, 0, -1)), 1 - 0.05, kExact);     // top cap
  EXPECT_NEAR(IntersectRay(c, V(-1, 0, 0.02), V(1, 0, 0)), 1 - 0.03, kExact);  // side
  EXPECT_TRUE(std::isinf(IntersectRay(c, V(-1, 0, 0.051), V(1, 0, 0))));       // above the top
  EXPECT_TRUE(std::isinf(IntersectRay(c, V(0.031, 0, -1), V(0, 0, 1))));       // beside it
  // Oblique through the side edge into the top cap: enters the cap plane at x = 0.
  EXPECT_NEAR(IntersectRay(c, V(-0.1, 0, 0.15), V(1, 0, -1)), 0.1, kExact);
}

TEST(IntersectRayTest, ConeBaseSideAndApex) {
  const model::Cone k(0.04, 0.1);  // base z = -0.05 r = 0.04, apex z = +0.05
  EXPECT_NEAR(IntersectRay(k, V(0, 0, 1), V(0, 0, -1)), 1 - 0.05, kExact);     // apex
  EXPECT_NEAR(IntersectRay(k, V(0.01, 0, -1), V(0, 0, 1)), 1 - 0.05, kExact);  // base disc
  // At z = 0 the radius is 0.02.
  EXPECT_NEAR(IntersectRay(k, V(-1, 0, 0), V(1, 0, 0)), 1 - 0.02, kExact);
  EXPECT_NEAR(IntersectRay(k, V(0, 1, 0), V(0, -1, 0)), 1 - 0.02, kExact);
  // The mirrored nappe above the apex is not part of the cone.
  EXPECT_TRUE(std::isinf(IntersectRay(k, V(-1, 0, 0.07), V(1, 0, 0))));
  // Below the base.
  EXPECT_TRUE(std::isinf(IntersectRay(k, V(-1, 0, -0.06), V(1, 0, 0))));
}

TEST(IntersectRayTest, BoxFacesAndFromInside) {
  const model::Box b(0.1, 0.2, 0.3);
  EXPECT_NEAR(IntersectRay(b, V(-1, 0, 0), V(1, 0, 0)), 0.95, kExact);
  EXPECT_NEAR(IntersectRay(b, V(0, 0, 0), V(0, 1, 0)), 0.1, kExact);
  EXPECT_NEAR(IntersectRay(b, V(0.05, 0.1, -1), V(0, 0, 1)), 0.85, kExact);  // along an edge
  EXPECT_TRUE(std::isinf(IntersectRay(b, V(0.0501, 0, -1), V(0, 0, 1))));
  EXPECT_TRUE(std::isinf(IntersectRay(b, V(-1, 0, 0), V(0, 0, 0))));  // zero direction
}

// Random rays at random primitives: every hit lies on the surface, and a hit found with a scaled
// direction is the same point.
TEST(IntersectRayTest, RandomHitsLieOnTheSurface) {
  constexpr double kOnSurface = 1e-12;
  Random random(3);
  const model::Shape shapes[] = {model::Sphere(0.04), model::Cylinder(0.03, 0.12),
                                 model::Cone(0.05, 0.1), model::Box(0.05, 0.1, 0.15)};
  for (const auto& shape : shapes) {
    int hits = 0;
    for (int i = 0; i < 2000; ++i) {
      const V o(random.Uniform(-0.3, 0.3), random.Uniform(-0.3, 0.3), random.Uniform(-0.3, 0.3));
      const V target(random.Uniform(-0.06, 0.06), random.Uniform(-0.06, 0.06),
                     random.Uniform(-0.08, 0.08));
      const V d = target - o;
      const double t = IntersectRay(shape, o, d);
      if (std::isinf(t)) continue;
      ++hits;
      EXPECT_GT(t, 0);
      EXPECT_LT(sim_test::SurfaceDistance(shape, o + t * d), kOnSurface) << model::ToString(shape);
      EXPECT_NEAR(IntersectRay(shape, o, 3 * d) * 3, t, 1e-12);
    }
    EXPECT_GT(hits, 300) << model::ToString(shape);
  }
}

}  // namespace
}  // namespace sim
