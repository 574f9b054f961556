#include "perception/support_plane.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "perception/clean_cloud.h"
#include "perception/load_cloud.h"
#include "tests/common/test_util.h"

namespace perception {
namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr float kNoise = 0.001f;  // 1 mm, isotropic, as the brief's depth noise

// A table frame T in the sensor frame C: origin p_CT on the table, unit axes ex, ey in the table
// and ez = up (the table normal facing the sensor). The table is tilted `tilt` from the optical
// −y axis toward the sensor, as seen by a camera looking down at it.
struct Table {
  Eigen::Vector3f p_CT, ex, ey, ez;
  Eigen::Vector3f At(float x, float y, float z) const { return p_CT + x * ex + y * ey + z * ez; }
  double d() const { return -ez.cast<double>().dot(p_CT.cast<double>()); }
};

Table MakeTable(double tilt) {
  Table t;
  const float c = static_cast<float>(std::cos(tilt)), s = static_cast<float>(std::sin(tilt));
  t.ez = Eigen::Vector3f(0, -c, -s);
  t.ex = Eigen::Vector3f(1, 0, 0);
  t.ey = t.ez.cross(t.ex);
  t.p_CT = Eigen::Vector3f(0, 0.3f, 1.0f);
  return t;
}

struct Scene {
  PointCloud cloud;
  size_t table_points = 0;
  size_t object_points_over_1cm = 0;  // object points whose true height is > 1 cm
  size_t object_points = 0;
};

class Builder {
 public:
  explicit Builder(unsigned seed) : rng_(seed), noise_(0.f, kNoise) {}
  // Adds p with normal n if the surface faces the sensor at the origin.
  bool Add(const Eigen::Vector3f& p, const Eigen::Vector3f& n, PointCloud* c) {
    if (n.dot(-p) <= 0) return false;
    c->points.push_back(p + Eigen::Vector3f(noise_(rng_), noise_(rng_), noise_(rng_)));
    c->normals.push_back(n);
    return true;
  }

