#include "perception/clusters.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <limits>
#include <random>
#include <string>

#include "perception/clean_cloud.h"
#include "perception/load_cloud.h"
#include "perception/support_plane.h"
#include "tests/common/test_util.h"

namespace perception {
namespace {

// An nx x ny x nz block of points every `step` metres from `corner`, with 1 mm noise.
void AddBlock(const Eigen::Vector3f& corner, int nx, int ny, int nz, float step, std::mt19937* rng,
              PointCloud* c) {
  std::normal_distribution<float> noise(0.f, 0.001f);
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j)
      for (int k = 0; k < nz; ++k)
        c->points.push_back(corner + step * Eigen::Vector3f(i, j, k) +
                            Eigen::Vector3f(noise(*rng), noise(*rng), noise(*rng)));
}

// The components by brute force: every pair compared, with the float sum PCL's kd-tree uses.
std::vector<std::vector<int>> BruteForceClusters(const std::vector<Eigen::Vector3f>& p,
                                                 double tolerance) {
  const float tol = static_cast<float>(tolerance);
  const float r2 = static_cast<float>(static_cast<double>(tol) * tol);
  const int n = static_cast<int>(p.size());
  std::vector<int> label(n, -1);
  std::vector<std::vector<int>> out;
  for (int s = 0; s < n; ++s) {
    if (label[s] >= 0) continue;
    label[s] = static_cast<int>(out.size());
    std::vector<int> members{s}, todo{s};
    while (!todo.empty()) {
      const int i = todo.back();
      todo.pop_back();
      for (int j = 0; j < n; ++j) {
        if (label[j] >= 0) continue;
        float d = p[i][0] - p[j][0], d2 = d * d;
        d = p[i][1] - p[j][1];
        d2 += d * d;
        d = p[i][2] - p[j][2];
        d2 += d * d;
        if (d2 < r2) label[j] = label[s], members.push_back(j), todo.push_back(j);
      }
    }
    std::sort(members.begin(), members.end());
    out.push_back(members);
  }
  return out;
}

TEST(EuclideanClustersTest, AreTheConnectedComponentsOfPointsCloserThanTheTolerance) {
  std::mt19937 rng(31);
  for (int trial = 0; trial < 12; ++trial) {
    // Sparse to dense, around the origin (negative cells too), some points on a lattice of the
    // tolerance's edge (on cell borders) and some repeated.
    const double tol = 0.005 + 0.002 * (trial % 4);
    std::uniform_real_distribution<float> u(-0.05f, 0.05f);
    std::vector<Eigen::Vector3f> p;
    const int n = 200 + 150 * (trial % 3);
    for (int i = 0; i < n; ++i) p.emplace_back(u(rng), u(rng), u(rng));
    for (int i = 0; i < 40; ++i) {
      const float step = static_cast<float>(tol);
      p.emplace_back(step * (i % 4), step * ((i / 4) % 3), -step * (i / 12));
    }
    for (int i = 0; i < 10; ++i) p.push_back(p[static_cast<size_t>(7 * i)]);
    const auto expected = BruteForceClusters(p, tol);
    const auto got = EuclideanClusters(p, tol);
    ASSERT_GT(expected.size(), 5u) << "trial " << trial;
    ASSERT_LT(expected.size(), p.size()) << "trial " << trial;
    EXPECT_EQ(got, expected) << "trial " << trial << ", tolerance " << tol;
  }
}

TEST(EuclideanClustersTest, NeighboursAreStrictlyCloserAndBadPointsStandAlone) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const std::vector<Eigen::Vector3f> p = {{0.f, 0.f, 1.f},     {0.0149f, 0.f, 1.f},
                                          {0.0300f, 0.f, 1.f}, {nan, 0.f, 1.f},
                                          {1e30f, 0.f, 1.f},   {0.f, 0.0149f, 1.f}};
  // 0 - 1 and 0 - 5 are 14.9 mm apart; 1 - 2 is 15.1 mm.
  const std::vector<std::vector<int>> expected = {{0, 1, 5}, {2}, {3}, {4}};
  EXPECT_EQ(EuclideanClusters(p, 0.015), expected);
  EXPECT_EQ(EuclideanClusters(p, 0.0152).size(), 3u);  // 2 joins
  EXPECT_TRUE(EuclideanClusters({}, 0.015).empty());
  EXPECT_THROW(EuclideanClusters(p, 0.0), std::invalid_argument);
  EXPECT_THROW(EuclideanClusters(p, std::numeric_limits<double>::infinity()),
               std::invalid_argument);
}

