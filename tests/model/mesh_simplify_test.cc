#include "model/mesh_simplify.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "model/mesh_properties.h"
#include "tests/common/test_util.h"

namespace model {
namespace {

// A box of full sides `size` whose every face is an n x n grid of squares (two triangles each),
// counter-clockwise seen from outside: a closed mesh with many coplanar triangles.
TriangleMesh GriddedBox(const Eigen::Vector3d& size, int n) {
  TriangleMesh m;
  for (int axis = 0; axis < 3; ++axis) {
    for (int side : {-1, 1}) {
      const int a = (axis + 1) % 3, b = (axis + 2) % 3;
      const int base = static_cast<int>(m.vertices.size());
      for (int i = 0; i <= n; ++i) {
        for (int j = 0; j <= n; ++j) {
          Eigen::Vector3d p;
          p[axis] = side * size[axis] / 2;
          p[a] = (static_cast<double>(i) / n - 0.5) * size[a];
          p[b] = (static_cast<double>(j) / n - 0.5) * size[b];
          m.vertices.push_back(p);
        }
      }
      auto id = [&](int i, int j) { return base + i * (n + 1) + j; };
      for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j) {
          // (a, b, axis) is right-handed, so a -> b runs counter-clockwise seen from +axis.
          Eigen::Vector3i t1(id(i, j), id(i + 1, j), id(i + 1, j + 1));
          Eigen::Vector3i t2(id(i, j), id(i + 1, j + 1), id(i, j + 1));
          if (side < 0) std::swap(t1[1], t1[2]), std::swap(t2[1], t2[2]);
          m.triangles.push_back(t1);
          m.triangles.push_back(t2);
        }
      }
    }
  }
  // Weld the faces' shared edges and corners.
  std::vector<int> to(m.vertices.size());
  std::vector<Eigen::Vector3d> kept;
  for (size_t v = 0; v < m.vertices.size(); ++v) {
    const auto same = std::find_if(kept.begin(), kept.end(), [&](const Eigen::Vector3d& k) {
      return (k - m.vertices[v]).norm() < 1e-12;
    });
    to[v] = static_cast<int>(same - kept.begin());
    if (same == kept.end()) kept.push_back(m.vertices[v]);
  }
  m.vertices = kept;
  for (auto& t : m.triangles) t = Eigen::Vector3i(to[t[0]], to[t[1]], to[t[2]]);
  return m;
}

// A torus of radii R (of the tube's centre circle) and r (of the tube), n x m facets.
TriangleMesh Torus(double R, double r, int n, int m) {
  TriangleMesh t;
  for (int i = 0; i < n; ++i) {
    const double u = 2 * M_PI * i / n;
    for (int j = 0; j < m; ++j) {
      const double v = 2 * M_PI * j / m;
      t.vertices.emplace_back((R + r * std::cos(v)) * std::cos(u),
                              (R + r * std::cos(v)) * std::sin(u), r * std::sin(v));
    }
  }
  auto id = [&](int i, int j) { return (i % n) * m + (j % m); };
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < m; ++j) {
      t.triangles.emplace_back(id(i, j), id(i + 1, j), id(i + 1, j + 1));
      t.triangles.emplace_back(id(i, j), id(i + 1, j + 1), id(i, j + 1));
    }
  }
  return t;
}

// The smallest corner angle of any triangle of `m` (radians).
double SmallestCorner(const TriangleMesh& m) {
  double smallest = M_PI;
  for (const auto& t : m.triangles) {
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d& p = m.vertices[t[k]];
      const Eigen::Vector3d x = m.vertices[t[(k + 1) % 3]] - p, y = m.vertices[t[(k + 2) % 3]] - p;
      smallest =
          std::min(smallest, std::acos(std::clamp(x.dot(y) / (x.norm() * y.norm()), -1.0, 1.0)));
    }
  }
  return smallest;
}