 private:
  std::mt19937 rng_;
  std::normal_distribution<float> noise_;
};

// A 1 m x 1 m table sampled every 5 mm; optionally a box (8 x 6 x 12 cm) at table (-0.15, 0) and a
// cylinder (r 3.5 cm, h 10 cm) at (0.15, 0.05), their sensor-facing sides and tops every 3 mm.
Scene MakeScene(const Table& t, bool objects, Builder* b) {
  Scene s;
  for (int i = 0; i <= 200; ++i) {
    for (int j = 0; j <= 200; ++j) {
      s.table_points += b->Add(t.At(-0.5f + 0.005f * i, -0.5f + 0.005f * j, 0), t.ez, &s.cloud);
    }
  }
  if (!objects) return s;
  auto add_object = [&](float x, float y, float z, const Eigen::Vector3f& n) {
    if (b->Add(t.At(x, y, z), n, &s.cloud)) {
      ++s.object_points;
      if (z > 0.01f) ++s.object_points_over_1cm;
    }
  };
  const float bx = -0.15f, by = 0.f, hx = 0.04f, hy = 0.03f, bh = 0.12f;
  for (float u = -1; u <= 1.0001f; u += 0.003f / hx) {
    for (float z = 0; z <= bh; z += 0.003f) {
      add_object(bx + u * hx, by - hy, z, -t.ey);
      add_object(bx + u * hx, by + hy, z, t.ey);
    }
  }
  for (float v = -1; v <= 1.0001f; v += 0.003f / hy) {
    for (float z = 0; z <= bh; z += 0.003f) {
      add_object(bx - hx, by + v * hy, z, -t.ex);
      add_object(bx + hx, by + v * hy, z, t.ex);
    }
    for (float u = -1; u <= 1.0001f; u += 0.003f / hx)
      add_object(bx + u * hx, by + v * hy, bh, t.ez);
  }
  const float cx = 0.15f, cy = 0.05f, r = 0.035f, ch = 0.10f;
  for (int k = 0; k < 72; ++k) {
    const float a = static_cast<float>(2 * M_PI * k / 72);
    const Eigen::Vector3f n = std::cos(a) * t.ex + std::sin(a) * t.ey;
    for (float z = 0; z <= ch; z += 0.003f)
      add_object(cx + r * std::cos(a), cy + r * std::sin(a), z, n);
  }
  for (float x = -r; x <= r; x += 0.003f) {
    for (float y = -r; y <= r; y += 0.003f) {
      if (x * x + y * y <= r * r) add_object(cx + x, cy + y, ch, t.ez);
    }
  }
  return s;
}

// True if p (in C) lies over the box's or the cylinder's footprint, with a 5 mm margin (5 sigma).
bool OverAnObject(const Table& t, const Eigen::Vector3f& p) {
  const Eigen::Vector3f q = p - t.p_CT;
  const float x = q.dot(t.ex), y = q.dot(t.ey);
  constexpr float m = 0.005f;
  const bool box = std::abs(x + 0.15f) <= 0.04f + m && std::abs(y) <= 0.03f + m;
  const bool cyl = std::hypot(x - 0.15f, y - 0.05f) <= 0.035f + m;
  return box || cyl;
}

double NormalAngle(const SupportResult& r, const Table& t) {
  return std::acos(std::clamp(r.plane.head<3>().dot(t.ez.cast<double>()), -1.0, 1.0));
}

constexpr double kNormalTolRad = 1.0 * kDeg;  // the stated 1 deg
constexpr double kOffsetTol = 0.005;          // the stated 5 mm

TEST(SupportPlaneTest, FindsTiltedTableAndKeepsOnlyTheObjectsAbove) {
  for (const double tilt : {35.0 * kDeg, 10.0 * kDeg}) {
    SCOPED_TRACE("tilt " + std::to_string(tilt / kDeg) + " deg");
    const Table t = MakeTable(tilt);
    Builder b(7);
    const Scene s = MakeScene(t, true, &b);
    const SupportResult r = FindSupport(s.cloud);
    ASSERT_TRUE(r.found) << r.message;
    EXPECT_NEAR(r.plane.head<3>().norm(), 1.0, 1e-9);
    EXPECT_GT(r.plane[3], 0.0);
    EXPECT_LT(NormalAngle(r, t), kNormalTolRad) << r.message;
    EXPECT_NEAR(r.plane[3], t.d(), kOffsetTol);
    EXPECT_GE(r.inliers.size(), s.table_points * 9 / 10) << r.message;
    EXPECT_TRUE(std::is_sorted(r.inliers.begin(), r.inliers.end()));
    ASSERT_EQ(r.above.normals.size(), r.above.size());
    for (const auto& p : r.above.points) ASSERT_TRUE(OverAnObject(t, p)) << p.transpose();
    ASSERT_EQ(r.above_indices.size(), r.above.size());
    for (size_t k = 0; k < r.above.size(); ++k) {
      ASSERT_EQ(r.above.points[k], s.cloud.points[r.above_indices[k]]);
    }
    EXPECT_TRUE(std::is_sorted(r.above_indices.begin(), r.above_indices.end()));
    EXPECT_GE(r.above.size(), s.object_points_over_1cm);
    EXPECT_LE(r.above.size(), s.object_points);
  }
}

TEST(SupportPlaneTest, PrefersTheTableOverALargerWallAndALowerFloor) {
  const Table t = MakeTable(35.0 * kDeg);
  {
    SCOPED_TRACE("wall");
    Builder b(11);
    Scene s = MakeScene(t, true, &b);
    // A 1.4 m x 1 m wall standing at the table's back edge (more points than the table, so RANSAC
    // finds it first), facing the sensor.
    for (int i = 0; i <= 280; ++i)
      for (int k = 0; k <= 200; ++k)
        b.Add(t.At(-0.7f + 0.005f * i, 0.5f, 0.005f * k), -t.ey, &s.cloud);
    const SupportResult r = FindSupport(s.cloud);
    ASSERT_TRUE(r.found) << r.message;
    EXPECT_LT(NormalAngle(r, t), kNormalTolRad) << r.message;
    EXPECT_NEAR(r.plane[3], t.d(), kOffsetTol) << r.message;
  }
  {
    SCOPED_TRACE("floor");
    Builder b(13);
    Scene s = MakeScene(t, true, &b);
    // A 2 m x 2 m floor 0.72 m below the table (beyond max_height), parallel to it.
    for (int i = 0; i <= 250; ++i)
      for (int j = 0; j <= 250; ++j)
        b.Add(t.At(-1.f + 0.008f * i, -1.f + 0.008f * j, -0.72f), t.ez, &s.cloud);
    const SupportResult r = FindSupport(s.cloud);
    ASSERT_TRUE(r.found) << r.message;
    EXPECT_LT(NormalAngle(r, t), kNormalTolRad) << r.message;
    EXPECT_NEAR(r.plane[3], t.d(), kOffsetTol) << r.message;
  }
}

TEST(SupportPlaneTest, SingleSphereHasNoSupportAndEverythingIsAbove) {
  Builder b(5);
  PointCloud c;
  const Eigen::Vector3f centre(0.02f, 0.01f, 0.8f);
  constexpr float kRadius = 0.06f;
  for (int i = 0; i <= 60; ++i) {
    for (int k = 0; k < 120; ++k) {
      const float th = static_cast<float>(M_PI * i / 60), ph = static_cast<float>(M_PI * k / 60);
      const Eigen::Vector3f n(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph),
                              std::cos(th));
      b.Add(centre + kRadius * n, n, &c);
    }
  }
  ASSERT_GT(c.size(), 3000u);
  const SupportResult r = FindSupport(c);
  EXPECT_FALSE(r.found) << r.message;
  EXPECT_EQ(r.above.size(), c.size());
  ASSERT_EQ(r.above_indices.size(), c.size());
  EXPECT_EQ(r.above_indices.back(), static_cast<int>(c.size()) - 1);
  EXPECT_TRUE(r.inliers.empty());
  EXPECT_NE(r.message.find("no supporting plane"), std::string::npos) << r.message;