TEST(ClusterObjectsTest, TwoSeparatedObjectsGiveTwoClustersLargestFirst) {
  std::mt19937 rng(21);
  PointCloud c;
  // 5 mm spacing (+-1 mm noise) stays within the 1 cm tolerance; the 10 cm gap does not.
  AddBlock({0.1f, 0.f, 0.8f}, 6, 6, 10, 0.005f, &rng, &c);   // 360 points, right
  AddBlock({-0.1f, 0.f, 0.8f}, 8, 8, 10, 0.005f, &rng, &c);  // 640 points, left
  AddBlock({0.f, 0.2f, 0.8f}, 3, 3, 3, 0.005f, &rng, &c);    // 27 points: noise
  const ClusterResult r = ClusterObjects(c);
  ASSERT_EQ(r.objects.size(), 2u) << r.message;
  EXPECT_EQ(r.objects[0].size(), 640u);
  EXPECT_EQ(r.objects[1].size(), 360u);
  EXPECT_LT(r.objects[0].points[0].x(), 0.f);
  EXPECT_TRUE(r.obstacles.empty());
  ASSERT_EQ(r.object_indices.size(), 2u);
  for (size_t i = 0; i < 2; ++i) {
    ASSERT_EQ(r.object_indices[i].size(), r.objects[i].size());
    for (size_t k = 0; k < r.objects[i].size(); ++k) {
      ASSERT_EQ(r.objects[i].points[k], c.points[r.object_indices[i][k]]);
    }
  }
  EXPECT_NE(r.message.find("27 points"), std::string::npos) << r.message;
}

TEST(ClusterObjectsTest, EqualSizesAreOrderedByCentroidX) {
  std::mt19937 rng(22);
  PointCloud c;
  AddBlock({0.2f, 0.f, 0.8f}, 5, 5, 5, 0.005f, &rng, &c);
  AddBlock({-0.2f, 0.f, 0.8f}, 5, 5, 5, 0.005f, &rng, &c);
  AddBlock({0.f, 0.f, 0.8f}, 5, 5, 5, 0.005f, &rng, &c);
  const ClusterResult r = ClusterObjects(c);
  ASSERT_EQ(r.objects.size(), 3u) << r.message;
  EXPECT_LT(r.objects[0].points[0].x(), -0.1f);
  EXPECT_LT(std::abs(r.objects[1].points[0].x()), 0.05f);
  EXPECT_GT(r.objects[2].points[0].x(), 0.1f);
}

TEST(ClusterObjectsTest, ClusterCutByTheImageBorderIsAnObstacle) {
  std::mt19937 rng(29);
  PointCloud c;
  AddBlock({0.2f, 0.f, 0.8f}, 6, 6, 6, 0.005f, &rng, &c);   // 216 points, x/z up to ~0.28
  AddBlock({-0.1f, 0.f, 0.8f}, 5, 5, 5, 0.005f, &rng, &c);  // 125 points, well inside
  const std::optional<Eigen::Vector4d> view = ViewBounds(c);
  ASSERT_TRUE(view.has_value());
  // The view is the whole cloud here, so the first block touches its right edge; widen the view
  // on the left so the second does not touch the left edge.
  Eigen::Vector4d bounds = *view;
  bounds[0] -= 0.1;
  bounds[1] -= 0.1;
  bounds[3] += 0.1;
  ClusterOptions o;
  o.view_bounds = bounds;
  const ClusterResult r = ClusterObjects(c, o);
  ASSERT_EQ(r.objects.size(), 1u) << r.message;
  EXPECT_EQ(r.objects[0].size(), 125u);
  ASSERT_EQ(r.obstacles.size(), 1u);
  EXPECT_EQ(r.obstacle_reasons[0], "cut by the image border");
  EXPECT_EQ(r.obstacle_cut_only, std::vector<bool>{true});
  EXPECT_EQ(r.view_bounds, bounds);
  EXPECT_TRUE(TouchesViewBorder(c, r.obstacle_indices[0], bounds, o.border_margin));
  EXPECT_FALSE(TouchesViewBorder(c, r.object_indices[0], bounds, o.border_margin));
  // Without the view, both are objects.
  EXPECT_EQ(ClusterObjects(c).objects.size(), 2u);
}

