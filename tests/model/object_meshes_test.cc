#include "model/object_meshes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>

#include "model/mesh_properties.h"
#include "model/pose.h"
#include "model/scene.h"
#include "tests/common/test_util.h"

namespace model {
namespace {

std::string ModelPath(const std::string& file) {
  return std::string(PRIMGRASP_DATA_DIR) + "/models/" + file;
}

// Generalised winding number of a closed outward mesh about p: 1 inside, 0
// outside.
double WindingNumber(const TriangleMesh& m, const Eigen::Vector3d& p) {
  double solid_angle = 0;
  for (const auto& t : m.triangles) {
    const Eigen::Vector3d a = m.vertices[t[0]] - p, b = m.vertices[t[1]] - p,
                          c = m.vertices[t[2]] - p;
    const double la = a.norm(), lb = b.norm(), lc = c.norm();
    // Van Oosterom and Strackee's formula for the solid angle of a triangle.
    solid_angle +=
        2 * std::atan2(a.dot(b.cross(c)), la * lb * lc + a.dot(b) * lc +
                                              b.dot(c) * la + c.dot(a) * lb);
  }
  return solid_angle / (4 * M_PI);
}

TEST(ObjectMeshTest, EveryMeshIsClosedOutwardAndAFewThousandTriangles) {
  // Euler characteristic 2 - 2 genus: the mug's handle makes a hole through it.
  const std::map<std::string, int> kEuler = {
      {"mug", 0}, {"phone", 2}, {"flask", 2}, {"airplane", 2}};
  for (const std::string& name : ObjectMeshNames()) {
    SCOPED_TRACE(name);
    const TriangleMesh m = ObjectMesh(name);
    const MeshTopology t = AnalyzeTopology(m);
    EXPECT_TRUE(t.closed()) << t.ToString();
    EXPECT_EQ(t.euler_characteristic(), kEuler.at(name)) << t.ToString();
    EXPECT_EQ(t.vertices,
              static_cast<int>(m.vertices.size()));  // no stray vertices
    EXPECT_GT(SignedVolume(m), 0);
    EXPECT_GE(m.triangles.size(), 2000u);
    EXPECT_LE(m.triangles.size(), 10000u);
  }
  EXPECT_THROW_MESSAGE(ObjectMesh("teapot"), "unknown object 'teapot'");
}

TEST(ObjectMeshTest, EveryMeshStandsOnTheTableCentredOnTheOrigin) {
  constexpr double kTol = 1e-12;
  for (const std::string& name : ObjectMeshNames()) {
    SCOPED_TRACE(name);
    const Eigen::AlignedBox3d box = ObjectMesh(name).Bounds();
    EXPECT_NEAR(box.min().z(), 0, kTol);
    EXPECT_NEAR(box.min().y(), -box.max().y(), kTol);
    // The mug is centred on its cup; its handle sticks out at +x.
    if (name == "mug") {
      EXPECT_NEAR(box.min().x(), -0.040, kTol);
    } else {
      EXPECT_NEAR(box.min().x(), -box.max().x(), kTol);
    }
  }
}

TEST(ObjectMeshTest, SolidAndHollowPartsAreWhereTheyShouldBe) {
  constexpr double kTol =
      1e-9;  // the winding number of a closed mesh is an integer
  struct Probe {
    std::string object, where;
    Eigen::Vector3d p;
    double inside;
  };
  const std::vector<Probe> probes = {
      {"mug", "cavity", {0, 0, 0.05}, 0},
      {"mug", "wall", {-0.038, 0, 0.05}, 1},
      {"mug", "floor", {0, 0, 0.004}, 1},
      {"mug", "handle", {0.072, 0, 0.056}, 1},
      {"mug", "opening of the handle", {0.055, 0, 0.056}, 0},
      {"phone", "handle", {0, 0, 0.038}, 1},
      {"phone", "under the handle", {0, 0, 0.01}, 0},
      {"phone", "ear piece", {0.08, 0, 0.01}, 1},
      {"phone", "mouth piece", {-0.08, 0, 0.01}, 1},
      {"flask", "inside the glass", {0, 0, 0.06}, 0},
      {"flask", "bottom glass", {0.02, 0, 0.0015}, 1},
      {"flask", "neck glass", {-0.016, 0, 0.15}, 1},
      {"flask", "lip", {0.018, 0, 0.177}, 1},
      {"airplane", "fuselage", {0, 0, 0.025}, 1},
      {"airplane", "right wing", {0.02, 0.1, 0.025}, 1},
      {"airplane", "left wing", {0.02, -0.17, 0.025}, 1},
      {"airplane", "above the wing", {0.02, 0.1, 0.035}, 0},
      {"airplane", "tail plane", {-0.165, -0.05, 0.025}, 1},
      {"airplane", "fin", {-0.17, 0, 0.07}, 1},
      {"airplane", "beside the fin", {-0.17, 0.01, 0.07}, 0},
  };
  std::map<std::string, TriangleMesh> meshes;
  for (const std::string& name : ObjectMeshNames())
    meshes[name] = ObjectMesh(name);
  for (const Probe& p : probes) {
    EXPECT_NEAR(WindingNumber(meshes.at(p.object), p.p), p.inside, kTol)
        << p.object << " " << p.where;
  }
}

TEST(ObjectMeshTest, MugVolumeMatchesItsDimensions) {
  // Cup: an 80 x 100 mm cylinder less a 72 mm bore 92 mm deep. Handle: a
  // superellipse section (semi-axes 6.5 and 5.5 mm, exponent 0.7) swept along
  // the centre line's arc.
  const double cup = M_PI * (0.04 * 0.04 * 0.1 - 0.036 * 0.036 * 0.092);
  const double n = 2 / 0.7;
  const double section = 4 * 0.0065 * 0.0055 *
                         std::pow(std::tgamma(1 + 1 / n), 2) /
                         std::tgamma(1 + 2 / n);
  // The arc through (0.043, +-0.024) relative to mid-height and (0.072, 0).
  const double xc =
      (0.072 * 0.072 - 0.043 * 0.043 - 0.024 * 0.024) / (2 * (0.072 - 0.043));
  const double a = 0.072 - xc;
  const double arc = 2 * a * std::acos((0.043 - xc) / a);
  constexpr double kRelTol =
      0.01;  // fillets, the rim's roundness, facets and the fairings
  EXPECT_NEAR(SignedVolume(MugMesh()) / (cup + section * arc), 1.0, kRelTol);
}

TEST(ObjectMeshTest, ShippedPlyFilesAreTheGeneratorsOutput) {
  constexpr double kFloatTol =
      2e-8;  // float32 rounding of coordinates within 0.2 m
  constexpr std::uintmax_t kMaxBytes = 300 * 1024;
  for (const std::string& name : ObjectMeshNames()) {
    SCOPED_TRACE(name);
    const TriangleMesh generated = ObjectMesh(name);
    const TriangleMesh shipped = ReadPly(ModelPath(name + ".ply"));
    ASSERT_EQ(shipped.vertices.size(), generated.vertices.size());
    ASSERT_EQ(shipped.triangles, generated.triangles);
    double err = 0;
    for (size_t i = 0; i < shipped.vertices.size(); ++i) {
      err = std::max(
          err,
          (shipped.vertices[i] - generated.vertices[i]).cwiseAbs().maxCoeff());
    }
    EXPECT_LE(err, kFloatTol);
    EXPECT_LE(std::filesystem::file_size(ModelPath(name + ".ply")), kMaxBytes);
  }
}

// How far p (in W) lies outside the primitive, measured as the inflation that
// would take it in.
double Outside(const Primitive& prim, const Eigen::Vector3d& p_W) {
  const Eigen::Vector3d p = prim.X_WP.inverse() * p_W;
  const double radial = std::hypot(p.x(), p.y());
  if (const auto* s = std::get_if<Sphere>(&prim.shape))
    return std::max(0.0, p.norm() - s->radius());
  if (const auto* c = std::get_if<Cylinder>(&prim.shape)) {
    return std::max(
        {0.0, radial - c->radius(), std::abs(p.z()) - c->height() / 2});
  }
  if (const auto* k = std::get_if<Cone>(&prim.shape)) {
    const double h = k->height();
    const double r = k->radius() * std::clamp((h / 2 - p.z()) / h, 0.0, 1.0);
    return std::max({0.0, radial - r, std::abs(p.z()) - h / 2});
  }
  const Eigen::Vector3d half = std::get<Box>(prim.shape).size() / 2;
  return std::max(0.0, (p.cwiseAbs() - half).maxCoeff());
}

struct ShippedModel {
  std::string name, material;
  // The true mesh lies within this inflation of the primitives (1e-6: float32
  // PLY coordinates)...
  double margin;
  // ...except where a part is deliberately not modelled.
  std::function<bool(const Eigen::Vector3d&)> unmodelled;
};

const std::vector<ShippedModel>& ShippedModels() {
  static const std::vector<ShippedModel> kModels = {
      // The cylinder and the box contain the whole mug, handle and fairings
      // included.
      {"mug", "glass", 1e-6, {}},
      // Where the handle widens into the cups (|x| 40..50 mm) it reaches up
      // to 3.1 mm below the
      // handle box, short of the cup boxes.
      {"phone", "plastic", 0.0035, {}},
      // The cone is kept short enough for its apex to stay inside the neck, so
      // it runs up to
      // 2.3 mm inside the flask's sloping side.
      {"flask", "glass", 0.0025, {}},
      // Like the paper, no box for the vertical tail fin (above the fuselage);
      // the boxes contain
      // the rest, fairings included.
      {"airplane", "plastic", 1e-6,
       [](const Eigen::Vector3d& p) { return p.z() > 0.05 && p.x() < -0.1; }},
  };
  return kModels;
}

TEST(ShippedModelTest, EveryModelLoadsWithAClosedMeshAndItsCentreOfMass) {
  constexpr double kComTol =
      2e-5;  // the YAML gives the centre of mass to 0.01 mm
  for (const ShippedModel& sm : ShippedModels()) {
    SCOPED_TRACE(sm.name);
    const Scene scene = LoadScene(ModelPath(sm.name + ".yaml"));
    EXPECT_EQ(scene.frame, "world");
    EXPECT_TRUE(scene.obstacles.empty());
    ASSERT_EQ(scene.objects.size(), 1u);
    const SceneObject& o = scene.objects[0];
    EXPECT_EQ(o.name, sm.name);
    EXPECT_EQ(o.material, sm.material);
    EXPECT_EQ(std::filesystem::path(o.mesh_path).filename(), sm.name + ".ply");
    const TriangleMesh mesh = ReadPly(o.mesh_path);
    EXPECT_TRUE(AnalyzeTopology(mesh).closed())
        << AnalyzeTopology(mesh).ToString();
    EXPECT_TRUE(testing_util::CompareMatrices(CenterOfMass(o),
                                              SolidCentroid(mesh), kComTol));
  }
}

TEST(ShippedModelTest, PrimitivesHugTheTrueMesh) {
  for (const ShippedModel& sm : ShippedModels()) {
    SCOPED_TRACE(sm.name);
    const SceneObject o = LoadScene(ModelPath(sm.name + ".yaml")).objects[0];
    const TriangleMesh mesh = ReadPly(o.mesh_path);
    // Every vertex of the mesh is in (or near) some primitive...
    double worst = 0;
    Eigen::Vector3d worst_p = Eigen::Vector3d::Zero();
    for (const Eigen::Vector3d& v : mesh.vertices) {
      if (sm.unmodelled && sm.unmodelled(v)) continue;
      double d = std::numeric_limits<double>::infinity();
      for (const Primitive& p : o.primitives) d = std::min(d, Outside(p, v));
      if (d > worst) {
        worst = d;
        worst_p = v;
      }
    }
    EXPECT_LE(worst, sm.margin) << "at " << ToString(worst_p);
    // ...and no primitive sticks out of the mesh's bounds.
    Eigen::AlignedBox3d bounds = mesh.Bounds();
    bounds.extend(bounds.min() - Eigen::Vector3d::Constant(sm.margin));
    bounds.extend(bounds.max() + Eigen::Vector3d::Constant(sm.margin));
    for (const Primitive& p : o.primitives) {
      const Eigen::AlignedBox3d b =
          Tessellate(p.shape).Transformed(p.X_WP).Bounds();
      EXPECT_TRUE(bounds.contains(b)) << ToString(p);
    }
  }
}

}  // namespace
}  // namespace model