  const SupportResult none = FindSupport(PointCloud{});
  EXPECT_FALSE(none.found);
  EXPECT_TRUE(none.above.empty());
}

// The three faces of a 20 x 15 x 10 cm box that a sensor sees from beside its corner, alone: its
// largest face has no feet inside it (the other faces touch it only at its edge), so it is no
// support, with the sensor's up rule or the objects'.
TEST(SupportPlaneTest, ALoneBoxsLargestFaceIsNoSupport) {
  Builder b(17);
  PointCloud c;
  const Eigen::Vector3f corner(-0.05f, 0.05f, 0.7f);
  const Eigen::Vector3f ex = Eigen::Vector3f(1, 0, 0.4f).normalized();
  const Eigen::Vector3f ey = Eigen::Vector3f(0, -1, 0.3f).normalized();
  const Eigen::Vector3f ez = ex.cross(ey).normalized();
  const Eigen::Vector3f ey2 = ez.cross(ex);
  const Eigen::Vector3f sides(0.20f, 0.15f, 0.10f);
  // The box spans corner + [0, sides] along (ex, ey2, -ez); its faces at the corner face the
  // sensor (their outward normals -ex, -ey2 and ez point back toward the origin or not: Add
  // keeps only the faces that do).
  for (float u = 0; u <= sides.x(); u += 0.003f) {
    for (float v = 0; v <= sides.y(); v += 0.003f) {
      b.Add(corner + u * ex + v * ey2, ez, &c);
      b.Add(corner + u * ex + v * ey2 - sides.z() * ez, -ez, &c);
    }
    for (float w = 0; w <= sides.z(); w += 0.003f) {
      b.Add(corner + u * ex - w * ez, -ey2, &c);
      b.Add(corner + u * ex + sides.y() * ey2 - w * ez, ey2, &c);
    }
  }
  for (float v = 0; v <= sides.y(); v += 0.003f) {
    for (float w = 0; w <= sides.z(); w += 0.003f) {
      b.Add(corner + v * ey2 - w * ez, -ex, &c);
      b.Add(corner + sides.x() * ex + v * ey2 - w * ez, ex, &c);
    }
  }
  ASSERT_GT(c.size(), 3000u);
  for (const auto side : {SupportOptions::UpSide::kSensor, SupportOptions::UpSide::kObjects}) {
    SupportOptions o;
    o.up_side = side;
    o.max_tilt = side == SupportOptions::UpSide::kObjects ? M_PI : o.max_tilt;
    const SupportResult r = FindSupport(c, o);
    EXPECT_FALSE(r.found) << r.message;
    EXPECT_EQ(r.above.size(), c.size());
    EXPECT_NE(r.message.find("nothing stands on it"), std::string::npos) << r.message;
  }
}

// Points and normals moved by X (e.g. from the sensor frame into a z-up world frame).
PointCloud Moved(const PointCloud& c, const Eigen::Isometry3f& X) {
  PointCloud out;
  for (size_t i = 0; i < c.size(); ++i) {
    out.points.push_back(X * c.points[i]);
    out.normals.push_back(X.linear() * c.normals[i]);
  }
  return out;
}

