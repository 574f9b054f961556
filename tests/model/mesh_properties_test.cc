#include "model/mesh_properties.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "model/pose.h"
#include "tests/common/test_util.h"

namespace model {
namespace {

TEST(SolidCentroidTest, BoxAwayFromTheOriginHasItsCentreAndVolume) {
  const Eigen::Isometry3d X =
      MakePose({1.5, -2, 0.25}, {0.1, 0.2, 0.3, 0.927362}, 1e-6);
  const TriangleMesh m = Tessellate(Box(0.1, 0.2, 0.3)).Transformed(X);
  constexpr double kTol =
      1e-12;  // rounding of 12 triangles a few metres from the origin
  EXPECT_TRUE(
      testing_util::CompareMatrices(SolidCentroid(m), X.translation(), kTol));
  EXPECT_NEAR(SignedVolume(m), 0.1 * 0.2 * 0.3, kTol);
}

TEST(SolidCentroidTest, ConeCentroidIsAQuarterOfItsHeightAboveTheBase) {
  // Any pyramid, so also the faceted cone, has its centroid at h/4 above the
  // base.
  const TriangleMesh m = Tessellate(Cone(0.05, 0.2), 64);
  constexpr double kTol = 1e-12;
  EXPECT_TRUE(testing_util::CompareMatrices(
      SolidCentroid(m), Eigen::Vector3d(0, 0, -0.05), kTol));
}

TEST(SignedVolumeTest, InsideOutMeshIsNegativeAndHasNoCentroid) {
  TriangleMesh m = Tessellate(Sphere(0.1), 32);
  const double v = SignedVolume(m);
  EXPECT_GT(v, 0);
  for (auto& t : m.triangles) std::swap(t[1], t[2]);
  EXPECT_DOUBLE_EQ(SignedVolume(m), -v);
  EXPECT_THROW_MESSAGE(SolidCentroid(m), "enclosed volume must be > 0");
}

TEST(AnalyzeTopologyTest, TessellatedShapesAreClosedSpheres) {
  for (const Shape& s :
       {Shape(Sphere(0.05)), Shape(Cylinder(0.04, 0.1)),
        Shape(Cone(0.03, 0.08)), Shape(Box(0.02, 0.03, 0.05))}) {
    const MeshTopology t = AnalyzeTopology(Tessellate(s, 16));
    EXPECT_TRUE(t.closed()) << ToString(s) << ": " << t.ToString();
    EXPECT_EQ(t.euler_characteristic(), 2) << ToString(s);
  }
}

TEST(AnalyzeTopologyTest, EachDefectIsCounted) {
  const TriangleMesh closed = Tessellate(Cylinder(0.04, 0.1), 16);
  {
    TriangleMesh m = closed;
    m.triangles.pop_back();
    const MeshTopology t = AnalyzeTopology(m);
    EXPECT_EQ(t.boundary_edges, 3) << t.ToString();
    EXPECT_FALSE(t.closed());
  }
  {
    TriangleMesh m = closed;
    std::swap(m.triangles[4][1], m.triangles[4][2]);
    const MeshTopology t = AnalyzeTopology(m);
    EXPECT_EQ(t.misoriented_edges, 3) << t.ToString();
    EXPECT_EQ(t.boundary_edges, 0);
    EXPECT_FALSE(t.closed());
  }
  {
    TriangleMesh m = closed;
    m.triangles.push_back(m.triangles[7]);
    const MeshTopology t = AnalyzeTopology(m);
    EXPECT_EQ(t.non_manifold_edges, 3) << t.ToString();
    EXPECT_FALSE(t.closed());
  }
  {
    // Two triangles that fill a sliver of zero area: still closed edges, but
    // degenerate.
    TriangleMesh m;
    m.vertices = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
    m.triangles = {{0, 1, 2}, {0, 2, 1}};
    const MeshTopology t = AnalyzeTopology(m);
    EXPECT_EQ(t.degenerate_triangles, 2) << t.ToString();
    EXPECT_EQ(t.boundary_edges + t.misoriented_edges + t.non_manifold_edges, 0);
    EXPECT_FALSE(t.closed());
  }
}

}  // namespace
}  // namespace model
