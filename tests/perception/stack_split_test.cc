// SplitStacked: what stands on a level top face of a cluster becomes an object of its own, on the
// face's plane; a neighbour beside the object below, a lone box and a cloud without normals stay
// whole.

#include "perception/stack_split.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "tests/perception/surface_builder.h"

namespace perception {
namespace {

using testing_surfaces::Builder;
using testing_surfaces::Indices;

const Eigen::Vector4d kTable(0, 0, 1, 0);  // z up, the table top at z = 0
constexpr double kHeightTol = 0.001;       // a face's plane within a millimetre

// A can on a box, one cluster: the box stands on the table, the can on the box's top face.
TEST(SplitStackedTest, ACanOnABoxStandsOnTheBoxTopFace) {
  Builder b;
  const auto box = b.Box(0, 0, 0, 0.16, 0.12, 0.05, {{0.02, 0.01, 0.03, 0}});
  const auto can = b.Cylinder(0.02, 0.01, 0.05, 0.03, 0.10);
  const std::vector<StackPart> parts = SplitStacked(b.cloud(), kTable);
  ASSERT_EQ(parts.size(), 2u);
  EXPECT_EQ(parts[0].indices, Indices(box));
  EXPECT_EQ(parts[0].resting_on, -1);
  EXPECT_EQ(parts[0].support, kTable);
  EXPECT_TRUE(parts[0].message.empty());
  EXPECT_EQ(parts[1].indices, Indices(can));
  EXPECT_EQ(parts[1].resting_on, 0);
  EXPECT_EQ(parts[1].support.head<3>(), kTable.head<3>());
  EXPECT_NEAR(parts[1].support[3], -0.05, kHeightTol) << "the face's plane: z = 0.05";
  EXPECT_FALSE(parts[1].face.empty());
  for (int i : parts[1].face) {
    EXPECT_NEAR(b.cloud().points[i].z(), 0.05, 0.005);
    EXPECT_LT(i, box.end) << "the face is the box's";
  }
  EXPECT_NE(parts[1].message.find("50 mm above the support"), std::string::npos)
      << parts[1].message;
}

// A can on a box on a box: three objects, each resting on the one below.
TEST(SplitStackedTest, ACanOnABoxOnABoxIsThreeObjects) {
  Builder b;
  const auto bottom = b.Box(0, 0, 0, 0.2, 0.16, 0.04, {{0.01, 0, 0.062, 0}});
  const auto middle = b.Box(0.01, 0, 0.04, 0.09, 0.09, 0.05, {{0.01, 0, 0.025, 0}});
  const auto can = b.Cylinder(0.01, 0, 0.09, 0.025, 0.08);
  const std::vector<StackPart> parts = SplitStacked(b.cloud(), kTable);
  ASSERT_EQ(parts.size(), 3u);
  EXPECT_EQ(parts[0].indices, Indices(bottom));
  EXPECT_EQ(parts[1].indices, Indices(middle));
  EXPECT_EQ(parts[2].indices, Indices(can));
  EXPECT_EQ(parts[0].resting_on, -1);
  EXPECT_EQ(parts[1].resting_on, 0);
  EXPECT_EQ(parts[2].resting_on, 1);
  EXPECT_NEAR(parts[1].support[3], -0.04, kHeightTol);
  EXPECT_NEAR(parts[2].support[3], -0.09, kHeightTol);
  EXPECT_NE(parts[2].message.find("90 mm above the support"), std::string::npos)
      << parts[2].message;
  StackOptions one;
  one.max_levels = 1;
  EXPECT_EQ(SplitStacked(b.cloud(), kTable, one).size(), 2u) << "one face taken apart";
}

// Two cans 3 cm apart on one box: each its own object on the box.
TEST(SplitStackedTest, TwoCansOnOneBoxAreTwoObjectsOnIt) {
  Builder b;
  const auto box = b.Box(0, 0, 0, 0.2, 0.12, 0.05, {{-0.05, 0, 0.025, 0}, {0.03, 0, 0.025, 0}});
  const auto left = b.Cylinder(-0.05, 0, 0.05, 0.025, 0.09);
  const auto right = b.Cylinder(0.03, 0, 0.05, 0.025, 0.06);
  const std::vector<StackPart> parts = SplitStacked(b.cloud(), kTable);
  ASSERT_EQ(parts.size(), 3u);
  EXPECT_EQ(parts[0].indices, Indices(box));
  EXPECT_EQ(parts[1].indices, Indices(left));
  EXPECT_EQ(parts[2].indices, Indices(right));
  EXPECT_EQ(parts[1].resting_on, 0);
  EXPECT_EQ(parts[2].resting_on, 0);
}

// A tall can touching a box's side stands on the table, not on the box: its points beside the
// box are not over the box's top face.
TEST(SplitStackedTest, ACanBesideABoxStaysWithItsCluster) {
  Builder b;
  b.Box(0, 0, 0, 0.16, 0.12, 0.05);
  b.Cylinder(0.08 + 0.032, 0, 0, 0.03, 0.15);  // 2 mm from the box's +x side
  const std::vector<StackPart> parts = SplitStacked(b.cloud(), kTable);
  ASSERT_EQ(parts.size(), 1u);
  EXPECT_EQ(parts[0].indices.size(), b.cloud().size());
  EXPECT_EQ(parts[0].resting_on, -1);
}

// A can on a box 5 mm from a tall can that touches the box: above the face they are one piece,
// but the tall can reaches down beside the box, so the piece is no object on the face and the tall
// can is never cut in two.
TEST(SplitStackedTest, ANeighbourReachingDownBesideTheBoxIsNotCut) {
  Builder b;
  b.Box(0, 0, 0, 0.12, 0.12, 0.05, {{0.032, 0, 0.025, 0}});
  b.Cylinder(0.032, 0, 0.05, 0.025, 0.08);                       // its side at x = 0.057
  const auto tall = b.Cylinder(0.06 + 0.032, 0, 0, 0.03, 0.15);  // 2 mm from the +x side
  const std::vector<StackPart> parts = SplitStacked(b.cloud(), kTable);
  for (const StackPart& p : parts) {
    int of_tall = 0;
    for (int i : p.indices) of_tall += i >= tall.begin && i < tall.end;
    EXPECT_TRUE(of_tall == 0 || of_tall == tall.end - tall.begin)
        << of_tall << " of the tall can's " << tall.end - tall.begin << " points";
  }
  // 3 cm apart, the can on the box is its own piece and an object on the face.
  Builder apart;
  apart.Box(0, 0, 0, 0.12, 0.12, 0.05, {{0, 0, 0.025, 0}});
  const auto can = apart.Cylinder(0, 0, 0.05, 0.025, 0.08);
  apart.Cylinder(0.06 + 0.032, 0, 0, 0.03, 0.15);
  const std::vector<StackPart> split = SplitStacked(apart.cloud(), kTable);
  ASSERT_EQ(split.size(), 2u);
  EXPECT_EQ(split[1].indices, Indices(can));
  EXPECT_EQ(split[1].resting_on, 0);
}

// A lone box's top face has nothing on it; a cloud without normals has no faces.
TEST(SplitStackedTest, NothingOnAFaceOrNoNormalsIsOnePart) {
  Builder b;
  b.Box(0, 0, 0, 0.16, 0.12, 0.05);
  EXPECT_EQ(SplitStacked(b.cloud(), kTable).size(), 1u);
  Builder stack;
  stack.Box(0, 0, 0, 0.16, 0.12, 0.05, {{0, 0, 0.03, 0}});
  stack.Cylinder(0, 0, 0.05, 0.03, 0.1);
  PointCloud bare = stack.cloud();
  bare.normals.clear();
  const std::vector<StackPart> parts = SplitStacked(bare, kTable);
  ASSERT_EQ(parts.size(), 1u);
  EXPECT_EQ(parts[0].indices.size(), bare.size());
  EXPECT_EQ(SplitStacked(PointCloud{}, kTable).size(), 1u);
}

// Something too small to be an object (a cap under min_points) stays with what it stands on.
TEST(SplitStackedTest, APieceUnderMinPointsStaysWithTheObjectBelow) {
  Builder b;
  b.Box(0, 0, 0, 0.16, 0.12, 0.05, {{0, 0, 0.005, 0}});
  const auto cap = b.Cylinder(0, 0, 0.05, 0.005, 0.025);
  ASSERT_LT(cap.end - cap.begin, StackOptions().min_points);
  EXPECT_EQ(SplitStacked(b.cloud(), kTable).size(), 1u);
  StackOptions fewer;
  fewer.min_points = 50;
  EXPECT_EQ(SplitStacked(b.cloud(), kTable, fewer).size(), 2u) << "an object of 50 points";
}

TEST(SplitStackedTest, BadOptionsAndPlanesAreRefusedByName) {
  StackOptions o;
  std::string error;
  EXPECT_TRUE(o.IsValid(&error)) << error;
  o.face_angle = M_PI / 2;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("face_angle"), std::string::npos) << error;
  o = StackOptions();
  o.min_feet_inside = 0;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("min_feet_inside"), std::string::npos) << error;
  o = StackOptions();
  o.margin = std::nan("");
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("margin"), std::string::npos) << error;
  EXPECT_THROW(SplitStacked(PointCloud{}, kTable, o), std::invalid_argument);
  EXPECT_THROW(SplitStacked(PointCloud{}, Eigen::Vector4d(0, 0, 2, 0)), std::invalid_argument);
  PointCloud short_of_normals;
  short_of_normals.points.assign(3, Eigen::Vector3f::Zero());
  short_of_normals.normals.assign(2, Eigen::Vector3f::UnitZ());
  EXPECT_THROW(SplitStacked(short_of_normals, kTable), std::invalid_argument);
}

}  // namespace
}  // namespace perception
