// The whole fit (FitSceneFile, what `primgrasp fit` runs) on the recorded clouds of
// ../shared/data/clouds against the ground truth their PROVENANCE.md gives: the support's normal
// and height, the sensor, and the objects found with their type and size. Clouds in a z-up world
// frame, in millimetres with a VIEWPOINT, a lone segmented object and a stacked scene among them.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <limits>
#include <string>
#include <variant>

#include "perception/scene_fit.h"
#include "tests/common/test_util.h"

namespace perception {
namespace {

constexpr double kDeg = M_PI / 180.0;
// PROVENANCE's planes are fits of their own (RANSAC at 4-6 mm); ours on the voxelled cloud agree
// to about a degree.
constexpr double kPlaneTolRad = 2.0 * kDeg;

SceneFitResult Fit(const std::string& name) {
  SceneFitOptions o;
  o.threads = 2;
  o.build_meshes = false;
  return FitSceneFile(testing_util::SharedCloudPath(name), o);
}

// The angle between the support's normal and the line of `truth` (PROVENANCE gives some normals
// facing the camera, some away from it); the tests check the orientation on its own.
double NormalAngle(const SceneFitResult& r, Eigen::Vector3d truth) {
  truth.normalize();
  const Eigen::Vector3d n = r.support.plane.head<3>();
  return std::acos(std::clamp(std::abs(n.dot(truth)), 0.0, 1.0));
}

Eigen::Vector3d Centroid(const PointCloud& c) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const auto& p : c.points) sum += p.cast<double>();
  return sum / static_cast<double>(std::max<size_t>(1, c.size()));
}

// The fitted object whose points' centroid is nearest `p`, and that distance.
std::pair<int, double> Nearest(const SceneFitResult& r, const Eigen::Vector3d& p) {
  int best = -1;
  double d = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < r.objects.size(); ++i) {
    const double di = (Centroid(r.objects[i].cloud) - p).norm();
    if (di < d) best = static_cast<int>(i), d = di;
  }
  return {best, d};
}

// A z-up world cloud (a robot's table frame, no VIEWPOINT: a PLY) whose origin lies below the
// table: the table is found from what stands on it, the sensor estimated above it.
TEST(RecordedScenesTest, GqcnnWorldFrameFindsTheTableAtItsHeightAndTheFlashlight) {
  const std::string name = "gqcnn_primesense_depth_0_world.ply";
  SKIP_IF_SHARED_ABSENT(testing_util::SharedCloudPath(name));
  const SceneFitResult r = Fit(name);
  ASSERT_TRUE(r.support.found) << r.message;
  EXPECT_LT(NormalAngle(r, {-0.0022, -0.0003, 1.0}), kPlaneTolRad) << r.support.message;
  EXPECT_GT(r.support.plane[2], 0.99) << "oriented up, toward the objects";
  EXPECT_NEAR(-r.support.plane[3] / r.support.plane[2], 0.1592, 0.005);  // the table's height
  EXPECT_EQ(r.sensor_source, "estimated");
  EXPECT_GT(r.sensor_C.z(), 0.5) << "above the table";
  EXPECT_FALSE(r.camera_image);
  // The flashlight: 1,142 points 4 mm above the table, centroid (0.367, -0.049, 0.187).
  const auto [flashlight, d] = Nearest(r, {0.367, -0.049, 0.187});
  ASSERT_GE(flashlight, 0) << r.message;
  EXPECT_LT(d, 0.04) << r.message;
}

