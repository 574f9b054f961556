// The generator's clouds through the perception stages that exist: the support plane found in a
// generated cloud is the truth's table top, and the flat clutter item falls below its height
// filter.

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <iostream>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "model/scene.h"
#include "perception/clean_cloud.h"
#include "perception/clusters.h"
#include "perception/scene_fit.h"
#include "perception/support_plane.h"
#include "sim/scene_generator.h"
#include "tests/sim/sim_test_util.h"

namespace sim {
namespace {

// The generated cloud's finite points (the depth image's misses are NaN).
perception::PointCloud FinitePoints(const GeneratedScene& g) {
  perception::PointCloud cloud;
  for (const auto& p : g.cloud.points)
    if (p.allFinite()) cloud.points.push_back(p);
  return cloud;
}

// The fitted object whose body's centre is within 5 mm of the true primitive's, if any.
const model::SceneObject* ObjectAt(const model::Scene& scene, const model::Primitive& truth) {
  for (const auto& object : scene.objects) {
    if ((object.primitives[0].X_WP.translation() - truth.X_WP.translation()).norm() < 0.005)
      return &object;
  }
  return nullptr;
}

TEST(PerceptionOnSimTest, SupportPlaneIsTheTrueTableTop) {
  constexpr double kAngleTol = 1.0 * M_PI / 180;  // RANSAC on ~2 mm noise over a 0.5 m table
  constexpr double kOffsetTol = 0.003;
  for (int s = 0; s < 2; ++s) {
    const GeneratedScene g = GenerateScene(GeneratorOptions(), 900 + s);
    const perception::PointCloud cloud = FinitePoints(g);
    const perception::CleanResult clean = perception::CleanCloud(cloud);
    // The camera looks down at up to 70 deg, so the table's normal is up to 70 deg from the
    // optical frame's -y: FindSupport's default max_tilt of 45 deg would reject it.
    perception::SupportOptions so;
    so.max_tilt = 80.0 * M_PI / 180;
    const perception::SupportResult support = perception::FindSupport(clean.cloud, so);
    ASSERT_TRUE(support.found) << g.message << "\n" << support.message;
    // The truth: the table top z = 0 of T, in C, oriented toward the sensor (d > 0).
    const Eigen::Isometry3d X_CT = g.X_TC.inverse();
    const Eigen::Vector3d n_C = X_CT.linear().col(2);
    const double d = -n_C.dot(X_CT.translation());
    const double angle = std::acos(std::min(1.0, support.plane.head<3>().dot(n_C)));
    EXPECT_LT(angle, kAngleTol) << g.message;
    EXPECT_NEAR(support.plane[3], d, kOffsetTol) << g.message;
    const perception::ClusterResult clusters = perception::ClusterObjects(support.above);
    std::cout << "seed " << 900 + s << ": clean " << clean.message << "\n";
    std::cout << "seed " << 900 + s << ": " << g.truth_C.objects.size() << " true objects, "
              << g.truth_C.obstacles.size() - 1 << " clutter; perception: " << clusters.message
              << "\n";
    // Which true entry each object cluster is (the one most of its points lie on, within 1 cm).
    for (const auto& c : clusters.objects) {
      std::vector<const model::SceneObject*> entries;
      for (const auto& o : g.truth_C.objects) entries.push_back(&o);
      for (const auto& o : g.truth_C.obstacles) entries.push_back(&o);
      std::vector<int> votes(entries.size(), 0);
      for (const auto& p : c.points) {
        for (size_t e = 0; e < entries.size(); ++e) {
          if (sim_test::SurfaceDistance(*entries[e], p.cast<double>()) < 0.01) {
            ++votes[e];
            break;
          }
        }
      }
      const size_t best = std::max_element(votes.begin(), votes.end()) - votes.begin();
      std::cout << "  cluster of " << c.size() << " points: mostly " << entries[best]->name << " ("
                << votes[best] << ")\n";
    }
  }
}

// A ball touching a mug on the table (the touching scene of seed 3) is one cluster; its fit
// finds the ball, the mug's cylinder and its handle, and the ball and the cylinder both stand on
// the table: two objects, each fitted again on the points nearest its standing primitive. (The
// handle touches the ball, and most of its points lie nearer the ball's surface than the
// cylinder's: it is fitted as a part of the ball, docs/perception.md.) Kept one cluster, the
// ball and the mug are one object.
TEST(PerceptionOnSimTest, ABallTouchingAMugAreTwoObjects) {
  GeneratorOptions go;
  go.scene = "touching";
  const GeneratedScene g = GenerateScene(go, 3);
  const model::SceneObject* ball = nullptr;
  const model::SceneObject* mug = nullptr;
  for (const auto& o : g.truth_C.objects) {
    if (o.name.rfind("sphere", 0) == 0) ball = &o;
    if (o.name.rfind("mug", 0) == 0) mug = &o;
  }
  ASSERT_TRUE(ball && mug) << g.message;
  const perception::PointCloud cloud = FinitePoints(g);
  perception::SceneFitOptions o;
  o.build_meshes = false;
  const perception::SceneFitResult split = perception::FitCloud(cloud, o);
  const model::SceneObject* fitted_ball = ObjectAt(split.scene, ball->primitives[0]);
  const model::SceneObject* fitted_mug = ObjectAt(split.scene, mug->primitives[0]);
  ASSERT_TRUE(fitted_ball && fitted_mug) << split.message;
  EXPECT_NE(fitted_ball, fitted_mug);
  ASSERT_TRUE(std::holds_alternative<model::Sphere>(fitted_ball->primitives[0].shape));
  EXPECT_NEAR(std::get<model::Sphere>(fitted_ball->primitives[0].shape).radius(),
              std::get<model::Sphere>(ball->primitives[0].shape).radius(), 0.002);
  ASSERT_TRUE(std::holds_alternative<model::Cylinder>(fitted_mug->primitives[0].shape));
  EXPECT_NEAR(std::get<model::Cylinder>(fitted_mug->primitives[0].shape).radius(),
              std::get<model::Cylinder>(mug->primitives[0].shape).radius(), 0.002);
  o.split_touching = false;
  const perception::SceneFitResult merged = perception::FitCloud(cloud, o);
  EXPECT_EQ(merged.scene.objects.size() + 1, split.scene.objects.size());
  EXPECT_EQ(ObjectAt(merged.scene, mug->primitives[0]), nullptr);
}

// A mug pressed against a box (the touching scene of seed 102) is one cluster, and one box over
// both explains it (25 x 10 x 14 cm, 63% of the points on its faces). Split at the crease where
// the mug meets the box, each is found: the box of its sizes, the mug's cylinder of its radius.
// Without the crease split the mug is no object of its own.
TEST(PerceptionOnSimTest, AMugPressedAgainstABoxAreTwoObjects) {
  GeneratorOptions go;
  go.scene = "touching";
  const GeneratedScene g = GenerateScene(go, 102);
  const model::SceneObject* box = model::FindObject(g.truth_C, "box_1");
  const model::SceneObject* mug = model::FindObject(g.truth_C, "mug_0");
  ASSERT_TRUE(box && mug) << g.message;
  const perception::PointCloud cloud = FinitePoints(g);
  perception::SceneFitOptions o;
  o.build_meshes = false;
  const perception::SceneFitResult split = perception::FitCloud(cloud, o);
  const model::SceneObject* fitted_box = ObjectAt(split.scene, box->primitives[0]);
  const model::SceneObject* fitted_mug = ObjectAt(split.scene, mug->primitives[0]);
  ASSERT_TRUE(fitted_box && fitted_mug) << split.message;
  ASSERT_TRUE(std::holds_alternative<model::Box>(fitted_box->primitives[0].shape));
  Eigen::Vector3d fitted_size = std::get<model::Box>(fitted_box->primitives[0].shape).size();
  Eigen::Vector3d true_size = std::get<model::Box>(box->primitives[0].shape).size();
  std::sort(fitted_size.data(), fitted_size.data() + 3);
  std::sort(true_size.data(), true_size.data() + 3);
  EXPECT_LT((fitted_size - true_size).cwiseAbs().maxCoeff(), 0.003)
      << fitted_size.transpose() << " vs " << true_size.transpose();
  ASSERT_TRUE(std::holds_alternative<model::Cylinder>(fitted_mug->primitives[0].shape));
  EXPECT_NEAR(std::get<model::Cylinder>(fitted_mug->primitives[0].shape).radius(),
              std::get<model::Cylinder>(mug->primitives[0].shape).radius(), 0.002);
  o.split_creases = false;
  const perception::SceneFitResult merged = perception::FitCloud(cloud, o);
  EXPECT_EQ(ObjectAt(merged.scene, mug->primitives[0]), nullptr) << merged.message;
}

// Four objects touching in a row (the touching scene of seed 906) make one cluster 37 cm long,
// too large to grasp: an obstacle. Its convex pieces that are small enough and well explained
// by their primitives are objects: the mug is found, a cylinder of its radius. Without the
// crease split the scene has no object.
TEST(PerceptionOnSimTest, AMugInARowOfTouchingObjectsTooLongToGraspIsFound) {
  GeneratorOptions go;
  go.scene = "touching";
  const GeneratedScene g = GenerateScene(go, 906);
  const model::SceneObject* mug = model::FindObject(g.truth_C, "mug_3");
  ASSERT_TRUE(mug) << g.message;
  const perception::PointCloud cloud = FinitePoints(g);
  perception::SceneFitOptions o;
  o.build_meshes = false;
  const perception::SceneFitResult split = perception::FitCloud(cloud, o);
  const model::SceneObject* fitted_mug = ObjectAt(split.scene, mug->primitives[0]);
  ASSERT_TRUE(fitted_mug) << split.message;
  ASSERT_TRUE(std::holds_alternative<model::Cylinder>(fitted_mug->primitives[0].shape));
  EXPECT_NEAR(std::get<model::Cylinder>(fitted_mug->primitives[0].shape).radius(),
              std::get<model::Cylinder>(mug->primitives[0].shape).radius(), 0.002);
  EXPECT_NE(split.message.find("too large to grasp), split at a crease"), std::string::npos)
      << split.message;
  // What the objects took is no longer the obstacle's.
  std::vector<bool> in_object(split.support.above_indices.size(), false);
  for (const auto& indices : split.clusters.object_indices)
    for (int k : indices) in_object[k] = true;
  for (const auto& indices : split.clusters.obstacle_indices)
    for (int k : indices) EXPECT_FALSE(in_object[k]) << "point " << k;
  o.split_creases = false;
  EXPECT_TRUE(perception::FitCloud(cloud, o).scene.objects.empty());
}

// A laser scan seen at 28 deg elevation from 1.4 m with rows 0.49 deg apart (the laser scene of
// seed 1105): on the table the rows lie 26 mm apart, farther than the normals' 15 mm radius, so
// a row alone gives no normal. Widened to span the rows, the normals find the table, and the
// box, the lying can and the cone standing on it are found; with the radius kept, the table's
// points have no normal that RANSAC takes and no object is found.
TEST(PerceptionOnSimTest, ALaserScanWithRowsFartherApartThanTheNormalsRadiusFindsItsTable) {
  GeneratorOptions go;
  go.scene = "laser";
  const GeneratedScene g = GenerateScene(go, 1105);
  const model::SceneObject* table = nullptr;
  for (const auto& obstacle : g.truth_C.obstacles)
    if (obstacle.name == "table") table = &obstacle;
  const model::SceneObject* can = model::FindObject(g.truth_C, "lying_cylinder_1");
  const model::SceneObject* box = model::FindObject(g.truth_C, "box_2");
  ASSERT_TRUE(table && can && box) << g.message;
  const perception::PointCloud cloud = FinitePoints(g);
  perception::SceneFitOptions o;
  o.build_meshes = false;
  const perception::SceneFitResult r = perception::FitCloud(cloud, o);
  ASSERT_TRUE(r.support.found) << r.message;
  const Eigen::Vector3d up = table->primitives[0].X_WP.linear().col(2);
  EXPECT_GT(std::abs(r.support.plane.head<3>().dot(up)), std::cos(2 * M_PI / 180)) << r.message;
  const model::SceneObject* fitted_can = ObjectAt(r.scene, can->primitives[0]);
  ASSERT_TRUE(fitted_can) << r.message;
  ASSERT_TRUE(std::holds_alternative<model::Cylinder>(fitted_can->primitives[0].shape));
  EXPECT_NEAR(std::get<model::Cylinder>(fitted_can->primitives[0].shape).radius(),
              std::get<model::Cylinder>(can->primitives[0].shape).radius(), 0.002);
  EXPECT_EQ(r.scene.objects.size(), 3u) << r.message;
  for (const auto& object : r.scene.objects) {
    bool matched = false;
    for (const auto& t : g.truth_C.objects) {
      matched |=
          (object.primitives[0].X_WP.translation() - t.primitives[0].X_WP.translation()).norm() <
          0.05;
    }
    EXPECT_TRUE(matched) << object.name << " is no true object\n" << r.message;
  }
  o.clean.normal_max_radius = 0;
  const perception::SceneFitResult rows = perception::FitCloud(cloud, o);
  EXPECT_TRUE(rows.scene.objects.empty()) << rows.message;
}

// PCL's LCCP keeps its supervoxel graph in address order, and its own merge of small segments
// follows that order; the crease split merges them in label order instead. The world-frame scene
// of seed 403 (a cone beside a large box) is split at a crease; with the heap laid out four ways
// before the fit, the scenes must be the same.
TEST(PerceptionOnSimTest, TheCreaseSplitDoesNotDependOnTheHeapsLayout) {
  GeneratorOptions go;
  go.scene = "world_frame";
  const GeneratedScene g = GenerateScene(go, 403);
  const perception::PointCloud cloud = FinitePoints(g);
  perception::SceneFitOptions o;
  o.build_meshes = false;
  o.threads = 1;
  std::string first;
  for (int layout = 0; layout < 4; ++layout) {
    // Blocks of many sizes, every other one freed: the free lists the fit allocates from differ.
    std::vector<std::unique_ptr<char[]>> held;
    for (int k = 0; k < 400 * layout; ++k) held.emplace_back(new char[16 + (k * 53) % 700]);
    for (size_t k = 0; k < held.size(); k += 2) held[k].reset();
    const std::string yaml = model::SceneToYaml(perception::FitCloud(cloud, o).scene);
    if (layout == 0) {
      first = yaml;
      ASSERT_FALSE(first.empty());
    } else {
      EXPECT_EQ(yaml, first) << "heap layout " << layout;
    }
  }
}

// A can standing on a box (stacked seed 7): two objects, the can an upright cylinder of its
// radius whose bottom is on the box's top face, not through the box on the table, resting on the
// box. Without the split, the can is no object of its own.
TEST(PerceptionOnSimTest, ACanOnABoxIsAnObjectStandingOnTheBox) {
  GeneratorOptions go;
  go.scene = "stacked";
  const GeneratedScene g = GenerateScene(go, 7);
  const model::SceneObject* box = model::FindObject(g.truth_C, "box_0");
  const model::SceneObject* can = model::FindObject(g.truth_C, "cylinder_1");
  ASSERT_TRUE(box && can) << g.message;
  const perception::PointCloud cloud = FinitePoints(g);
  perception::SceneFitOptions o;
  o.build_meshes = false;
  const auto find = [](const model::Scene& scene, const model::Primitive& truth) {
    for (size_t i = 0; i < scene.objects.size(); ++i) {
      const Eigen::Vector3d d =
          scene.objects[i].primitives[0].X_WP.translation() - truth.X_WP.translation();
      if (d.norm() < 0.005) return static_cast<int>(i);
    }
    return -1;
  };
  const perception::SceneFitResult split = perception::FitCloud(cloud, o);
  const int fitted_box = find(split.scene, box->primitives[0]);
  const int fitted_can = find(split.scene, can->primitives[0]);
  ASSERT_GE(fitted_box, 0) << split.message;
  ASSERT_GE(fitted_can, 0) << split.message;
  const model::Primitive& c = split.scene.objects[fitted_can].primitives[0];
  ASSERT_TRUE(std::holds_alternative<model::Cylinder>(c.shape)) << split.message;
  const auto& cylinder = std::get<model::Cylinder>(c.shape);
  EXPECT_NEAR(cylinder.radius(), std::get<model::Cylinder>(can->primitives[0].shape).radius(),
              0.002);
  // The box's top face: its centre plus half its height along the support's normal.
  const Eigen::Vector4d plane = split.support.plane;
  const Eigen::Vector3d bottom =
      c.X_WP.translation() - c.X_WP.linear().col(2) * cylinder.height() / 2;
  const Eigen::Vector3d top = c.X_WP.translation() + c.X_WP.linear().col(2) * cylinder.height() / 2;
  const double low = std::min(plane.head<3>().dot(bottom), plane.head<3>().dot(top)) + plane[3];
  const double box_top = std::get<model::Box>(box->primitives[0].shape).size().z();
  EXPECT_NEAR(low, box_top, 0.003) << "the can stands on the box";
  const perception::FittedObject& fitted = split.objects[fitted_can];
  EXPECT_EQ(fitted.resting_on, fitted_box);
  ASSERT_TRUE(fitted.support_plane.has_value());
  EXPECT_NEAR(plane[3] - (*fitted.support_plane)[3], box_top, 0.003);
  EXPECT_NE(fitted.fit.message.find("(object_" + std::to_string(fitted_box + 1) + "'s)"),
            std::string::npos)
      << fitted.fit.message;
  EXPECT_EQ(split.objects[fitted_box].resting_on, -1);
  EXPECT_EQ(split.scene.objects[fitted_can].rests_on, split.scene.objects[fitted_box].name);
  EXPECT_EQ(split.scene.objects[fitted_box].rests_on, "");
  EXPECT_EQ(can->rests_on, "box_0") << "the truth says so too";
  // The same cloud moved by t, with the sensor at t: the can's plane moves with it.
  const Eigen::Vector3d t(0.3, -0.2, 0.5);
  perception::PointCloud moved = cloud;
  for (auto& p : moved.points) p += t.cast<float>();
  perception::SceneFitOptions at_t = o;
  at_t.sensor_C = t;
  const perception::SceneFitResult shifted = perception::FitCloud(moved, at_t);
  ASSERT_EQ(shifted.objects.size(), split.objects.size()) << shifted.message;
  const auto& plane_t = shifted.objects[fitted_can].support_plane;
  ASSERT_TRUE(plane_t.has_value());
  EXPECT_NEAR((*plane_t)[3], (*fitted.support_plane)[3] - fitted.support_plane->head<3>().dot(t),
              1e-4);
  o.split_stacked = false;
  const perception::SceneFitResult merged = perception::FitCloud(cloud, o);
  EXPECT_EQ(find(merged.scene, can->primitives[0]), -1) << merged.message;
}

// FitCloud finds the plane on a sample and does the per-point statistics off it only: its plane
// is the truth's, its objects' normals are the ones CleanCloud gives the same points, and its
// result is the same on two threads.
TEST(PerceptionOnSimTest, FitCloudSampledStagesAgreeWithTheFullOnesOnAnyThreads) {
  const GeneratedScene g = GenerateScene(GeneratorOptions(), 901);
  const perception::PointCloud cloud = FinitePoints(g);
  perception::SceneFitOptions o;
  const perception::SceneFitResult one = perception::FitCloud(cloud, o);
  o.threads = 2;
  const perception::SceneFitResult two = perception::FitCloud(cloud, o);
  ASSERT_TRUE(one.support.found) << one.message;
  const Eigen::Isometry3d X_CT = g.X_TC.inverse();
  const Eigen::Vector3d n_C = X_CT.linear().col(2);
  EXPECT_LT(std::acos(std::min(1.0, one.support.plane.head<3>().dot(n_C))), M_PI / 180);
  EXPECT_NEAR(one.support.plane[3], -n_C.dot(X_CT.translation()), 0.003);
  ASSERT_FALSE(one.objects.empty()) << one.message;

  EXPECT_EQ(one.labels, two.labels);
  EXPECT_EQ(one.cloud.points, two.cloud.points);
  EXPECT_EQ(one.cloud.normals, two.cloud.normals);
  ASSERT_EQ(one.scene.objects.size(), two.scene.objects.size());
  for (size_t i = 0; i < one.objects.size(); ++i) {
    EXPECT_EQ(one.objects[i].mesh.mesh_C.vertices, two.objects[i].mesh.mesh_C.vertices);
    ASSERT_EQ(one.scene.objects[i].primitives.size(), two.scene.objects[i].primitives.size());
    for (size_t k = 0; k < one.scene.objects[i].primitives.size(); ++k) {
      EXPECT_TRUE(one.scene.objects[i].primitives[k].X_WP.isApprox(
          two.scene.objects[i].primitives[k].X_WP, 0.0));
    }
  }

  // CleanCloud's normals of the same points (its outlier statistics use every point, FitCloud's
  // a sample: the points kept may differ by a few).
  const perception::CleanResult clean = perception::CleanCloud(cloud);
  std::map<std::array<float, 3>, Eigen::Vector3f> by_point;
  for (size_t i = 0; i < clean.cloud.size(); ++i) {
    const auto& p = clean.cloud.points[i];
    by_point[{p.x(), p.y(), p.z()}] = clean.cloud.normals[i];
  }
  size_t object_points = 0, same = 0;  // of the clouds the primitives and meshes are fitted to
  for (const auto& o : one.objects) {
    for (size_t i = 0; i < o.cloud.size(); ++i) {
      ++object_points;
      const auto& p = o.cloud.points[i];
      const auto it = by_point.find({p.x(), p.y(), p.z()});
      same += it != by_point.end() && (it->second - o.cloud.normals[i]).norm() < 1e-3f;
    }
  }
  EXPECT_GT(object_points, 1000u);
  EXPECT_GT(same, object_points * 98 / 100) << same << " of " << object_points;
}

// The support split and the clustering run on the points alone, beside the normals, which are
// put in afterwards by index; a point that gets no normal is dropped and both run again. Either
// way every cloud carries the final cloud's points with their normals.
TEST(PerceptionOnSimTest, FitCloudsSupportAndClustersCarryTheCloudsNormals) {
  const GeneratedScene g = GenerateScene(GeneratorOptions(), 902);
  const perception::PointCloud cloud = FinitePoints(g);
  for (bool lonely : {false, true}) {
    perception::SceneFitOptions o;
    o.threads = 2;
    perception::PointCloud input = cloud;
    if (lonely) {
      // Alone in the air 20 cm in front of the sensor, inside the cloud's bounds: no neighbour
      // within the normal radius, so no normal (outlier removal off, so it gets that far).
      o.clean.outlier_mean_k = 0;
      input.points.push_back(Eigen::Vector3f(0.f, 0.f, 0.2f));
    }
    const perception::SceneFitResult r = perception::FitCloud(input, o);
    ASSERT_TRUE(r.support.found) << r.message;
    ASSERT_FALSE(r.objects.empty()) << r.message;
    EXPECT_EQ(r.clean.without_normal > 0, lonely) << r.clean.message;
    ASSERT_EQ(r.cloud.normals.size(), r.cloud.size());
    ASSERT_EQ(r.labels.size(), r.cloud.size());
    std::map<std::array<float, 3>, Eigen::Vector3f> by_point;
    for (size_t i = 0; i < r.cloud.size(); ++i) {
      const auto& p = r.cloud.points[i];
      by_point[{p.x(), p.y(), p.z()}] = r.cloud.normals[i];
    }
    EXPECT_EQ(by_point.count({0.f, 0.f, 0.2f}), 0u);
    for (const auto& obj : r.objects) {
      ASSERT_EQ(obj.cloud.normals.size(), obj.cloud.size());
      for (size_t i = 0; i < obj.cloud.size(); ++i) {
        const auto& p = obj.cloud.points[i];
        const auto it = by_point.find({p.x(), p.y(), p.z()});
        ASSERT_TRUE(it != by_point.end()) << i;
        EXPECT_EQ(it->second, obj.cloud.normals[i]) << i;
      }
    }
  }
}

TEST(PerceptionOnSimTest, InvalidSceneFitOptionsNameTheField) {
  struct Case {
    const char* field;
    perception::SceneFitOptions options;
  };
  std::vector<Case> cases(4);
  cases[0].field = "threads";
  cases[0].options.threads = 0;
  cases[1].field = "support_sample_points";
  cases[1].options.support_sample_points = -1;
  cases[2].field = "min_object_height";
  cases[2].options.min_object_height = std::nan("");
  cases[3].field = "clean.normal_radius must be";
  cases[3].options.clean.normal_radius = 0;
  EXPECT_TRUE(perception::SceneFitOptions{}.IsValid(nullptr));
  for (const auto& c : cases) {
    std::string error;
    EXPECT_FALSE(c.options.IsValid(&error)) << c.field;
    EXPECT_NE(error.find(c.field), std::string::npos) << error;
    try {
      perception::FitCloud(perception::PointCloud{}, c.options);
      ADD_FAILURE() << c.field << ": no exception";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(c.field), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace sim