TEST(SimplifyMeshTest, TheFixturesAreClosedAndOutward) {
  for (const TriangleMesh& m : {GriddedBox({0.1, 0.06, 0.04}, 10), Torus(0.05, 0.02, 64, 32),
                                Tessellate(Sphere(0.05), 96)}) {
    EXPECT_TRUE(AnalyzeTopology(m).closed()) << AnalyzeTopology(m).ToString();
    EXPECT_GT(SignedVolume(m), 0);
  }
}

TEST(SimplifyMeshTest, FlatFacesCollapseOntoTheBoxExactly) {
  const Eigen::Vector3d size(0.1, 0.06, 0.04);
  const TriangleMesh box = GriddedBox(size, 10);
  const SimplifyResult r = SimplifyMesh(box);
  const MeshTopology topo = AnalyzeTopology(r.mesh);
  EXPECT_TRUE(topo.closed()) << topo.ToString();
  EXPECT_EQ(topo.euler_characteristic(), 2);
  // Every collapse on a face's plane costs nothing; what stops them is the link condition and
  // the slivers. 1200 triangles become a few dozen.
  EXPECT_LE(r.mesh.triangles.size(), 100u) << r.message;
  constexpr double kTol = 1e-12;  // the vertices are the grid's own points or their midpoints
  for (const auto& p : r.mesh.vertices) {
    const Eigen::Vector3d q = p.cwiseAbs() - size / 2;
    EXPECT_LE(q.maxCoeff(), kTol);   // inside or on the box
    EXPECT_GE(q.maxCoeff(), -kTol);  // on a face
  }
  EXPECT_NEAR(SignedVolume(r.mesh), size.prod(), kTol);
}

TEST(SimplifyMeshTest, ASphereKeepsItsShapeWithinTheBound) {
  constexpr double kRadius = 0.05;
  const TriangleMesh sphere = Tessellate(Sphere(kRadius), 96);
  SimplifyOptions o;
  o.max_error = 0.0005;
  const SimplifyResult r = SimplifyMesh(sphere, o);
  const MeshTopology topo = AnalyzeTopology(r.mesh);
  EXPECT_TRUE(topo.closed()) << topo.ToString();
  EXPECT_EQ(topo.euler_characteristic(), 2);
  EXPECT_LT(2 * r.mesh.triangles.size(), sphere.triangles.size()) << r.message;
  EXPECT_LE(r.max_error, o.max_error);
  // A kept vertex lies within max_error of the planes of the facets it replaced, and those
  // planes within the tessellation's sagitta, r (1 - cos(pi / 96)), of the sphere.
  const double sagitta = kRadius * (1 - std::cos(M_PI / 96));
  for (const auto& p : r.mesh.vertices) {
    EXPECT_NEAR(p.norm(), kRadius, o.max_error + sagitta);
  }
  EXPECT_NEAR(SignedVolume(r.mesh) / SignedVolume(sphere), 1.0, 0.01);
  // No facet turned inside out: every normal points away from the centre.
  for (size_t t = 0; t < r.mesh.triangles.size(); ++t) {
    const Eigen::Vector3i& f = r.mesh.triangles[t];
    const Eigen::Vector3d c =
        (r.mesh.vertices[f[0]] + r.mesh.vertices[f[1]] + r.mesh.vertices[f[2]]) / 3;
    EXPECT_GT(r.mesh.FaceNormal(static_cast<int>(t)).dot(c.normalized()), 0.7);
  }
  // No new sliver: a corner under min_angle (5°) only where one was (the poles' fans have
  // 360° / 96 = 3.75° corners).
  EXPECT_GE(SmallestCorner(r.mesh), std::min(o.min_angle, SmallestCorner(sphere)) - 1e-9);
  EXPECT_LT(SmallestCorner(sphere), o.min_angle);  // the fixture does test the exception
}