// One object cut out of an image, no table: its largest face is no support, and the object is a
// box of the right size where the ground-truth pose puts it.
TEST(RecordedScenesTest, GelatinBoxAloneIsOneBoxWithoutATable) {
  const std::string name = "ycbv_000001_gelatin_box_only.pcd";
  SKIP_IF_SHARED_ABSENT(testing_util::SharedCloudPath(name));
  const SceneFitResult r = Fit(name);
  EXPECT_FALSE(r.support.found) << r.support.message;
  ASSERT_EQ(r.scene.objects.size(), 1u) << r.message;
  const model::Primitive& p = r.scene.objects[0].primitives.at(0);
  const auto* box = std::get_if<model::Box>(&p.shape);
  ASSERT_NE(box, nullptr) << r.message;
  EXPECT_LT((p.X_WP.translation() - Eigen::Vector3d(-0.0312, -0.0083, 0.5929)).norm(), 0.01);
  std::array<double, 3> sides{box->size().x(), box->size().y(), box->size().z()};
  std::sort(sides.begin(), sides.end());
  // 91.0 x 76.3 x 30.1 mm; a single view sees 3 faces, their depth least (within 10 mm).
  EXPECT_NEAR(sides[2], 0.0910, 0.0910 * 0.12);
  EXPECT_NEAR(sides[1], 0.0763, 0.0763 * 0.12);
  EXPECT_NEAR(sides[0], 0.0301, 0.010);
}

// Millimetres, a z-up world frame and a VIEWPOINT that is the camera's pose: the sensor is taken
// from the file (in metres), so the crop and the normals are relative to the camera.
TEST(RecordedScenesTest, ApcShelfTakesItsSensorFromTheViewpointInMetres) {
  const std::string name = "apc_f200_frame-000007_shelf_mm.pcd";
  SKIP_IF_SHARED_ABSENT(testing_util::SharedCloudPath(name));
  const SceneFitResult r = Fit(name);
  EXPECT_EQ(r.load.units_detected, "mm");
  EXPECT_EQ(r.sensor_source, "VIEWPOINT");
  EXPECT_LT((r.sensor_C - Eigen::Vector3d(1.14220022, -0.0113265838, 1.21843008)).norm(), 1e-6);
  EXPECT_FALSE(r.camera_image);
  EXPECT_EQ(r.clean.after_crop, r.clean.input) << "every point is within 2 m of the camera";
}

// A camera image of a round table: the master chef can stands on it as an upright cylinder of
// radius 51 mm (exact ground-truth pose).
TEST(RecordedScenesTest, StackedSceneFindsTheTableAndTheMasterChefCan) {
  const std::string name = "ycbv_000002_stacked_gt.pcd";
  SKIP_IF_SHARED_ABSENT(testing_util::SharedCloudPath(name));
  const SceneFitResult r = Fit(name);
  ASSERT_TRUE(r.support.found) << r.message;
  EXPECT_TRUE(r.camera_image);
  EXPECT_LT(NormalAngle(r, {-0.0107, -0.8431, -0.5377}), kPlaneTolRad) << r.support.message;
  const auto [can, d] = Nearest(r, {-0.0807, 0.0143, 0.8581});
  ASSERT_GE(can, 0) << r.message;
  EXPECT_LT(d, 0.04) << r.message;
  const model::Primitive& p = r.objects[can].fit.primitives.at(0);
  const auto* cylinder = std::get_if<model::Cylinder>(&p.shape);
  ASSERT_NE(cylinder, nullptr) << r.message;
  EXPECT_NEAR(cylinder->radius(), 0.051, 0.051 * 0.10);  // the 10%
  const Eigen::Vector3d axis = p.X_WP.linear().col(2);
  EXPECT_LT(std::acos(std::abs(axis.dot(Eigen::Vector3d(0.0178, -0.8642, -0.5029).normalized()))),
            5.0 * kDeg);
}