TEST(ClusterObjectsTest, ClusterTooLargeToGraspIsAnObstacleWithItsReason) {
  std::mt19937 rng(23);
  PointCloud c;
  AddBlock({-0.3f, 0.f, 0.8f}, 100, 4, 1, 0.005f, &rng, &c);  // a 0.5 m bar: 400 points
  AddBlock({0.f, 0.1f, 0.8f}, 5, 5, 5, 0.005f, &rng, &c);     // a 2 cm cube: 125 points
  const ClusterResult r = ClusterObjects(c);
  ASSERT_EQ(r.objects.size(), 1u) << r.message;
  EXPECT_EQ(r.objects[0].size(), 125u);
  ASSERT_EQ(r.obstacles.size(), 1u) << r.message;
  EXPECT_EQ(r.obstacles[0].size(), 400u);
  ASSERT_EQ(r.obstacle_reasons.size(), 1u);
  EXPECT_NE(r.obstacle_reasons[0].find("max_object_extent"), std::string::npos)
      << r.obstacle_reasons[0];
  EXPECT_EQ(r.obstacle_cut_only, std::vector<bool>{false}) << "too large, not only cut";

  ClusterOptions few;
  few.max_size = 200;  // the cube stays an object; the bar is now too many points as well
  const ClusterResult f = ClusterObjects(c, few);
  ASSERT_EQ(f.obstacles.size(), 1u);
  EXPECT_NE(f.obstacle_reasons[0].find("max_size"), std::string::npos) << f.obstacle_reasons[0];
  EXPECT_EQ(f.objects.size(), 1u);
}

TEST(ClusterObjectsTest, NormalsFollowTheirPointsAndEmptyInputGivesNothing) {
  PointCloud c;
  for (int i = 0; i < 150; ++i) {
    c.points.emplace_back(0.002f * i, 0.f, 1.f);
    c.normals.emplace_back(0.f, static_cast<float>(i) / 150.f, -1.f);
  }
  const ClusterResult r = ClusterObjects(c);
  ASSERT_EQ(r.objects.size(), 1u);
  ASSERT_EQ(r.objects[0].normals.size(), 150u);
  for (size_t i = 0; i < 150; ++i) {
    const size_t src = static_cast<size_t>(std::lround(r.objects[0].points[i].x() / 0.002f));
    EXPECT_EQ(r.objects[0].normals[i], c.normals[src]);
  }
  EXPECT_TRUE(ClusterObjects(PointCloud{}).objects.empty());
}

TEST(ClusterObjectsTest, InvalidOptionsNameTheField) {
  struct Case {
    const char* field;
    ClusterOptions options;
  };
  std::vector<Case> cases(4);
  cases[0] = {"tolerance", {}};
  cases[0].options.tolerance = -1;
  cases[1] = {"min_size", {}};
  cases[1].options.min_size = 0;
  cases[2] = {"max_size", {}};
  cases[2].options.max_size = 50;
  cases[3] = {"max_object_extent", {}};
  cases[3].options.max_object_extent = std::nan("");
  EXPECT_TRUE(ClusterOptions{}.IsValid(nullptr));
  for (const auto& c : cases) {
    std::string error;
    EXPECT_FALSE(c.options.IsValid(&error)) << c.field;
    EXPECT_NE(error.find(c.field), std::string::npos) << error;
    EXPECT_THROW_MESSAGE(ClusterObjects(PointCloud{}, c.options), c.field);
  }
}

TEST(ClusterObjectsRecordedTest, Learn33HasAtLeastTwoObjects) {
  const std::string path = testing_util::SharedCloudPath("mosd_learn33_cylinders.pcd");
  SKIP_IF_SHARED_ABSENT(path);
  const CleanResult clean = CleanCloud(LoadCloud(path).cloud);
  const SupportResult support = FindSupport(clean.cloud);
  ASSERT_TRUE(support.found) << support.message;
  const ClusterResult r = ClusterObjects(support.above);
  // PROVENANCE.md: five objects (a tin, a container, a bowl, two mugs); a naive 15 mm pass gives
  // six clusters because the bowl splits.
  EXPECT_GE(r.objects.size(), 2u) << r.message;
  for (const auto& o : r.objects) EXPECT_GE(o.size(), 100u);
}

}  // namespace
}  // namespace perception
