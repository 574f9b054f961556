#include "perception/object_mesh.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "model/mesh_properties.h"
#include "perception/clean_cloud.h"
#include "perception/clusters.h"
#include "perception/load_cloud.h"
#include "perception/support_plane.h"
#include "tests/common/test_util.h"
#include "tests/perception/synthetic_view.h"

namespace perception {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kMedianTol = 3e-3;  // vertices to the true surface: 1.5 mm noise, 3 mm cells
constexpr double kP90Tol = 6e-3;
constexpr double kVolumeTol = 0.15;  // relative; the hidden half is inferred

// One object on a table (W: z up, table z = 0) seen from 0.8 m at 40° elevation.
struct Scenario {
  std::vector<model::Primitive> truth_C;
  PointCloud cloud_C;
  Eigen::Vector4d plane_C;
  std::vector<Eigen::Vector3d> hidden_C;  // true surface points the camera does not see
};

model::Primitive Prim(const std::string& name, model::Shape shape, const Eigen::Vector3d& p_W,
                      double yaw = 0.0) {
  model::Primitive p{name, std::move(shape), Eigen::Isometry3d::Identity(), {}, {}};
  p.X_WP.translation() = p_W;
  p.X_WP.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return p;
}

Scenario MakeScenario(const std::vector<model::Primitive>& truth_W, const Eigen::Vector3d& target_W,
                      double radius, double azimuth, unsigned seed) {
  std::mt19937 rng(seed);
  Scenario s;
  const Eigen::Isometry3d X_WC = testing::LookAt(target_W, 0.8, 40 * kPi / 180, azimuth);
  const Eigen::Isometry3d X_CW = X_WC.inverse();
  s.truth_C = testing::Transformed(truth_W, X_CW);
  s.cloud_C = testing::SingleView(s.truth_C, X_CW * target_W, radius, 0.003, 0.0015, &rng);
  s.plane_C.head<3>() = X_CW.linear() * Eigen::Vector3d::UnitZ();
  s.plane_C[3] = X_WC.translation().z();
  // The far side from behind-above and from below (no table in the way), without noise; keep the
  // points whose surface faces away from the camera.
  for (double elevation : {40.0, -40.0}) {
    const Eigen::Isometry3d X_WB =
        testing::LookAt(target_W, 0.8, elevation * kPi / 180, azimuth + kPi);
    const Eigen::Isometry3d X_CB = X_CW * X_WB;
    const PointCloud back =
        testing::SingleView(testing::Transformed(truth_W, X_WB.inverse()),
                            X_WB.inverse() * target_W, radius, 0.006, 0.0, &rng);
    for (size_t i = 0; i < back.size(); ++i) {
      const Eigen::Vector3d p_C = X_CB * back.points[i].cast<double>();
      const Eigen::Vector3d n_C = X_CB.linear() * back.normals[i].cast<double>();
      if (n_C.dot(-p_C) < 0) s.hidden_C.push_back(p_C);
    }
  }
  return s;
}

// Checks the mesh's topology, accuracy, coverage of the hidden side and volume.
void ExpectGoodMesh(const Scenario& s, const ObjectMeshResult& r) {
  ASSERT_TRUE(r.reconstructed) << r.message;
  const model::MeshTopology topo = model::AnalyzeTopology(r.mesh_C);
  EXPECT_TRUE(topo.closed()) << topo.ToString();
  EXPECT_GT(model::SignedVolume(r.mesh_C), 0.0);

  std::vector<double> dv;
  for (const auto& v : r.mesh_C.vertices) dv.push_back(testing::DistanceToUnion(s.truth_C, v));
  EXPECT_LT(testing::Quantile(dv, 0.5), kMedianTol);
  EXPECT_LT(testing::Quantile(dv, 0.9), kP90Tol);

  ASSERT_GT(s.hidden_C.size(), 50u);
  std::vector<double> dh;
  for (size_t i = 0; i < s.hidden_C.size(); i += 3) {
    dh.push_back(testing::DistanceToMesh(r.mesh_C, s.hidden_C[i]));
  }
  EXPECT_LT(testing::Quantile(dh, 0.5), kMedianTol);
  EXPECT_LT(testing::Quantile(dh, 0.9), kP90Tol);

  const double truth = testing::UnionVolume(s.truth_C, 0.001);
  EXPECT_NEAR(r.volume / truth, 1.0, kVolumeTol) << "mesh " << r.volume << " true " << truth;
  std::printf(
      "  %s\n  vertices to truth median %.2f mm, p90 %.2f mm; hidden to mesh median %.2f mm, "
      "p90 %.2f mm; volume %.1f%% of true\n",
      r.message.c_str(), testing::Quantile(dv, 0.5) * 1e3, testing::Quantile(dv, 0.9) * 1e3,
      testing::Quantile(dh, 0.5) * 1e3, testing::Quantile(dh, 0.9) * 1e3, 100.0 * r.volume / truth);
}

TEST(BuildObjectMeshTest, UprightCylinderIsClosedAccurateAndCompleted) {
  const std::vector<model::Primitive> truth{
      Prim("body", model::Cylinder(0.04, 0.12), {0, 0, 0.06})};
  const Scenario s = MakeScenario(truth, {0, 0, 0.06}, 0.08, 0.3, 1);
  ExpectGoodMesh(s, BuildObjectMesh(s.cloud_C, s.truth_C, s.plane_C));
}

TEST(BuildObjectMeshTest, SphereIsClosedAccurateAndCompleted) {
  const std::vector<model::Primitive> truth{Prim("ball", model::Sphere(0.05), {0, 0, 0.05})};
  const Scenario s = MakeScenario(truth, {0, 0, 0.05}, 0.06, 1.0, 2);
  ExpectGoodMesh(s, BuildObjectMesh(s.cloud_C, s.truth_C, s.plane_C));
}

TEST(BuildObjectMeshTest, BoxIsClosedAccurateAndCompleted) {
  const std::vector<model::Primitive> truth{
      Prim("box", model::Box(0.08, 0.06, 0.10), {0, 0, 0.05}, 0.5)};
  const Scenario s = MakeScenario(truth, {0, 0, 0.05}, 0.08, 0.2, 3);
  ExpectGoodMesh(s, BuildObjectMesh(s.cloud_C, s.truth_C, s.plane_C));
}

TEST(BuildObjectMeshTest, MugWithHandleIsOneClosedAccurateMesh) {
  const std::vector<model::Primitive> truth{
      Prim("body", model::Cylinder(0.04, 0.10), {0, 0, 0.05}),
      Prim("handle", model::Box(0.03, 0.012, 0.07), {0.052, 0, 0.05})};
  const Scenario s = MakeScenario(truth, {0.01, 0, 0.05}, 0.09, 1.0, 4);
  ExpectGoodMesh(s, BuildObjectMesh(s.cloud_C, s.truth_C, s.plane_C));
}

TEST(BuildObjectMeshTest, FittedPrimitivesSomewhatOffStillGiveAnAccurateMesh) {
  // What a fitter might return for the mug: radius 2 mm large, centre 2 mm off sideways, axis
  // tilted 2°, 5 mm short at the bottom; the handle box 3 mm off.
  const std::vector<model::Primitive> truth{
      Prim("body", model::Cylinder(0.04, 0.10), {0, 0, 0.05}),
      Prim("handle", model::Box(0.03, 0.012, 0.07), {0.052, 0, 0.05})};
  const Scenario s = MakeScenario(truth, {0.01, 0, 0.05}, 0.09, 1.0, 8);
  std::vector<model::Primitive> fitted_W{
      Prim("body", model::Cylinder(0.042, 0.095), {0, 0.002, 0.0525}),
      Prim("handle", model::Box(0.03, 0.012, 0.07), {0.055, 0, 0.05})};
  fitted_W[0].X_WP.linear() =
      Eigen::AngleAxisd(2 * kPi / 180, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const Eigen::Isometry3d X_CW = s.truth_C[0].X_WP * truth[0].X_WP.inverse();
  ExpectGoodMesh(s, BuildObjectMesh(s.cloud_C, testing::Transformed(fitted_W, X_CW), s.plane_C));
}

TEST(BuildObjectMeshTest, SameInputGivesTheSameMesh) {
  const std::vector<model::Primitive> truth{Prim("ball", model::Sphere(0.04), {0, 0, 0.04})};
  const Scenario s = MakeScenario(truth, {0, 0, 0.04}, 0.05, 0.0, 5);
  const ObjectMeshResult a = BuildObjectMesh(s.cloud_C, s.truth_C, s.plane_C);
  const ObjectMeshResult b = BuildObjectMesh(s.cloud_C, s.truth_C, s.plane_C);
  ASSERT_EQ(a.mesh_C.vertices.size(), b.mesh_C.vertices.size());
  ASSERT_EQ(a.mesh_C.triangles, b.mesh_C.triangles);
  for (size_t i = 0; i < a.mesh_C.vertices.size(); ++i) {
    ASSERT_EQ(a.mesh_C.vertices[i], b.mesh_C.vertices[i]) << i;
  }
}

TEST(BuildObjectMeshTest, WithoutSupportTheBottomComesFromThePrimitive) {
  // A cylinder seen from above and no plane: its own bottom disc closes it.
  const std::vector<model::Primitive> truth{
      Prim("body", model::Cylinder(0.03, 0.08), {0, 0, 0.04})};
  const Scenario s = MakeScenario(truth, {0, 0, 0.04}, 0.06, 0.7, 6);
  const ObjectMeshResult r = BuildObjectMesh(s.cloud_C, s.truth_C, std::nullopt);
  ExpectGoodMesh(s, r);
}

TEST(BuildObjectMeshTest, TooFewPointsFallsBackToThePrimitives) {
  const std::vector<model::Primitive> truth{
      Prim("body", model::Cylinder(0.03, 0.08), {0, 0, 0.04})};
  const Scenario s = MakeScenario(truth, {0, 0, 0.04}, 0.06, 0.7, 7);
  PointCloud few;
  few.points.assign(s.cloud_C.points.begin(), s.cloud_C.points.begin() + 10);
  few.normals.assign(s.cloud_C.normals.begin(), s.cloud_C.normals.begin() + 10);
  const ObjectMeshResult r = BuildObjectMesh(few, s.truth_C, s.plane_C);
  EXPECT_FALSE(r.reconstructed);
  EXPECT_TRUE(model::AnalyzeTopology(r.mesh_C).closed());
  EXPECT_NEAR(r.volume, kPi * 0.03 * 0.03 * 0.08, 0.01 * kPi * 0.03 * 0.03 * 0.08);  // 48 facets
  EXPECT_NE(r.message.find("fell back"), std::string::npos) << r.message;

  // Zero normals are not used: as good as no points.
  PointCloud flat = s.cloud_C;
  for (auto& n : flat.normals) n.setZero();
  const ObjectMeshResult unusable = BuildObjectMesh(flat, s.truth_C, s.plane_C);
  EXPECT_EQ(unusable.cloud_points, 0);
  EXPECT_FALSE(unusable.reconstructed);

  const ObjectMeshResult none = BuildObjectMesh(PointCloud{}, {}, std::nullopt);
  EXPECT_FALSE(none.reconstructed);
  EXPECT_TRUE(none.mesh_C.empty());
}

TEST(BuildObjectMeshTest, BadInputThrowsNamingTheField) {
  PointCloud c;
  c.points.emplace_back(0.f, 0.f, 1.f);
  EXPECT_THROW_MESSAGE(BuildObjectMesh(c, {}, std::nullopt), "one normal per point");
  c.normals.emplace_back(0.f, 0.f, -1.f);
  EXPECT_THROW_MESSAGE(BuildObjectMesh(c, {}, Eigen::Vector4d(0, 2, 0, 1)), "unit normal");
  ObjectMeshOptions o;
  o.cell_size = -1;
  EXPECT_THROW_MESSAGE(BuildObjectMesh(c, {}, std::nullopt, o), "cell_size.*-1");
  o = {};
  o.blend_radius = -1;
  std::string error;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("blend_radius"), std::string::npos) << error;
  EXPECT_TRUE(ObjectMeshOptions{}.IsValid(nullptr));
}

// An upright cylinder for a cluster standing on `plane`: the axis along the plane's normal, the
// circle fitted (algebraic least squares) to the points projected on the plane, the height the
// highest point's. What a fitter would give, made here so this test does not need one.
model::Primitive UprightCylinder(const PointCloud& cluster, const Eigen::Vector4d& plane) {
  const Eigen::Vector3d n = plane.head<3>();
  const Eigen::Vector3d u = n.unitOrthogonal(), v = n.cross(u);
  std::vector<Eigen::Vector2d> xy;
  double top = 0;
  for (const auto& q : cluster.points) {
    const Eigen::Vector3d p = q.cast<double>();
    xy.emplace_back(u.dot(p), v.dot(p));
    top = std::max(top, n.dot(p) + plane[3]);
  }
  // Refit on the points within 5 mm of the last circle, so that the handle drops out.
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  double r = -1;
  for (int iteration = 0; iteration < 5; ++iteration) {
    std::vector<Eigen::Vector2d> in;
    for (const auto& q : xy)
      if (r < 0 || std::abs((q - centre).norm() - r) < 0.005) in.push_back(q);
    Eigen::MatrixXd A(in.size(), 3);
    Eigen::VectorXd b(in.size());
    for (size_t i = 0; i < in.size(); ++i) {
      A.row(i) << in[i].x(), in[i].y(), 1;
      b[i] = in[i].squaredNorm();
    }
    const Eigen::Vector3d c = A.colPivHouseholderQr().solve(b);
    centre = c.head<2>() / 2;
    r = std::sqrt(c[2] + centre.squaredNorm());
  }
  model::Primitive body{"body", model::Cylinder(r, top), Eigen::Isometry3d::Identity(), {}, {}};
  body.X_WP.linear() << u, v, n;
  body.X_WP.translation() = centre.x() * u + centre.y() * v + (0.5 * top - plane[3]) * n;
  return body;
}

TEST(BuildObjectMeshRecordedTest, PclMugSceneGivesAClosedMeshHuggingTheCylinder) {
  const std::string path = testing_util::SharedCloudPath("pcl_table_scene_mug_stereo_textured.pcd");
  SKIP_IF_SHARED_ABSENT(path);
  const CleanResult clean = CleanCloud(LoadCloud(path).cloud);
  const SupportResult support = FindSupport(clean.cloud);
  ASSERT_TRUE(support.found) << support.message;
  const ClusterResult clusters = ClusterObjects(support.above);
  ASSERT_FALSE(clusters.objects.empty()) << clusters.message;
  const PointCloud& mug = clusters.objects[0];
  const model::Primitive body = UprightCylinder(mug, support.plane);
  // PROVENANCE.md: r = 39.6 mm (PCL's tutorial), about 0.11 m tall.
  const double r = std::get<model::Cylinder>(body.shape).radius();
  ASSERT_NEAR(r, 0.0396, 0.005);
  const ObjectMeshResult m = BuildObjectMesh(mug, {body}, support.plane);
  ASSERT_TRUE(m.reconstructed) << m.message;
  EXPECT_TRUE(model::AnalyzeTopology(m.mesh_C).closed());
  std::vector<double> d;
  for (const auto& p : m.mesh_C.vertices) d.push_back(std::abs(model::SignedDistance(body, p)));
  // Most of the mesh is the body. Looser than the synthetic bound: stereo noise, the inside seen
  // through the opening, and the handle, which is not in the primitive.
  constexpr double kRecordedMedianTol = 5e-3;
  EXPECT_LT(testing::Quantile(d, 0.5), kRecordedMedianTol);
  EXPECT_NEAR(m.volume / model::Volume(body), 1.0, 0.3);
  std::printf(
      "  %s\n  r %.1f mm; vertices to the cylinder median %.2f mm, p90 %.2f mm; volume "
      "%.0f%% of the cylinder\n",
      m.message.c_str(), r * 1e3, testing::Quantile(d, 0.5) * 1e3, testing::Quantile(d, 0.9) * 1e3,
      100 * m.volume / model::Volume(body));
}

}  // namespace
}  // namespace perception
