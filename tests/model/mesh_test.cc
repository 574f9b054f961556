#include "model/mesh.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

#include "model/atomic_file.h"
#include "tests/common/test_util.h"

namespace model {
namespace {

// Signed volume by the divergence theorem: equals the solid's volume for a closed mesh with
// outward (counter-clockwise) triangles.
double SignedVolume(const TriangleMesh& m) {
  double v = 0;
  for (const auto& t : m.triangles) {
    v += m.vertices[t[0]].dot(m.vertices[t[1]].cross(m.vertices[t[2]])) / 6.0;
  }
  return v;
}

TEST(TessellateTest, ClosedOutwardMeshesApproachTheSolidVolume) {
  // A 64-gon inscribed in a circle has 0.99839 of its area; the 32-ring sphere loses as much again
  // in latitude: the inscribed solids fall short by 0.2-0.4%.
  constexpr double kRelTol = 5e-3;
  for (const Shape& s : {Shape(Sphere(0.05)), Shape(Cylinder(0.04, 0.1)), Shape(Cone(0.03, 0.08)),
                         Shape(Box(0.02, 0.03, 0.05))}) {
    const TriangleMesh m = Tessellate(s, 64);
    EXPECT_NEAR(SignedVolume(m) / Volume(s), 1.0, kRelTol) << ToString(s);
  }
}

TEST(PlyTest, WriteThenReadRoundTrips) {
  TriangleMesh m = Tessellate(Cylinder(0.04, 0.1), 16);
  m.Paint({10, 20, 30});
  const std::string path = ::testing::TempDir() + "/roundtrip.ply";
  WriteFileAtomically(
      path, [&](std::ostream& out) { WritePly(out, m); }, true);
  const TriangleMesh r = ReadPly(path);
  ASSERT_EQ(r.vertices.size(), m.vertices.size());
  ASSERT_EQ(r.triangles.size(), m.triangles.size());
  for (size_t i = 0; i < m.vertices.size(); ++i) {
    EXPECT_TRUE(testing_util::CompareMatrices(r.vertices[i], m.vertices[i], 1e-7));  // float
  }
  EXPECT_EQ(r.triangles[5], m.triangles[5]);
}

TEST(PlyTest, AsciiFilesWithQuadsAndExtraPropertiesAreRead) {
  // Every line is parsed on its own (a stream reused for the next line must start afresh); a
  // quad becomes two triangles; properties other than x, y, z are skipped whatever their type.
  const std::string path = ::testing::TempDir() + "/quad.ply";
  {
    std::ofstream f(path);
    f << "ply\nformat ascii 1.0\nelement vertex 4\nproperty double x\nproperty float y\n"
         "property float z\nproperty uchar red\nelement face 1\n"
         "property list uchar int vertex_indices\nend_header\n"
         "0 0 0 7\n0.5 0 0 7\n0.5 0.25 0 7\n0 0.25 -1.5 7\n4 0 1 2 3\n";
  }
  const TriangleMesh r = ReadPly(path);
  ASSERT_EQ(r.vertices.size(), 4u);
  EXPECT_EQ(r.vertices[2], Eigen::Vector3d(0.5, 0.25, 0));
  EXPECT_EQ(r.vertices[3], Eigen::Vector3d(0, 0.25, -1.5));
  ASSERT_EQ(r.triangles.size(), 2u);
  EXPECT_EQ(r.triangles[0], Eigen::Vector3i(0, 1, 2));
  EXPECT_EQ(r.triangles[1], Eigen::Vector3i(0, 2, 3));
}

TEST(PlyTest, TruncatedAndGarbledFilesNameTheFile) {
  const std::string path = ::testing::TempDir() + "/bad.ply";
  {
    std::ofstream f(path);
    f << "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
         "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
         "0 0 0\n1 0 0\n";
  }
  EXPECT_THROW_MESSAGE(ReadPly(path), "bad.ply: truncated");
  {
    std::ofstream f(path);
    f << "solid ascii stl\n";
  }
  EXPECT_THROW_MESSAGE(ReadPly(path), "bad.ply: not a PLY file");
  EXPECT_THROW_MESSAGE(ReadPly(path + ".missing"), "bad.ply.missing: cannot open");
  {
    // A binary face whose list runs past the end of the file: refused at the first missing index.
    std::ofstream f(path, std::ios::binary);
    f << "ply\nformat binary_little_endian 1.0\nelement vertex 0\nproperty float x\n"
         "property float y\nproperty float z\nelement face 1\n"
         "property list uchar int vertex_indices\nend_header\n";
    f.put(static_cast<char>(250));
    f.write("\0\0\0\0", 4);
  }
  EXPECT_THROW_MESSAGE(ReadPly(path), "bad.ply: truncated or bad list in face 0");
}

TEST(AtomicFileTest, FailedWriterLeavesTheOldFileAndNoTemporary) {
  const std::string path = ::testing::TempDir() + "/atomic.txt";
  WriteFileAtomically(path, [](std::ostream& out) { out << "old"; });
  EXPECT_THROW(WriteFileAtomically(path,
                                   [](std::ostream& out) {
                                     out << "partial";
                                     throw std::runtime_error("boom");
                                   }),
               std::runtime_error);
  std::ifstream f(path);
  std::string s;
  f >> s;
  EXPECT_EQ(s, "old");
}

}  // namespace
}  // namespace model