TEST(SimplifyMeshTest, ATetrahedronBesideAnotherPieceStaysATetrahedron) {
  // Any collapse of a tetrahedron's edge leaves two faces on the same three vertices; the link
  // condition refuses it even when the rest of the mesh still has faces to spare.
  TriangleMesh m = Tessellate(Sphere(0.05), 32);
  const int base = static_cast<int>(m.vertices.size());
  const double s = 0.001;  // small and flat: its collapses would be cheap
  for (const Eigen::Vector3d& p : {Eigen::Vector3d(0.2, 0, 0), Eigen::Vector3d(0.2 + s, 0, 0),
                                   Eigen::Vector3d(0.2, s, 0), Eigen::Vector3d(0.2, 0, s / 10)}) {
    m.vertices.push_back(p);
  }
  for (const Eigen::Vector3i& t : {Eigen::Vector3i(0, 2, 1), Eigen::Vector3i(0, 1, 3),
                                   Eigen::Vector3i(0, 3, 2), Eigen::Vector3i(1, 2, 3)}) {
    m.triangles.push_back(t + Eigen::Vector3i::Constant(base));
  }
  ASSERT_TRUE(AnalyzeTopology(m).closed()) << AnalyzeTopology(m).ToString();
  ASSERT_GT(SignedVolume(m), SignedVolume(Tessellate(Sphere(0.05), 32)));
  SimplifyOptions o;
  o.max_error = 0.002;
  const SimplifyResult r = SimplifyMesh(m, o);
  EXPECT_GT(r.collapses, 0);  // the sphere is simplified
  const MeshTopology topo = AnalyzeTopology(r.mesh);
  EXPECT_TRUE(topo.closed()) << topo.ToString();
  EXPECT_EQ(topo.euler_characteristic(), 4);  // two pieces of genus 0
  std::vector<std::array<int, 3>> faces;
  for (const auto& t : r.mesh.triangles) {
    std::array<int, 3> f = {t[0], t[1], t[2]};
    std::sort(f.begin(), f.end());
    faces.push_back(f);
  }
  std::sort(faces.begin(), faces.end());
  EXPECT_EQ(std::adjacent_find(faces.begin(), faces.end()), faces.end())
      << "two faces on the same three vertices";
}

TEST(SimplifyMeshTest, ATorusStaysOfGenusOne) {
  const TriangleMesh torus = Torus(0.05, 0.02, 96, 48);
  const SimplifyResult r = SimplifyMesh(torus);
  const MeshTopology topo = AnalyzeTopology(r.mesh);
  EXPECT_TRUE(topo.closed()) << topo.ToString();
  EXPECT_EQ(topo.euler_characteristic(), 0);
  EXPECT_LT(r.mesh.triangles.size(), torus.triangles.size());
}

TEST(SimplifyMeshTest, ZeroErrorAndOpenMeshesAreLeftAsTheyAre) {
  const TriangleMesh sphere = Tessellate(Sphere(0.05), 32);
  SimplifyOptions off;
  off.max_error = 0;
  const SimplifyResult same = SimplifyMesh(sphere, off);
  EXPECT_EQ(same.collapses, 0);
  EXPECT_EQ(same.mesh.vertices, sphere.vertices);
  EXPECT_EQ(same.mesh.triangles, sphere.triangles);

  TriangleMesh open = sphere;
  open.triangles.pop_back();
  const SimplifyResult kept = SimplifyMesh(open);
  EXPECT_EQ(kept.mesh.triangles, open.triangles);
  EXPECT_NE(kept.message.find("not simplified"), std::string::npos) << kept.message;
}

TEST(SimplifyMeshTest, TheSameInputGivesTheSameMesh) {
  const TriangleMesh torus = Torus(0.05, 0.02, 64, 32);
  const SimplifyResult a = SimplifyMesh(torus), b = SimplifyMesh(torus);
  EXPECT_EQ(a.mesh.vertices, b.mesh.vertices);
  EXPECT_EQ(a.mesh.triangles, b.mesh.triangles);
}

TEST(SimplifyMeshTest, BadOptionsAreRefusedByName) {
  SimplifyOptions o;
  std::string error;
  o.max_error = std::nan("");
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("max_error"), std::string::npos) << error;
  EXPECT_THROW_MESSAGE(SimplifyMesh(Tessellate(Sphere(0.05), 16), o), "max_error");
  o = SimplifyOptions{};
  o.min_angle = 2.0;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("min_angle"), std::string::npos) << error;
}

}  // namespace
}  // namespace model
