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

// A primitive of `shape` centred at p_FP, axes along F's.
model::Primitive At(const model::Shape& shape, const V& p_FP) {
  Eigen::Isometry3d X_FP = Eigen::Isometry3d::Identity();
  X_FP.translation() = p_FP;
  return {model::TypeName(shape), shape, X_FP, std::nullopt, std::nullopt};
}

TEST(IntersectRayTest, UnionTakesTheNearestHitAndTheFirstAtTies) {
  // Two spheres of 5 cm on the z axis, 1 m and 2 m ahead; a box beside them.
  const std::vector<model::Primitive> prims = {At(model::Sphere(0.05), V(0, 0, 2)),
                                               At(model::Sphere(0.05), V(0, 0, 1)),
                                               At(model::Box(0.1, 0.1, 0.1), V(1, 0, 1))};
  int hit = -2;
  EXPECT_NEAR(IntersectRay(prims, V::Zero(), V(0, 0, 1), &hit), 0.95, kExact);
  EXPECT_EQ(hit, 1);  // the nearer, though listed second
  EXPECT_NEAR(IntersectRay(prims, V(1, 0, 0), V(0, 0, 1), &hit), 0.95, kExact);
  EXPECT_EQ(hit, 2);  // the box, in its own frame
  EXPECT_TRUE(std::isinf(IntersectRay(prims, V::Zero(), V(0, 1, 0), &hit)));
  EXPECT_EQ(hit, -1);
  // The same sphere twice: the first listed.
  const std::vector<model::Primitive> twice = {prims[1], prims[1]};
  IntersectRay(twice, V::Zero(), V(0, 0, 1), &hit);
  EXPECT_EQ(hit, 0);
  EXPECT_TRUE(std::isinf(IntersectRay(std::vector<model::Primitive>{}, V::Zero(), V(0, 0, 1))));
}

}  // namespace
}  // namespace sim
