// SplitTouching: a cluster's primitives that stand on the support on their own become objects of
// their own; parts that do not stand join the nearest; a box cut in two, a face and a poor fit
// stay with their cluster.

#include "perception/object_split.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "model/signed_distance.h"

namespace perception {
namespace {

const Eigen::Vector4d kTable(0, 0, 1, 0);  // z up, the table top at z = 0

model::Primitive Make(const std::string& name, model::Shape shape, const Eigen::Vector3d& at,
                      double yaw = 0) {
  model::Primitive p{name, std::move(shape), Eigen::Isometry3d::Identity(), std::nullopt, 0.001};
  p.X_WP.translation() = at;
  p.X_WP.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return p;
}

// Points on the primitive's surface where it is above the table, seen from every side: a grid
// of candidates in its bounding cube kept when within 1 mm of the surface.
void Sample(const model::Primitive& p, double half, PointCloud* cloud, std::vector<int>* inliers) {
  const Eigen::Vector3d c = p.X_WP.translation();
  for (double x = -half; x <= half; x += 0.004)
    for (double y = -half; y <= half; y += 0.004)
      for (double z = -half; z <= half; z += 0.004) {
        const Eigen::Vector3d q = c + Eigen::Vector3d(x, y, z);
        if (q.z() < 0 || std::abs(model::SignedDistance(p, q)) > 0.001) continue;
        inliers->push_back(static_cast<int>(cloud->size()));
        cloud->points.push_back(q.cast<float>());
        cloud->normals.push_back(Eigen::Vector3f::UnitZ());
      }
}

struct Cluster {
  PointCloud cloud;
  FitResult fit;
};

Cluster Fitted(const std::vector<std::pair<model::Primitive, double>>& primitives) {
  Cluster c;
  for (const auto& [p, half] : primitives) {
    c.fit.primitives.push_back(p);
    c.fit.primitive_inliers.emplace_back();
    Sample(p, half, &c.cloud, &c.fit.primitive_inliers.back());
  }
  return c;
}

// A ball beside a mug, one cluster: the ball (the body) and the mug's cylinder stand on the
// table, the handle does not. Two objects: the ball's points, and the mug's with its handle's.
TEST(ObjectSplitTest, StandingPrimitivesBecomeObjectsAndTheHandleGoesWithItsMug) {
  const Cluster c = Fitted({
      {Make("body", model::Sphere(0.04), {0, 0, 0.04}), 0.045},
      {Make("part1", model::Cylinder(0.04, 0.1), {0.082, 0, 0.05}), 0.055},
      {Make("part2", model::Box(0.03, 0.012, 0.04), {0.137, 0, 0.06}), 0.03},
  });
  const std::vector<SplitObject> objects = SplitTouching(c.cloud, c.fit, kTable);
  ASSERT_EQ(objects.size(), 2u);
  const auto sorted = [](std::vector<int> v) {
    std::sort(v.begin(), v.end());
    return v;
  };
  EXPECT_EQ(objects[0].indices, sorted(c.fit.primitive_inliers[0]));
  std::vector<int> mug = c.fit.primitive_inliers[1];
  mug.insert(mug.end(), c.fit.primitive_inliers[2].begin(), c.fit.primitive_inliers[2].end());
  EXPECT_EQ(objects[1].indices, sorted(mug));
  EXPECT_NE(objects[1].message.find("part1 stands on the support"), std::string::npos)
      << objects[1].message;
  // Without a support nothing can be said to stand: the cluster is one object, as fitted.
  const std::vector<SplitObject> one = SplitTouching(c.cloud, c.fit, std::nullopt);
  ASSERT_EQ(one.size(), 1u);
  EXPECT_EQ(one[0].indices.size(), c.cloud.size());
  EXPECT_TRUE(one[0].message.empty());
}

// A ball beside a can, the ball the can's part: its points below 15 mm hidden (the table band and
// the can's shadow), so its inliers reach nowhere near the table. Its bottom, a radius below its
// centre, does: two objects. The same ball 2 cm up (held by something) stays a part.
TEST(ObjectSplitTest, ABallWhoseFootIsHiddenStandsOnItsBottom) {
  const auto cluster = [](double lift) {
    Cluster c = Fitted({
        {Make("body", model::Cylinder(0.04, 0.1), {0, 0, 0.05}), 0.055},
        {Make("part1", model::Sphere(0.03), {0.07, 0, 0.03 + lift}), 0.035},
    });
    std::vector<int>& ball = c.fit.primitive_inliers[1];
    ball.erase(std::remove_if(ball.begin(), ball.end(),
                              [&](int i) { return c.cloud.points[i].z() < 0.015 + lift; }),
               ball.end());
    return c;
  };
  const Cluster resting = cluster(0), held = cluster(0.02);
  EXPECT_EQ(SplitTouching(resting.cloud, resting.fit, kTable).size(), 2u);
  EXPECT_EQ(SplitTouching(held.cloud, held.fit, kTable).size(), 1u);
}

// A mug alone: its handle stands on nothing, so it stays the mug's part.
TEST(ObjectSplitTest, AHandleThatDoesNotReachTheTableStaysAPart) {
  const Cluster c = Fitted({
      {Make("body", model::Cylinder(0.04, 0.1), {0, 0, 0.05}), 0.055},
      {Make("part1", model::Box(0.03, 0.012, 0.04), {0.055, 0, 0.06}), 0.03},
  });
  EXPECT_EQ(SplitTouching(c.cloud, c.fit, kTable).size(), 1u);
}

// What stands beside the body but is not an object: a box the fit cut in two (aligned with the
// body box), a face a millimetre thick, a poor fit. The same part turned 30 degrees and 3 cm
// thick, fitted well, is an object of its own.
TEST(ObjectSplitTest, ABoxCutInTwoAFaceAndAPoorFitStayWithTheirCluster) {
  const model::Primitive body = Make("body", model::Box(0.06, 0.06, 0.1), {0, 0, 0.05});
  const auto beside = [&](model::Shape shape, double yaw, double rms) {
    model::Primitive p = Make("part1", std::move(shape), {0.065, 0, 0.05}, yaw);
    p.rms = rms;
    return Fitted({{body, 0.06}, {p, 0.06}});
  };
  const double turned = 30.0 * M_PI / 180;
  const Cluster cut = beside(model::Box(0.06, 0.06, 0.1), 0, 0.001);
  const Cluster face = beside(model::Box(0.002, 0.06, 0.1), turned, 0.001);
  const Cluster poor = beside(model::Box(0.03, 0.06, 0.1), turned, 0.0024);
  const Cluster object = beside(model::Box(0.03, 0.06, 0.1), turned, 0.001);
  EXPECT_EQ(SplitTouching(cut.cloud, cut.fit, kTable).size(), 1u);
  EXPECT_EQ(SplitTouching(face.cloud, face.fit, kTable).size(), 1u);
  EXPECT_EQ(SplitTouching(poor.cloud, poor.fit, kTable).size(), 1u);
  EXPECT_EQ(SplitTouching(object.cloud, object.fit, kTable).size(), 2u);
}

}  // namespace
}  // namespace perception
