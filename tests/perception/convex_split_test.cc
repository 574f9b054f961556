// SplitConvex: objects standing side by side in one cluster are split at the crease where they
// meet; one object (a box, a mug with its handle) and a cloud without normals stay whole.

#include "perception/convex_split.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <stdexcept>
#include <vector>

#include "tests/perception/surface_builder.h"

namespace perception {
namespace {

using testing_surfaces::Builder;

const Eigen::Vector4d kTable(0, 0, 1, 0);  // z up, the table top at z = 0

// The fraction of the points [r.begin, r.end) that `part` holds.
double Share(const ConvexPart& part, Builder::Range r) {
  const auto n = std::count_if(part.indices.begin(), part.indices.end(),
                               [&](int i) { return i >= r.begin && i < r.end; });
  return static_cast<double>(n) / (r.end - r.begin);
}

// Two parts, the first of which holds all of `a` and the second all of `b`, but for the points at
// the crease (supervoxels 2 cm across straddle it).
void ExpectSplitInto(const std::vector<ConvexPart>& parts, Builder::Range a, Builder::Range b) {
  ASSERT_EQ(parts.size(), 2u);
  EXPECT_GE(Share(parts[0], a), 0.95);
  EXPECT_GE(Share(parts[1], b), 0.95);
  EXPECT_LE(Share(parts[0], b), 0.05);
  EXPECT_LE(Share(parts[1], a), 0.05);
  EXPECT_NE(parts[0].message.find("crease"), std::string::npos) << parts[0].message;
}

// A can touching the side of a taller box: the can's side meets the box's in a concave crease.
// Seen from in front of where they touch, so the box's side behind the can is hidden.
TEST(SplitConvexTest, ACanTouchingABoxAreTwoObjects) {
  Builder b({0.035, -0.6, 0.5});
  const auto box = b.Box(0, 0, 0, 0.08, 0.08, 0.10);
  const auto can = b.Cylinder(0.07, 0, 0, 0.03, 0.06);
  ExpectSplitInto(SplitConvex(b.cloud(), kTable), box, can);
}

// Two cans side by side, touching along a line: their sides meet in a crease seen from the front.
TEST(SplitConvexTest, TwoCansTouchingAreTwoObjects) {
  Builder b({0.03, -0.6, 0.5});
  const auto tall = b.Cylinder(0, 0, 0, 0.03, 0.10);
  const auto low = b.Cylinder(0.06, 0, 0, 0.03, 0.07);
  ExpectSplitInto(SplitConvex(b.cloud(), kTable), tall, low);
}

// One box, and a mug whose handle hangs from its side without reaching the table: one convex
// piece stands, so nothing is split.
TEST(SplitConvexTest, OneObjectWithAPartIsNotSplit) {
  Builder box({0.2, -0.6, 0.5});
  box.Box(0, 0, 0, 0.12, 0.08, 0.06);
  EXPECT_TRUE(SplitConvex(box.cloud(), kTable).empty());
  Builder mug({0.2, -0.6, 0.5});
  mug.Cylinder(0, 0, 0, 0.04, 0.10);
  mug.Box(0.05, 0, 0.03, 0.02, 0.012, 0.05);
  EXPECT_TRUE(SplitConvex(mug.cloud(), kTable).empty());
}

TEST(SplitConvexTest, WithoutNormalsOrWithBadSettingsNothingIsSplit) {
  Builder b({0.035, -0.6, 0.5});
  b.Box(0, 0, 0, 0.08, 0.08, 0.10);
  b.Cylinder(0.07, 0, 0, 0.03, 0.06);
  PointCloud bare = b.cloud();
  bare.normals.clear();
  EXPECT_TRUE(SplitConvex(bare, kTable).empty());
  ConvexSplitOptions bad;
  bad.seed = 0;
  EXPECT_THROW(SplitConvex(b.cloud(), kTable, bad), std::invalid_argument);
  EXPECT_THROW(SplitConvex(b.cloud(), Eigen::Vector4d(0, 0, 2, 0)), std::invalid_argument);
  PointCloud short_normals = b.cloud();
  short_normals.normals.pop_back();
  EXPECT_THROW(SplitConvex(short_normals, kTable), std::invalid_argument);
}

}  // namespace
}  // namespace perception
