// FitPrimitives on the recorded clouds in ../shared/data/clouds (PROVENANCE.md gives the ground
// truth), after the stages that feed it: LoadCloud -> CleanCloud -> FindSupport -> ClusterObjects.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "perception/clean_cloud.h"
#include "perception/clusters.h"
#include "perception/fit_primitives.h"
#include "perception/load_cloud.h"
#include "perception/support_plane.h"
#include "tests/common/test_util.h"

namespace perception {
namespace {

constexpr double kDeg = M_PI / 180.0;

struct Scene {
  bool found = false;
  Eigen::Vector4d plane = Eigen::Vector4d::Zero();
  std::vector<PointCloud> objects;
  std::vector<FitResult> fits;
};

// Runs every stage on the named shared cloud.
Scene Fit(const std::string& path, bool with_support = true) {
  Scene s;
  CleanOptions clean_options;
  // The krylon scan is centred on the origin: keep points near the "sensor".
  if (!with_support) clean_options.min_range = 0;
  const CleanResult clean = CleanCloud(LoadCloud(path).cloud, clean_options);
  std::optional<Eigen::Vector4d> plane;
  PointCloud above = clean.cloud;
  if (with_support) {
    const SupportResult support = FindSupport(clean.cloud);
    s.found = support.found;
    if (support.found) {
      plane = support.plane;
      s.plane = support.plane;
      above = support.above;
    }
  }
  s.objects = ClusterObjects(above).objects;
  for (const auto& o : s.objects) s.fits.push_back(FitPrimitives(o, plane));
  return s;
}

const model::Cylinder* AsCylinder(const FitResult& r) {
  return r.primitives.empty() ? nullptr : std::get_if<model::Cylinder>(&r.primitives[0].shape);
}

double TiltDeg(const model::Primitive& p, const Eigen::Vector4d& plane) {
  return std::acos(std::min(1.0, std::abs(p.X_WP.linear().col(2).dot(plane.head<3>())))) / kDeg;
}

TEST(FitRecordedTest, PclMugIsAnUprightCylinderOnTheTable) {
  const std::string path = testing_util::SharedCloudPath("pcl_table_scene_mug_stereo_textured.pcd");
  SKIP_IF_SHARED_ABSENT(path);
  const Scene s = Fit(path);
  ASSERT_TRUE(s.found);
  ASSERT_EQ(s.fits.size(), 1u);
  const FitResult& r = s.fits[0];
  const model::Cylinder* c = AsCylinder(r);
  ASSERT_NE(c, nullptr) << r.message;
  // PROVENANCE.md: radius 0.0396 m (PCL's tutorial); the table plane from FindSupport.
  EXPECT_NEAR(c->radius(), 0.0396, 0.003) << r.message;
  EXPECT_LE(TiltDeg(r.primitives[0], s.plane), 10.0) << r.message;
  const model::Primitive& p = r.primitives[0];
  const Eigen::Vector3d bottom = p.X_WP.translation() - 0.5 * c->height() * p.X_WP.linear().col(2);
  EXPECT_NEAR(s.plane.head<3>().dot(bottom) + s.plane[3], 0.0, 0.005) << r.message;
  std::printf("mug: %s\n", r.message.c_str());
}

TEST(FitRecordedTest, Learn33MugsAreCylinders) {
  const std::string path = testing_util::SharedCloudPath("mosd_learn33_cylinders.pcd");
  SKIP_IF_SHARED_ABSENT(path);
  const Scene s = Fit(path);
  ASSERT_TRUE(s.found);
  // PROVENANCE.md gives r = 36.6 and 36.7 mm from the labelled points. Each mug's label has two
  // parts, though: a geometric circle fit of the raw labelled points 2-8 cm above the table gives
  // 44.7 mm (label 50, 1570 points) and 36.9 mm (label 51, farther from the sensor) for mug 5, and
  // 44.6 mm (label 61) and 35.7 mm (label 60) for mug 6, on common axes: the outer wall and the
  // inner wall seen through the open top. The fitter models the outside, so the outer radius is
  // the truth here; the inner wall of mug 5 comes out as a cluster of its own (r ~ 37 mm).
  constexpr double kOuterRadius = 0.0446;
  constexpr double kRadiusTol = 0.003;
  int mugs = 0;
  for (const auto& r : s.fits) {
    const model::Cylinder* c = AsCylinder(r);
    std::printf("learn33: %s\n", r.message.c_str());
    if (c != nullptr && std::abs(c->radius() - kOuterRadius) <= kRadiusTol &&
        TiltDeg(r.primitives[0], s.plane) <= 10.0 && std::abs(c->height() - 0.098) <= 0.015) {
      ++mugs;
    }
  }
  EXPECT_EQ(mugs, 2);
}

TEST(FitRecordedTest, Learn10BoxesAreBoxes) {
  const std::string path = testing_util::SharedCloudPath("mosd_learn10_boxes.pcd");
  SKIP_IF_SHARED_ABSENT(path);
  const Scene s = Fit(path);
  ASSERT_TRUE(s.found);
  ASSERT_GE(s.fits.size(), 2u);
  // PROVENANCE.md: an upright box ~244 mm tall (visible face ~148 mm wide) and a flat one
  // ~71 mm tall (visible footprint ~74 x 141 mm). The two largest clusters are the boxes.
  std::vector<double> heights;
  for (int k = 0; k < 2; ++k) {
    const FitResult& r = s.fits[k];
    std::printf("learn10: %s\n", r.message.c_str());
    ASSERT_FALSE(r.primitives.empty()) << r.message;
    const auto* b = std::get_if<model::Box>(&r.primitives[0].shape);
    ASSERT_NE(b, nullptr) << r.message;
    EXPECT_LE(TiltDeg(r.primitives[0], s.plane), 5.0);
    heights.push_back(b->size().z());
  }
  std::sort(heights.begin(), heights.end());
  EXPECT_NEAR(heights[0], 0.071, 0.01);
  EXPECT_NEAR(heights[1], 0.244, 0.015);
}

TEST(FitRecordedTest, KrylonCanIsACylinderAlongZ) {
  const std::string path = testing_util::SharedCloudPath("gpd_krylon_spray_can.pcd");
  SKIP_IF_SHARED_ABSENT(path);
  // No table: the whole cloud is the object (its normals face the origin, inside the can).
  const Scene s = Fit(path, false);
  ASSERT_EQ(s.fits.size(), 1u);
  const FitResult& r = s.fits[0];
  std::printf("krylon: %s\n", r.message.c_str());
  const model::Cylinder* c = AsCylinder(r);
  ASSERT_NE(c, nullptr) << r.message;
  EXPECT_NEAR(c->radius(), 0.0273, 0.002);
  EXPECT_LE(std::acos(std::abs(r.primitives[0].X_WP.linear()(2, 2))) / kDeg, 3.0);
  EXPECT_NEAR(c->height(), 0.105, 0.015);
}

TEST(FitRecordedTest, SameCloudSameFit) {
  const std::string path = testing_util::SharedCloudPath("pcl_table_scene_mug_stereo_textured.pcd");
  SKIP_IF_SHARED_ABSENT(path);
  const Scene a = Fit(path), b = Fit(path);
  ASSERT_EQ(a.fits.size(), b.fits.size());
  for (size_t k = 0; k < a.fits.size(); ++k) {
    EXPECT_EQ(a.fits[k].message, b.fits[k].message);
    EXPECT_EQ(a.fits[k].primitive_inliers, b.fits[k].primitive_inliers);
    ASSERT_EQ(a.fits[k].primitives.size(), b.fits[k].primitives.size());
    for (size_t j = 0; j < a.fits[k].primitives.size(); ++j)
      EXPECT_EQ(model::ToString(a.fits[k].primitives[j]), model::ToString(b.fits[k].primitives[j]));
  }
}

}  // namespace
}  // namespace perception
