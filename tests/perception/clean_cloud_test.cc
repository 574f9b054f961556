#include "perception/clean_cloud.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <random>
#include <string>

#include "perception/load_cloud.h"
#include "tests/common/test_util.h"

namespace perception {
namespace {

// A 20 x 20 cm plane 0.8 m in front of the sensor, tilted 30 deg about x, sampled every 2 mm with
// 0.1 mm noise along its normal, plus `outliers` points 4-8 cm off it on either side.
struct Plane {
  PointCloud cloud;
  Eigen::Vector3f nhat_C;  // unit normal, facing the sensor
  Eigen::Vector3f p_CO;    // a point on the plane
};

Plane MakePlane(int outliers) {
  Plane pl;
  const float tilt = 30.f * static_cast<float>(M_PI) / 180.f;
  const Eigen::Vector3f u(1, 0, 0), v(0, std::cos(tilt), std::sin(tilt));
  pl.nhat_C = v.cross(u).normalized();
  pl.p_CO = Eigen::Vector3f(0, 0, 0.8f);
  if (pl.nhat_C.dot(-pl.p_CO) < 0) pl.nhat_C = -pl.nhat_C;
  std::mt19937 rng(42);
  // 0.1 mm: well below the voxel so the 2 deg bound tests the estimator; at 0.3 mm the worst of
  // ~4400 normals reaches 1.8 deg (radius) and 2.7 deg (30 neighbours) from noise alone.
  std::normal_distribution<float> noise(0.f, 0.0001f);
  for (int i = 0; i < 100; ++i) {
    for (int j = 0; j < 100; ++j) {
      pl.cloud.points.push_back(pl.p_CO + (-0.1f + 0.002f * i) * u + (-0.1f + 0.002f * j) * v +
                                noise(rng) * pl.nhat_C);
    }
  }
  std::uniform_real_distribution<float> along(-0.08f, 0.08f), off(0.04f, 0.08f);
  for (int k = 0; k < outliers; ++k) {
    const float side = k % 2 == 0 ? 1.f : -1.f;
    pl.cloud.points.push_back(pl.p_CO + along(rng) * u + along(rng) * v +
                              side * off(rng) * pl.nhat_C);
  }
  return pl;
}

TEST(CleanCloudTest, PlaneLosesItsFarOutliersAndGetsItsNormal) {
  constexpr int kOutliers = 12;
  constexpr float kOnPlaneTol = 0.005f;  // 5 mm: noise is 0.1 mm, outliers sit >= 40 mm off
  const double kNormalTolRad = 2.0 * M_PI / 180.0;  // the stated 2 deg
  const Plane pl = MakePlane(kOutliers);
  CleanOptions by_k;
  by_k.normal_k = 30;  // about the 1.5 cm radius neighbourhood at 3 mm spacing
  for (const CleanOptions& o : {CleanOptions{}, by_k}) {
    SCOPED_TRACE(o.normal_k > 0 ? "k neighbours" : "radius");
    const CleanResult r = CleanCloud(pl.cloud, o);
    EXPECT_EQ(r.input, 10000u + kOutliers);
    EXPECT_EQ(r.after_crop, r.input);
    EXPECT_LT(r.after_voxel, r.after_crop);  // 2 mm samples into 3 mm voxels
    EXPECT_EQ(r.after_voxel - r.after_outliers, static_cast<size_t>(kOutliers)) << r.message;
    ASSERT_EQ(r.cloud.size(), r.after_outliers - r.without_normal);
    ASSERT_TRUE(r.cloud.has_normals());
    ASSERT_EQ(r.cloud.normals.size(), r.cloud.size());
    for (size_t i = 0; i < r.cloud.size(); ++i) {
      const Eigen::Vector3f& p = r.cloud.points[i];
      ASSERT_LT(std::abs((p - pl.p_CO).dot(pl.nhat_C)), kOnPlaneTol) << "point " << i;
      const double angle =
          std::acos(std::clamp(static_cast<double>(r.cloud.normals[i].dot(pl.nhat_C)), -1.0, 1.0));
      EXPECT_LT(angle, kNormalTolRad) << "point " << i;
    }
  }
}

// A subset's normals and neighbour distances are the whole cloud's for those points, on any
// number of threads; the distances are the brute-force ones.
TEST(CloudNeighboursTest, SubsetStatisticsAreTheWholeCloudsOnAnyThreads) {
  const Plane pl = MakePlane(12);
  const CloudNeighbours nb(pl.cloud.points);
  const int n = static_cast<int>(pl.cloud.size());
  std::vector<int> all(n), subset;
  for (int i = 0; i < n; ++i) all[i] = i;
  for (int i = n - 1; i >= 0; i -= 7) subset.push_back(i);  // out of order on purpose
  const auto whole = nb.Normals(all, 0.015);
  const auto part1 = nb.Normals(subset, 0.015, 0, 1), part2 = nb.Normals(subset, 0.015, 0, 2);
  ASSERT_EQ(part1.size(), subset.size());
  int faced = 0;
  for (size_t j = 0; j < subset.size(); ++j) {
    EXPECT_TRUE(part1[j].isApprox(whole[subset[j]], 1e-5f) ||
                (part1[j].isZero() && whole[subset[j]].isZero()))
        << j;
    EXPECT_EQ(part1[j], part2[j]) << j;  // threads split the indices, not the work per point
    if (!part1[j].isZero()) {
      EXPECT_NEAR(part1[j].norm(), 1.f, 1e-5f);
      EXPECT_GE(part1[j].dot(-pl.cloud.points[subset[j]]), 0.f);
      faced += std::acos(std::min(1.f, part1[j].dot(pl.nhat_C))) < 2 * M_PI / 180;
    }
  }
  EXPECT_GT(faced, static_cast<int>(subset.size()) * 9 / 10);

  constexpr int k = 6;
  const auto d1 = nb.MeanNeighbourDistances(subset, k, 1), d2 = nb.MeanNeighbourDistances(subset, k, 2);
  EXPECT_EQ(d1, d2);
  for (size_t j = 0; j < subset.size(); j += 50) {
    std::vector<double> d;
    for (int q = 0; q < n; ++q) {
      if (q != subset[j]) d.push_back((pl.cloud.points[q] - pl.cloud.points[subset[j]]).norm());
    }
    std::partial_sort(d.begin(), d.begin() + k, d.end());
    double mean = 0;
    for (int q = 0; q < k; ++q) mean += d[q] / k;
    EXPECT_NEAR(d1[j], mean, 1e-6) << j;
  }
  EXPECT_THROW_MESSAGE(nb.Normals({n}, 0.015), "index");
  EXPECT_THROW_MESSAGE(nb.Normals({0}, 0.0), "radius");
  EXPECT_THROW_MESSAGE(nb.Normals({0}, 0.015, 2), "k");
  EXPECT_THROW_MESSAGE(nb.Normals({0}, 0.015, 0, 0), "threads");
  EXPECT_THROW_MESSAGE(nb.MeanNeighbourDistances({-1}, k), "index");
  EXPECT_THROW_MESSAGE(nb.MeanNeighbourDistances({0}, 0), "k");
  EXPECT_THROW_MESSAGE(nb.MeanNeighbourDistances({0}, k, 0), "threads");
  EXPECT_THROW_MESSAGE(nb.MeanNeighbourDistances({}, k, 0), "threads");
  EXPECT_TRUE(CloudNeighbours({}).Normals({}, 0.015).empty());
}

// A sparse scan's rows on a flat face, 25 mm apart (more than the 15 mm radius), 3 mm between
// returns along a row, +-1 mm of range noise: alone, a row gives a line and no normal; widened,
// the neighbourhood spans the rows and gives the face's.
TEST(CloudNeighboursTest, ScanRowsFartherApartThanTheRadiusGetTheirFacesNormal) {
  std::vector<Eigen::Vector3f> points;
  uint32_t state = 7;
  for (int r = 0; r < 9; ++r) {
    for (int i = 0; i < 60; ++i) {
      state = state * 1664525u + 1013904223u;
      const float noise = 0.002f * (static_cast<float>(state >> 8) / 16777216.f - 0.5f);
      points.emplace_back(-0.09f + 0.003f * i, -0.1f + 0.025f * r, 1.f + noise);
    }
  }
  const CloudNeighbours nb(points);
  std::vector<int> all(points.size());
  for (size_t i = 0; i < all.size(); ++i) all[i] = static_cast<int>(i);
  auto within = [&](const std::vector<Eigen::Vector3f>& normals) {
    int good = 0;
    for (const auto& n : normals) good += !n.isZero() && -n.z() > std::cos(5 * M_PI / 180);
    return good;
  };
  const int n = static_cast<int>(points.size());
  const auto widened = nb.Normals(all, 0.015, 0, 1, 0.06);
  EXPECT_GE(within(widened), n * 95 / 100);
  EXPECT_EQ(widened, nb.Normals(all, 0.015, 0, 2, 0.06));
  EXPECT_LT(within(nb.Normals(all, 0.015)), n / 2);  // the rows alone
  // A surface whose neighbourhoods are patches keeps PCL's normals (a point with too few
  // neighbours for one may now get one).
  const Plane pl = MakePlane(12);
  const CloudNeighbours dense(pl.cloud.points);
  std::vector<int> some;
  for (int i = 0; i < static_cast<int>(pl.cloud.size()); i += 11) some.push_back(i);
  const auto a = dense.Normals(some, 0.015), b = dense.Normals(some, 0.015, 0, 1, 0.06);
  int kept = 0;
  for (size_t j = 0; j < some.size(); ++j) {
    if (a[j].isZero()) continue;
    EXPECT_TRUE(a[j].isApprox(b[j], 1e-4f))
        << j << ": " << a[j].transpose() << " vs " << b[j].transpose();
    ++kept;
  }
  EXPECT_GT(kept, static_cast<int>(some.size()) * 9 / 10);
  EXPECT_THROW_MESSAGE(nb.Normals({0}, 0.015, 0, 1, -1), "max_radius");
}

// The mean distances are the kd-tree's to the bit, wherever a point is: on dense surfaces (the
// grid's blocks settle them), alone far out or in a sparse patch (the blocks cannot: the tree
// does), on a duplicate. Reference: every squared distance in float as FLANN's L2_Simple sums it,
// ascending, the point's own 0 left out, the square roots summed in order.
TEST(CloudNeighboursTest, MeanNeighbourDistancesAreExactEverywhere) {
  std::vector<Eigen::Vector3f> pts = MakePlane(40).cloud.points;
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> unit(-1.f, 1.f);
  for (int i = 0; i < 3000; ++i) {  // a sphere of 5 cm, 2-3 mm apart
    Eigen::Vector3f d(unit(rng), unit(rng), unit(rng));
    if (d.norm() < 0.1f) continue;
    pts.push_back(Eigen::Vector3f(0.3f, 0.1f, 0.9f) + 0.05f * d.normalized());
  }
  for (int i = 0; i < 30; ++i) {  // sparse points far out
    pts.push_back(Eigen::Vector3f(-0.5f + 0.03f * i, 0.4f + 0.002f * i, 1.2f));
  }
  pts.push_back(pts[123]);  // a duplicate
  const int n = static_cast<int>(pts.size());
  const CloudNeighbours nb(pts);
  std::vector<int> all(n);
  for (int i = 0; i < n; ++i) all[i] = i;
  for (int k : {1, 8, 20}) {
    const std::vector<double> got = nb.MeanNeighbourDistances(all, k, 2);
    ASSERT_EQ(got.size(), all.size());
    for (int i = 0; i < n; i += (i < n - 200 ? 7 : 1)) {  // every far point and the duplicate
      std::vector<float> d2(n);
      for (int q = 0; q < n; ++q) {
        const float dx = pts[i].x() - pts[q].x(), dy = pts[i].y() - pts[q].y(),
                    dz = pts[i].z() - pts[q].z();
        d2[q] = dx * dx + dy * dy + dz * dz;
      }
      std::partial_sort(d2.begin(), d2.begin() + k + 1, d2.end());
      double sum = 0;
      for (int q = 1; q <= k; ++q) sum += std::sqrt(static_cast<double>(d2[q]));
      EXPECT_EQ(got[i], sum / k) << "point " << i << ", k " << k;
    }
  }
  // A cloud with fewer points than k + 1: the mean over all the others.
  const CloudNeighbours three({{0, 0, 1}, {0.01f, 0, 1}, {0, 0.02f, 1}});
  const std::vector<double> d = three.MeanNeighbourDistances({0, 1, 2}, 20);
  EXPECT_NEAR(d[0], (0.01 + 0.02) / 2, 1e-9);
  EXPECT_NEAR(d[1], (0.01 + std::sqrt(0.0005)) / 2, 1e-9);
}

TEST(CleanCloudTest, CropKeepsTheClosedRangeInterval) {
  PointCloud c;
  for (float z : {0.05f, 0.1f, 0.5f, 1.999f, 2.0f, 2.5f}) c.points.emplace_back(0.f, 0.f, z);
  c.points.emplace_back(1.2f, 0.f, 1.2f);  // range 1.697: inside
  c.points.emplace_back(1.5f, 0.f, 1.5f);  // range 2.121: outside
  CleanOptions o;
  o.min_range = 0.1;  // the default 0 keeps everything near the origin
  o.voxel_size = 0;
  o.outlier_mean_k = 0;
  o.normal_k = 3;  // every kept point gets neighbours, however far
  const CleanResult r = CleanCloud(c, o);
  EXPECT_EQ(r.after_crop, 5u);  // 0.1, 0.5, 1.999, 2.0 and (1.2, 0, 1.2)
  EXPECT_EQ(r.after_voxel, 5u);
  EXPECT_EQ(r.after_outliers, 5u);
}

TEST(CleanCloudTest, NothingInRangeGivesAnEmptyCloudAndSaysWhy) {
  PointCloud far;
  for (int i = 0; i < 50; ++i) far.points.emplace_back(0.01f * i, 0.f, 3.f);
  const CleanResult r = CleanCloud(far);
  EXPECT_TRUE(r.cloud.empty());
  EXPECT_EQ(r.input, 50u);
  EXPECT_EQ(r.after_crop, 0u);
  EXPECT_NE(r.message.find("range crop"), std::string::npos) << r.message;

  const CleanResult none = CleanCloud(PointCloud{});
  EXPECT_TRUE(none.cloud.empty());
  EXPECT_FALSE(none.message.empty());
}

TEST(CleanCloudTest, IsolatedPointsWithoutNeighboursAreCountedNotReturned) {
  PointCloud sparse;  // 10 cm apart: no neighbour within the 1.5 cm normal radius
  for (int i = 0; i < 5; ++i) sparse.points.emplace_back(0.1f * i, 0.f, 1.f);
  CleanOptions o;
  o.outlier_mean_k = 0;
  const CleanResult r = CleanCloud(sparse, o);
  EXPECT_TRUE(r.cloud.empty());
  EXPECT_EQ(r.without_normal, 5u);
  EXPECT_NE(r.message.find("normal"), std::string::npos) << r.message;
}

TEST(CleanCloudTest, VoxelGridWorksWhenItsIndexWouldOverflow) {
  // 0.2 mm voxels over a ~3.4 m box: 1.7e4^3 cells overflow pcl::VoxelGrid's int32 index, which
  // would otherwise return its input unchanged. Each pair of points shares one voxel.
  constexpr double kLeaf = 0.0002;
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> cell(-8000, 8000);
  PointCloud c;
  std::vector<Eigen::Vector3f> centroids;
  for (int i = 0; i < 400; ++i) {
    const Eigen::Vector3d corner = kLeaf * Eigen::Vector3d(cell(rng), cell(rng), cell(rng) + 9000);
    const Eigen::Vector3d a = corner + kLeaf * Eigen::Vector3d(0.3, 0.3, 0.3);
    const Eigen::Vector3d b = corner + kLeaf * Eigen::Vector3d(0.7, 0.6, 0.5);
    c.points.push_back(a.cast<float>());
    c.points.push_back(b.cast<float>());
  }
  CleanOptions o;
  o.voxel_size = kLeaf;
  o.max_range = 10;
  o.outlier_mean_k = 0;
  o.normal_k = 3;
  const CleanResult r = CleanCloud(c, o);
  EXPECT_EQ(r.after_crop, 800u);
  EXPECT_EQ(r.after_voxel, 400u);
}

TEST(CleanCloudTest, InvalidOptionsNameTheField) {
  struct Case {
    const char* field;
    CleanOptions options;
  };
  std::vector<Case> cases(8);
  cases[0] = {"min_range", {}};
  cases[0].options.min_range = -1;
  cases[1] = {"max_range", {}};
  cases[1].options.min_range = 0.1;
  cases[1].options.max_range = 0.05;  // below min_range
  cases[2] = {"voxel_size", {}};
  cases[2].options.voxel_size = std::nan("");
  cases[3] = {"outlier_mean_k", {}};
  cases[3].options.outlier_mean_k = -3;
  cases[4] = {"outlier_stddev", {}};
  cases[4].options.outlier_stddev = 0;
  cases[5] = {"normal_radius", {}};
  cases[5].options.normal_radius = 0;
  cases[6] = {"normal_k", {}};
  cases[6].options.normal_k = 2;
  cases[7] = {"normal_max_radius", {}};
  cases[7].options.normal_max_radius = -0.01;
  EXPECT_TRUE(CleanOptions{}.IsValid(nullptr));
  for (const auto& c : cases) {
    std::string error;
    EXPECT_FALSE(c.options.IsValid(&error)) << c.field;
    EXPECT_NE(error.find(c.field), std::string::npos) << error;
    EXPECT_THROW_MESSAGE(CleanCloud(PointCloud{}, c.options), c.field);
  }
}

TEST(CleanCloudRecordedTest, MugSceneNormalsFaceTheSensor) {
  const std::string path = testing_util::SharedCloudPath("pcl_table_scene_mug_stereo_textured.pcd");
  SKIP_IF_SHARED_ABSENT(path);
  const LoadResult loaded = LoadCloud(path);
  const CleanResult r = CleanCloud(loaded.cloud);
  EXPECT_EQ(r.input, loaded.cloud.size());
  EXPECT_LT(r.after_crop, r.input);  // the bookshelf reaches 2.6 m
  EXPECT_LT(r.after_voxel, r.after_crop);
  EXPECT_LT(r.after_outliers, r.after_voxel);
  EXPECT_GT(r.cloud.size(), 10000u) << r.message;
  ASSERT_EQ(r.cloud.normals.size(), r.cloud.size());
  constexpr float kUnitTol = 1e-5f;  // float normalization
  for (size_t i = 0; i < r.cloud.size(); ++i) {
    const Eigen::Vector3f& p = r.cloud.points[i];
    const Eigen::Vector3f& n = r.cloud.normals[i];
    ASSERT_GT(n.dot(-p), 0.f) << "point " << i;
    ASSERT_NEAR(n.norm(), 1.f, kUnitTol);
    ASSERT_LE(p.norm(), 2.0f + 1e-6f);
  }
}

}  // namespace
}  // namespace perception