// The same image: the sugar box lying flat is cut by the image border, an obstacle; the SPAM can
// standing on it is an object on the box's top face (exact ground-truth poses): a box centred
// within 12 mm, its sizes within 20%, its longest within 10%, the face at the sugar box's top
// within 6 mm.
TEST(RecordedScenesTest, StackedSceneFindsTheSpamCanOnTheSugarBox) {
  const std::string name = "ycbv_000002_stacked_gt.pcd";
  SKIP_IF_SHARED_ABSENT(testing_util::SharedCloudPath(name));
  const SceneFitResult r = Fit(name);
  ASSERT_TRUE(r.support.found) << r.message;
  const Eigen::Vector3d centre(0.0257, 0.0616, 0.7512);
  const auto [spam, d] = Nearest(r, centre);
  ASSERT_GE(spam, 0) << r.message;
  EXPECT_LT(d, 0.03) << r.message;  // its points' centroid: the side the camera sees
  const FittedObject& o = r.objects[spam];
  const model::Primitive& body = o.fit.primitives.at(0);
  EXPECT_LT((body.X_WP.translation() - centre).norm(), 0.012) << o.fit.message;
  const auto* box = std::get_if<model::Box>(&body.shape);
  ASSERT_NE(box, nullptr) << o.fit.message;
  Eigen::Vector3d size = box->size();
  std::sort(size.data(), size.data() + 3);
  const Eigen::Vector3d truth(0.0592, 0.0833, 0.1015);  // PROVENANCE's AABB, sorted
  EXPECT_NEAR(size[2], truth[2], 0.10 * truth[2]) << o.fit.message;
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(size[k], truth[k], 0.20 * truth[k]) << o.fit.message;
  EXPECT_EQ(o.resting_on, -1) << "the box below is an obstacle";
  EXPECT_NE(o.fit.message.find("cut by the image border"), std::string::npos) << o.fit.message;
  ASSERT_TRUE(o.support_plane.has_value());
  // The sugar box's top: its centre plus half its 49.3 mm thickness, over the fitted table.
  const Eigen::Vector4d& table = r.support.plane;
  const double top =
      table.head<3>().dot(Eigen::Vector3d(0.0323, 0.1196, 0.7814)) + table[3] + 0.0493 / 2;
  EXPECT_NEAR(table[3] - (*o.support_plane)[3], top, 0.006);
}

// A D435 tabletop: the table, and the three square cups lying on their sides where PROVENANCE
// measured them, at least two of them as boxes (the third comes out a lying cylinder).
TEST(RecordedScenesTest, ClearGraspFindsTheTableAndTheThreeLyingCups) {
  const std::string name = "cleargrasp_d435_000000130-opaque.pcd";
  SKIP_IF_SHARED_ABSENT(testing_util::SharedCloudPath(name));
  const SceneFitResult r = Fit(name);
  ASSERT_TRUE(r.support.found) << r.message;
  EXPECT_LT(NormalAngle(r, {-0.0017, -0.6928, -0.7212}), kPlaneTolRad) << r.support.message;
  int boxes = 0;
  for (const Eigen::Vector3d& cup :
       {Eigen::Vector3d(0.297, 0.095, 0.560), Eigen::Vector3d(0.215, -0.005, 0.659),
        Eigen::Vector3d(0.155, -0.084, 0.733)}) {
    const auto [i, d] = Nearest(r, cup);
    ASSERT_GE(i, 0);
    EXPECT_LT(d, 0.03) << cup.transpose() << "\n" << r.message;
    boxes += std::holds_alternative<model::Box>(r.objects[i].fit.primitives.at(0).shape);
  }
  EXPECT_GE(boxes, 2) << r.message;
}

// The tabletop camera clouds' support normals against PROVENANCE's.
TEST(RecordedScenesTest, CameraTablesHaveTheirMeasuredNormals) {
  struct Case {
    const char* name;
    Eigen::Vector3d normal;
  };
  for (const Case& c : {Case{"pcl_table_scene_mug_stereo_textured.pcd", {-0.0162, 0.8377, 0.5459}},
                        Case{"mosd_learn33_cylinders.pcd", {0.0017, -0.8244, -0.5661}},
                        Case{"mosd_learn10_boxes.pcd", {-0.0034, -0.7422, -0.6701}}}) {
    SCOPED_TRACE(c.name);
    if (!std::filesystem::exists(testing_util::SharedCloudPath(c.name))) {
      GTEST_SKIP() << testing_util::SharedCloudPath(c.name) << " is absent (shared clouds)";
    }
    const SceneFitResult r = Fit(c.name);
    ASSERT_TRUE(r.support.found) << r.message;
    EXPECT_TRUE(r.camera_image);
    EXPECT_LT(NormalAngle(r, c.normal), kPlaneTolRad) << r.support.message;
    EXPECT_GT(r.support.plane[3], 0.0) << "facing the camera";
  }
}

}  // namespace
}  // namespace perception