// With up from the data, the table is found in any frame and turned toward what stands on it,
// also when the frame's origin lies below the table (a robot's base) and the table is vertical in
// the frame's axes.
TEST(SupportPlaneTest, UpFromTheObjectsFindsTheTableInAnyFrame) {
  const Table t = MakeTable(35.0 * kDeg);
  Builder b(19);
  const Scene s = MakeScene(t, true, &b);
  SupportOptions o;
  o.up_side = SupportOptions::UpSide::kObjects;
  o.max_tilt = M_PI;
  for (const auto& [name, X] : std::vector<std::pair<std::string, Eigen::Isometry3f>>{
           {"sensor frame", Eigen::Isometry3f::Identity()},
           {"origin 1.4 m below the table",
            Eigen::Translation3f(1.4f * t.ez) * Eigen::Isometry3f::Identity()},
           {"turned and moved",
            Eigen::Translation3f(0.3f, -2.f, 0.5f) *
                Eigen::AngleAxisf(2.1f, Eigen::Vector3f(0.2f, 1.f, -0.4f).normalized())}}) {
    SCOPED_TRACE(name);
    const PointCloud cloud = Moved(s.cloud, X);
    const SupportResult r = FindSupport(cloud, o);
    ASSERT_TRUE(r.found) << r.message;
    const Eigen::Vector3d up = (X.linear() * t.ez).cast<double>();
    EXPECT_LT(std::acos(std::clamp(r.plane.head<3>().dot(up), -1.0, 1.0)), kNormalTolRad)
        << r.message;
    const Eigen::Vector3d on = (X * t.p_CT).cast<double>();
    EXPECT_NEAR(r.plane.head<3>().dot(on) + r.plane[3], 0.0, kOffsetTol);
    EXPECT_GE(r.above.size(), s.object_points_over_1cm);
    EXPECT_LE(r.above.size(), s.object_points);
  }
}

// A floor 0.72 m below the table with a box standing on it is larger than the table and has
// feet too: of the parallel planes that carry objects, the higher one is the support.
TEST(SupportPlaneTest, UpFromTheObjectsPrefersTheTableOverTheFloorBelowIt) {
  const Table t = MakeTable(35.0 * kDeg);
  Builder b(23);
  Scene s = MakeScene(t, true, &b);
  for (int i = 0; i <= 300; ++i)
    for (int j = 0; j <= 300; ++j)
      b.Add(t.At(-1.2f + 0.008f * i, -1.2f + 0.008f * j, -0.72f), t.ez, &s.cloud);
  // A 30 cm cube on the floor beside the table.
  for (float u = 0; u <= 0.3f; u += 0.004f)
    for (float w = 0; w <= 0.3f; w += 0.004f) {
      b.Add(t.At(0.6f + u, -0.9f, -0.72f + w), -t.ey, &s.cloud);
      b.Add(t.At(0.6f, -0.9f + u, -0.72f + w), -t.ex, &s.cloud);
      b.Add(t.At(0.6f + u, -0.9f + w, -0.42f), t.ez, &s.cloud);
    }
  SupportOptions o;
  o.up_side = SupportOptions::UpSide::kObjects;
  o.max_tilt = M_PI;
  o.max_planes = 4;
  const SupportResult r = FindSupport(s.cloud, o);
  ASSERT_TRUE(r.found) << r.message;
  EXPECT_LT(NormalAngle(r, t), kNormalTolRad) << r.message;
  EXPECT_NEAR(r.plane[3], t.d(), kOffsetTol) << r.message;
  EXPECT_NE(r.message.find("highest of"), std::string::npos) << r.message;
}

// A known plane splits the whole cloud by distance and height alone, whatever its sign and scale.
TEST(SupportPlaneTest, SplitBySupportTakesInliersByDistanceAndAboveByHeight) {
  const Table t = MakeTable(35.0 * kDeg);
  Builder b(7);
  const Scene s = MakeScene(t, true, &b);
  const Eigen::Vector4d truth(t.ez.x(), t.ez.y(), t.ez.z(), t.d());
  const SupportOptions o;
  const SupportResult r = SplitBySupport(s.cloud, -3.0 * truth, o);  // flipped and scaled
  ASSERT_TRUE(r.found);
  EXPECT_TRUE(r.plane.isApprox(truth, 1e-6)) << r.plane.transpose();
  size_t inliers = 0, above = 0;
  for (size_t i = 0; i < s.cloud.size(); ++i) {
    const double h = truth.head<3>().dot(s.cloud.points[i].cast<double>()) + truth[3];
    inliers += std::abs(h) <= o.distance_threshold;
    above += h > o.min_height && h <= o.max_height;
  }
  EXPECT_EQ(r.inliers.size(), inliers);
  EXPECT_GE(r.inliers.size(), s.table_points);  // every table point, and object feet
  EXPECT_TRUE(std::is_sorted(r.inliers.begin(), r.inliers.end()));
  EXPECT_EQ(r.above.size(), above);
  ASSERT_EQ(r.above.normals.size(), r.above.size());
  ASSERT_EQ(r.above_indices.size(), r.above.size());
  for (size_t k = 0; k < r.above.size(); ++k) {
    ASSERT_EQ(r.above.points[k], s.cloud.points[r.above_indices[k]]);
    ASSERT_TRUE(OverAnObject(t, r.above.points[k])) << r.above.points[k].transpose();
  }
  EXPECT_THROW_MESSAGE(SplitBySupport(s.cloud, Eigen::Vector4d(0, 0, 0, 1), o), "normal");
  EXPECT_THROW_MESSAGE(SplitBySupport(s.cloud, Eigen::Vector4d(0, 0, NAN, 1), o), "finite");
}

TEST(SupportPlaneTest, InvalidInputNamesTheField) {
  struct Case {
    const char* field;
    SupportOptions options;
  };
  std::vector<Case> cases(12);
  cases[0] = {"distance_threshold", {}};
  cases[0].options.distance_threshold = 0;
  cases[1] = {"normal_distance_weight", {}};
  cases[1].options.normal_distance_weight = 1.5;
  cases[2] = {"max_planes", {}};
  cases[2].options.max_planes = 0;
  cases[3] = {"min_inlier_fraction", {}};
  cases[3].options.min_inlier_fraction = std::nan("");
  cases[4] = {"max_tilt", {}};
  cases[4].options.max_tilt = 3.5;  // past pi
  cases[5] = {"up_C", {}};
  cases[5].options.up_C = Eigen::Vector3d::Zero();
  cases[6] = {"max_height", {}};
  cases[6].options.max_height = 0.001;
  cases[7] = {"max_iterations", {}};
  cases[7].options.max_iterations = 0;
  cases[8] = {"min_feet", {}};
  cases[8].options.min_feet = -1;
  cases[9] = {"foot_height", {}};
  cases[9].options.foot_height = 0.004;  // not above min_height
  cases[10] = {"foot_margin", {}};
  cases[10].options.foot_margin = -0.01;
  cases[11] = {"parallel_tolerance", {}};
  cases[11].options.parallel_tolerance = 2.0;
  EXPECT_TRUE(SupportOptions{}.IsValid(nullptr));
  for (const auto& c : cases) {
    std::string error;
    EXPECT_FALSE(c.options.IsValid(&error)) << c.field;
    EXPECT_NE(error.find(c.field), std::string::npos) << error;
    EXPECT_THROW_MESSAGE(FindSupport(PointCloud{}, c.options), c.field);
  }
  PointCloud no_normals;
  no_normals.points.emplace_back(0.f, 0.f, 1.f);
  EXPECT_THROW_MESSAGE(FindSupport(no_normals), "normal");
}

TEST(SupportPlaneRecordedTest, MugSceneTableHoldsMostPoints) {
  const std::string path = testing_util::SharedCloudPath("pcl_table_scene_mug_stereo_textured.pcd");
  SKIP_IF_SHARED_ABSENT(path);
  const CleanResult clean = CleanCloud(LoadCloud(path).cloud);
  const SupportResult r = FindSupport(clean.cloud);
  ASSERT_TRUE(r.found) << r.message;
  // PROVENANCE.md: the tutorial's table holds 117,410 of 139,897 points (84%) at 3 cm; 30% is the
  // brief's floor for a 1 cm threshold on a noisy stereo cloud.
  EXPECT_GE(r.inliers.size(), clean.cloud.size() * 3 / 10) << r.message;
  // The tutorial's plane (−0.0162, 0.8377, 0.5459, −0.5288), flipped toward the sensor.
  const Eigen::Vector3d n_ref = -Eigen::Vector3d(-0.0162, 0.8377, 0.5459).normalized();
  constexpr double kRefTolRad = 3.0 * kDeg;  // different threshold, voxels and inliers
  EXPECT_LT(std::acos(std::clamp(r.plane.head<3>().dot(n_ref), -1.0, 1.0)), kRefTolRad);
  constexpr double kRefOffsetTol = 0.02;  // 2 cm: same reasons
  EXPECT_NEAR(r.plane[3], 0.5288, kRefOffsetTol);
  EXPECT_GT(r.above.size(), 1000u) << r.message;  // the mug (8,625 cylinder inliers unvoxelled)
}

}  // namespace
}  // namespace perception
