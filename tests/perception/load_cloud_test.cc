#include "perception/load_cloud.h"

#include <gtest/gtest.h>
#include <pcl/PCLPointCloud2.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "tests/common/test_util.h"

namespace perception {
namespace {

constexpr double kFloatTol = 1e-6;  // metres; ascii PCD keeps 8 significant digits of a float

std::string TempPath(const std::string& name) { return ::testing::TempDir() + "/" + name; }

// A 20 x 15 organized patch of a tilted tabletop 0.8 m in front of the sensor, 5 mm spacing with
// 0.5 mm noise: diagonal ~0.13, spacing ~0.005 in metres (~130 and ~5 in millimetres).
pcl::PointCloud<pcl::PointXYZ> Patch(double scale = 1.0) {
  std::mt19937 rng(7);
  std::normal_distribution<float> noise(0.f, 0.0005f);
  pcl::PointCloud<pcl::PointXYZ> c(20, 15);
  for (int v = 0; v < 15; ++v) {
    for (int u = 0; u < 20; ++u) {
      const float x = -0.05f + 0.005f * u + noise(rng);
      const float y = -0.035f + 0.005f * v + noise(rng);
      const float z = 0.8f + 0.3f * y + noise(rng);
      c.at(u, v) = pcl::PointXYZ(static_cast<float>(x * scale), static_cast<float>(y * scale),
                                 static_cast<float>(z * scale));
    }
  }
  return c;
}

::testing::AssertionResult SamePoints(const PointCloud& got,
                                      const pcl::PointCloud<pcl::PointXYZ>& want, double tol) {
  if (got.size() != want.size()) {
    return ::testing::AssertionFailure() << got.size() << " points, expected " << want.size();
  }
  for (size_t i = 0; i < got.size(); ++i) {
    const double err = (got.points[i] - want[i].getVector3fMap()).cast<double>().norm();
    if (err > tol) return ::testing::AssertionFailure() << "point " << i << " off by " << err;
  }
  return ::testing::AssertionSuccess();
}

void WriteText(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary);
  f << text;
}

TEST(LoadCloudTest, EveryPcdEncodingLoadsTheSamePoints) {
  const auto patch = Patch();
  const std::string ascii = TempPath("patch_ascii.pcd");
  const std::string binary = TempPath("patch_binary.pcd");
  const std::string compressed = TempPath("patch_compressed.pcd");
  ASSERT_EQ(pcl::io::savePCDFileASCII(ascii, patch), 0);
  ASSERT_EQ(pcl::io::savePCDFileBinary(binary, patch), 0);
  ASSERT_EQ(pcl::io::savePCDFileBinaryCompressed(compressed, patch), 0);
  for (const std::string& path : {ascii, binary, compressed}) {
    SCOPED_TRACE(path);
    const LoadResult r = LoadCloud(path);
    EXPECT_TRUE(SamePoints(r.cloud, patch, kFloatTol));
    EXPECT_EQ(r.units_detected, "m") << r.message;
    EXPECT_EQ(r.points_read, 300u);
    EXPECT_EQ(r.non_finite_dropped, 0u);
    EXPECT_TRUE(r.organized);
    EXPECT_EQ(r.width, 20);
    EXPECT_EQ(r.height, 15);
    EXPECT_FALSE(r.cloud.has_normals());
  }
}

TEST(LoadCloudTest, UnorganizedCloudIsReportedAsSuch) {
  auto patch = Patch();
  patch.width = static_cast<std::uint32_t>(patch.size());
  patch.height = 1;
  const std::string path = TempPath("patch_flat.pcd");
  ASSERT_EQ(pcl::io::savePCDFileBinary(path, patch), 0);
  const LoadResult r = LoadCloud(path);
  EXPECT_FALSE(r.organized);
  EXPECT_EQ(r.width, 300);
  EXPECT_EQ(r.height, 1);
  EXPECT_TRUE(SamePoints(r.cloud, patch, 0.0));  // binary: bit-exact
}

// label (uint32) before x y z and an rgba after them, as in the mOSD files.
pcl::PCLPointCloud2 LabelledCloud(const pcl::PointCloud<pcl::PointXYZ>& xyz) {
  pcl::PCLPointCloud2 c;
  const char* names[] = {"label", "x", "y", "z", "rgba"};
  const std::uint8_t types[] = {pcl::PCLPointField::UINT32, pcl::PCLPointField::FLOAT32,
                                pcl::PCLPointField::FLOAT32, pcl::PCLPointField::FLOAT32,
                                pcl::PCLPointField::UINT32};
  for (int k = 0; k < 5; ++k) {
    pcl::PCLPointField f;
    f.name = names[k];
    f.offset = 4 * k;
    f.datatype = types[k];
    f.count = 1;
    c.fields.push_back(f);
  }
  c.width = xyz.width;
  c.height = xyz.height;
  c.point_step = 20;
  c.row_step = c.point_step * c.width;
  c.is_dense = true;
  c.data.resize(static_cast<size_t>(c.row_step) * c.height);
  for (size_t i = 0; i < xyz.size(); ++i) {
    const std::uint32_t label = 20 + static_cast<std::uint32_t>(i % 7), rgba = 0xff8040ffu;
    std::uint8_t* p = c.data.data() + 20 * i;
    std::memcpy(p, &label, 4);
    std::memcpy(p + 4, xyz[i].data, 12);
    std::memcpy(p + 16, &rgba, 4);
  }
  return c;
}

TEST(LoadCloudTest, LabelFirstAndRgbaFieldsLeaveThePointsAndGiveTheColours) {
  const auto patch = Patch();
  const pcl::PCLPointCloud2 labelled = LabelledCloud(patch);
  pcl::PCDWriter writer;
  const std::string compressed = TempPath("labelled_compressed.pcd");
  const std::string ascii = TempPath("labelled_ascii.pcd");
  ASSERT_EQ(writer.writeBinaryCompressed(compressed, labelled), 0);
  ASSERT_EQ(writer.writeASCII(ascii, labelled), 0);
  for (const std::string& path : {compressed, ascii}) {
    SCOPED_TRACE(path);
    const LoadResult r = LoadCloud(path);
    EXPECT_TRUE(SamePoints(r.cloud, patch, kFloatTol));
    // rgba 0xff8040ff, PCL's packing: blue in the lowest byte, then green, red, alpha.
    ASSERT_EQ(r.colors.size(), r.cloud.size());
    for (const auto& c : r.colors) {
      EXPECT_EQ(c, (std::array<std::uint8_t, 3>{0x80, 0x40, 0xff}));
    }
  }
}

TEST(LoadCloudTest, PlyVertexColoursAreRead) {
  const std::string path = TempPath("coloured.ply");
  WriteText(path,
            "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
            "property float z\nproperty uchar red\nproperty uchar green\nproperty uchar blue\n"
            "end_header\n0 0 1 255 0 0\n0.1 0 1 0 255 0\n0 0.1 1 10 20 30\n");
  const LoadResult r = LoadCloud(path);
  ASSERT_EQ(r.cloud.size(), 3u);
  ASSERT_EQ(r.colors.size(), 3u);
  EXPECT_EQ(r.colors[0], (std::array<std::uint8_t, 3>{255, 0, 0}));
  EXPECT_EQ(r.colors[1], (std::array<std::uint8_t, 3>{0, 255, 0}));
  EXPECT_EQ(r.colors[2], (std::array<std::uint8_t, 3>{10, 20, 30}));
}

TEST(LoadCloudTest, DoubleCoordinatesAreRead) {
  const auto patch = Patch();
  std::string text =
      "VERSION .7\nFIELDS x y z\nSIZE 8 8 8\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 300\nHEIGHT 1\n"
      "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 300\nDATA ascii\n";
  char line[128];
  for (const auto& p : patch) {
    std::snprintf(line, sizeof(line), "%.9g %.9g %.9g\n", p.x, p.y, p.z);
    text += line;
  }
  const std::string path = TempPath("double.pcd");
  WriteText(path, text);
  EXPECT_TRUE(SamePoints(LoadCloud(path).cloud, patch, kFloatTol));
}

TEST(LoadCloudTest, NonFinitePointsAreDroppedAndCounted) {
  auto patch = Patch();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  patch[3].x = nan;
  patch[10].y = inf;
  patch[11].z = -inf;
  patch[299] = pcl::PointXYZ(nan, nan, nan);
  pcl::PointCloud<pcl::PointXYZ> finite;
  for (size_t i = 0; i < patch.size(); ++i) {
    if (i != 3 && i != 10 && i != 11 && i != 299) finite.push_back(patch[i]);
  }
  const std::string binary = TempPath("holes_binary.pcd");
  const std::string ascii = TempPath("holes_ascii.pcd");
  ASSERT_EQ(pcl::io::savePCDFileBinary(binary, patch), 0);
  ASSERT_EQ(pcl::io::savePCDFileASCII(ascii, patch), 0);
  for (const std::string& path : {binary, ascii}) {
    SCOPED_TRACE(path);
    const LoadResult r = LoadCloud(path);
    EXPECT_EQ(r.points_read, 300u);
    EXPECT_EQ(r.non_finite_dropped, 4u);
    EXPECT_TRUE(SamePoints(r.cloud, finite, kFloatTol));
    EXPECT_TRUE(r.colors.empty());  // no colour field
  }
}

TEST(LoadCloudTest, PointsBeyondTheCoordinateLimitAreDroppedAndCounted) {
  // Points at +-3e38 span more than a float holds: FLANN's k-d tree (units detection, and every
  // later neighbour search) aborted on an assertion.
  const auto patch = Patch();
  pcl::PointCloud<pcl::PointXYZ> cloud, kept;
  for (size_t i = 0; i < 20; ++i) cloud.push_back(patch[i]);
  for (const float x : {3e38f, -3e38f}) {
    for (int i = 0; i < 20; ++i) cloud.push_back(pcl::PointXYZ(x, 0.f, 0.8f));
  }
  cloud[5].z = 2e9f;
  for (size_t i = 0; i < 20; ++i) {
    if (i != 5) kept.push_back(patch[i]);
  }
  const std::string path = TempPath("far.pcd");
  ASSERT_EQ(pcl::io::savePCDFileBinary(path, cloud), 0);
  const LoadResult r = LoadCloud(path);
  EXPECT_EQ(r.points_read, 60u);
  EXPECT_EQ(r.non_finite_dropped, 0u);
  EXPECT_EQ(r.far_dropped, 41u);
  EXPECT_TRUE(SamePoints(r.cloud, kept, kFloatTol));
  EXPECT_NE(r.message.find("0 non-finite dropped, 41 beyond 1e9 dropped, 19 kept"),
            std::string::npos)
      << r.message;
  // A coordinate at the limit is kept (1e9 is a float exactly).
  cloud.resize(20);
  cloud[5].z = 1e9f;
  ASSERT_EQ(pcl::io::savePCDFileBinary(path, cloud), 0);
  EXPECT_EQ(LoadCloud(path).far_dropped, 0u);
}

TEST(LoadCloudTest, MillimetreCloudIsDetectedAndConverted) {
  const auto metres = Patch();
  const std::string path = TempPath("patch_mm.pcd");
  ASSERT_EQ(pcl::io::savePCDFileBinary(path, Patch(1000.0)), 0);
  const LoadResult r = LoadCloud(path);
  EXPECT_EQ(r.units_detected, "mm") << r.message;
  EXPECT_TRUE(SamePoints(r.cloud, metres, kFloatTol));

  LoadOptions mm;
  mm.units = "mm";
  EXPECT_TRUE(SamePoints(LoadCloud(path, mm).cloud, metres, kFloatTol));
}

TEST(LoadCloudTest, ExplicitMetresKeepsAMillimetreLookingCloud) {
  const auto big = Patch(1000.0);
  const std::string path = TempPath("patch_mm_as_m.pcd");
  ASSERT_EQ(pcl::io::savePCDFileBinary(path, big), 0);
  LoadOptions m;
  m.units = "m";
  const LoadResult r = LoadCloud(path, m);
  EXPECT_EQ(r.units_detected, "m");
  EXPECT_TRUE(SamePoints(r.cloud, big, 0.0));
}

TEST(LoadCloudTest, DetectUnitsFollowsTheDocumentedThresholds) {
  // A line of points: diagonal and spacing are known exactly.
  auto line = [](int n, double step) {
    PointCloud c;
    for (int i = 0; i < n; ++i) c.points.emplace_back(static_cast<float>(i * step), 0.f, 1.f);
    return c;
  };
  double diag = 0, spacing = 0;
  EXPECT_EQ(DetectUnits(line(100, 1.0), &diag, &spacing), "mm");  // 99 long, spacing 1
  EXPECT_NEAR(diag, 99.0, 1e-4);
  EXPECT_NEAR(spacing, 1.0, 1e-5);
  EXPECT_EQ(DetectUnits(line(100, 0.001)), "m");     // 0.099 m long, 1 mm spacing
  EXPECT_EQ(DetectUnits(line(100, 0.1)), "m");       // 9.9 long: metres even with coarse spacing
  EXPECT_EQ(DetectUnits(line(100000, 0.001)), "m");  // 100 long but 0.001 spacing: metres
  EXPECT_EQ(DetectUnits(PointCloud{}), "m");
}

TEST(LoadCloudTest, ViewpointRotationIsNotApplied) {
  auto patch = Patch();
  patch.sensor_origin_ = Eigen::Vector4f(0.1f, 0.2f, 0.3f, 0.f);
  patch.sensor_orientation_ = Eigen::Quaternionf(0.f, 1.f, 0.f, 0.f);  // 180 deg about x
  const std::string path = TempPath("viewpoint.pcd");
  ASSERT_EQ(pcl::io::savePCDFileBinary(path, patch), 0);
  {
    std::ifstream f(path);
    std::string header((std::istreambuf_iterator<char>(f)), {});
    ASSERT_NE(header.find("VIEWPOINT 0.1 0.2 0.3 0 1 0 0"), std::string::npos);
  }
  EXPECT_TRUE(SamePoints(LoadCloud(path).cloud, patch, 0.0));
}

TEST(LoadCloudTest, PlyPointsAndMeshVerticesLoad) {
  const std::string points = TempPath("points.ply");
  WriteText(points,
            "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
            "property float z\nend_header\n0.1 0.2 0.3\n-0.1 0 0.5\n0 0.05 0.7\n");
  const std::string mesh = TempPath("mesh.ply");
  WriteText(mesh,
            "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
            "property float z\nelement face 2\nproperty list uchar int vertex_indices\n"
            "end_header\n0 0 0\n0.1 0 0\n0 0.1 0\n0 0 0.1\n3 0 1 2\n3 0 2 3\n");
  const LoadResult p = LoadCloud(points);
  ASSERT_EQ(p.cloud.size(), 3u);
  EXPECT_TRUE(testing_util::CompareMatrices(p.cloud.points[1].cast<double>(),
                                            Eigen::Vector3d(-0.1, 0, 0.5), kFloatTol));
  const LoadResult m = LoadCloud(mesh);
  ASSERT_EQ(m.cloud.size(), 4u);
  EXPECT_TRUE(testing_util::CompareMatrices(m.cloud.points[3].cast<double>(),
                                            Eigen::Vector3d(0, 0, 0.1), kFloatTol));
  EXPECT_FALSE(m.organized);
}

TEST(LoadCloudTest, BadFilesThrowNamingTheFile) {
  const auto patch = Patch();
  // Binary and compressed bodies cut short.
  for (const std::string name : {"cut_binary.pcd", "cut_compressed.pcd"}) {
    const std::string path = TempPath(name);
    if (name == "cut_binary.pcd") {
      ASSERT_EQ(pcl::io::savePCDFileBinary(path, patch), 0);
    } else {
      ASSERT_EQ(pcl::io::savePCDFileBinaryCompressed(path, patch), 0);
    }
    std::filesystem::resize_file(path, std::filesystem::file_size(path) - 100);
    EXPECT_THROW_MESSAGE(LoadCloud(path), name);
  }
  // Ascii body with lines missing.
  const std::string cut_ascii = TempPath("cut_ascii.pcd");
  WriteText(cut_ascii,
            "VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 5\nHEIGHT 1\n"
            "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 5\nDATA ascii\n0 0 1\n0.1 0 1\n");
  EXPECT_THROW_MESSAGE(LoadCloud(cut_ascii), "cut_ascii.pcd: .*truncated");
  // Garbled header: SIZE and TYPE disagree with FIELDS.
  const std::string garbled = TempPath("garbled.pcd");
  WriteText(garbled,
            "VERSION .7\nFIELDS x y z\nSIZE 4 4\nTYPE F\nCOUNT 1 1 1\nWIDTH 2\nHEIGHT 1\n"
            "POINTS 2\nDATA ascii\n0 0 1\n0 0 2\n");
  EXPECT_THROW_MESSAGE(LoadCloud(garbled), "garbled.pcd: .*header");
  const std::string noise = TempPath("noise.pcd");
  WriteText(noise, "this is not a point cloud\n\x01\x02\x03");
  EXPECT_THROW_MESSAGE(LoadCloud(noise), "noise.pcd: not a PCD file");
  const std::string no_points = TempPath("no_points.pcd");
  WriteText(no_points,
            "VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 0\nHEIGHT 1\n"
            "POINTS 0\nDATA ascii\n");
  EXPECT_THROW_MESSAGE(LoadCloud(no_points), "no_points.pcd: .*no points");
  const std::string no_xyz = TempPath("no_xyz.pcd");
  WriteText(no_xyz,
            "VERSION .7\nFIELDS a b c\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 1\nHEIGHT 1\n"
            "POINTS 1\nDATA ascii\n0 0 1\n");
  EXPECT_THROW_MESSAGE(LoadCloud(no_xyz), "no_xyz.pcd: no 'x' field");

  const std::string empty = TempPath("empty.pcd");
  WriteText(empty, "");
  EXPECT_THROW_MESSAGE(LoadCloud(empty), "empty.pcd: empty file");
  EXPECT_THROW_MESSAGE(LoadCloud(TempPath("missing.pcd")), "missing.pcd: no such file");

  pcl::PointCloud<pcl::PointXYZ> nans(4, 1);
  for (auto& p : nans) p.x = p.y = p.z = std::numeric_limits<float>::quiet_NaN();
  nans.is_dense = false;
  const std::string all_nan = TempPath("all_nan.pcd");
  ASSERT_EQ(pcl::io::savePCDFileBinary(all_nan, nans), 0);
  EXPECT_THROW_MESSAGE(LoadCloud(all_nan), "all_nan.pcd: no finite points");

  const std::string cut_ply = TempPath("cut.ply");
  WriteText(cut_ply,
            "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
            "property float z\nend_header\n0.1 0.2 0.3\n");
  EXPECT_THROW_MESSAGE(LoadCloud(cut_ply), "cut.ply: ");
  const std::string txt = TempPath("cloud.xyz");
  WriteText(txt, "0 0 1\n");
  EXPECT_THROW_MESSAGE(LoadCloud(txt), "cloud.xyz: unknown cloud format");
}

// A few hundred bytes that declare billions of points are refused before anything is allocated:
// more than the file could hold, or more than kMaxCloudBytes of point data.
TEST(LoadCloudTest, HeadersThatAskForMoreThanTheFileHoldsAreRefused) {
  const std::string header =
      "VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nHEIGHT 1\n"
      "VIEWPOINT 0 0 0 1 0 0 0\n";
  for (const char* data : {"binary", "binary_compressed", "ascii"}) {
    SCOPED_TRACE(data);
    const std::string path = TempPath(std::string("huge_") + data + ".pcd");
    WriteText(path, header + "WIDTH 4000000000\nPOINTS 4000000000\nDATA " + data + "\n" +
                        std::string(64, '\0'));
    EXPECT_THROW_MESSAGE(LoadCloud(path), "huge_.*declares 4000000000 points");
  }
  const std::string big = TempPath("big_binary.pcd");
  WriteText(big, header + "WIDTH 1000000\nPOINTS 1000000\nDATA binary\n" + std::string(120, 'a'));
  EXPECT_THROW_MESSAGE(LoadCloud(big), "big_binary.pcd: .*more than its [0-9]+ bytes can hold");
  // A count past the file's bytes is refused in the header; one within them whose vertices
  // cannot fit (at least 6 bytes each) by the size check.
  const std::string ply = TempPath("huge.ply");
  const std::string ply_tail =
      "\nproperty float x\nproperty float y\nproperty float z\nend_header\n" +
      std::string(36, '\0');
  WriteText(ply, "ply\nformat binary_little_endian 1.0\nelement vertex 2000000000" + ply_tail);
  EXPECT_THROW_MESSAGE(LoadCloud(ply), "huge.ply: .*COUNT 2000000000 is more than the file's");
  WriteText(ply, "ply\nformat binary_little_endian 1.0\nelement vertex 100" + ply_tail);
  EXPECT_THROW_MESSAGE(LoadCloud(ply), "huge.ply: .*declares");
}

TEST(LoadCloudTest, InvalidUnitsOptionIsRejected) {
  LoadOptions o;
  o.units = "cm";
  std::string error;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("'cm'"), std::string::npos) << error;
  EXPECT_THROW(LoadCloud(TempPath("whatever.pcd"), o), std::invalid_argument);
}

// The recorded clouds in ../shared/data/clouds (testing_util::SharedCloudPath); every one is in
// metres (PROVENANCE.md).

struct RecordedCloud {
  const char* file;
  size_t points_read;
  size_t finite;
  bool organized;
};

TEST(LoadCloudRecordedTest, SharedCloudsLoadInMetresWithTheirKnownSizes) {
  SKIP_IF_SHARED_ABSENT(testing_util::SharedCloudPath(""));
  // Counts from PROVENANCE.md; all files are metres (mug: stereo camera, 0.76 m away;
  // mOSD: Kinect tabletop; krylon: 1.6 mm spaced object cloud; YCB box mesh: 45x96x177 mm).
  const RecordedCloud table[] = {
      {"pcl_table_scene_mug_stereo_textured.pcd", 307200, 209280, true},
      {"mosd_learn33_cylinders.pcd", 307200, 179131, true},
      {"mosd_learn10_boxes.pcd", 307200, 208763, true},
      {"gpd_krylon_spray_can.pcd", 4467, 4467, false},
      {"ycb_004_sugar_box_mesh.ply", 8194, 8194, false},
  };
  for (const auto& c : table) {
    SCOPED_TRACE(c.file);
    const LoadResult r = LoadCloud(testing_util::SharedCloudPath(c.file));
    EXPECT_EQ(r.units_detected, "m") << r.message;
    EXPECT_EQ(r.points_read, c.points_read);
    EXPECT_EQ(r.cloud.size(), c.finite);
    EXPECT_EQ(r.non_finite_dropped, c.points_read - c.finite);
    EXPECT_EQ(r.organized, c.organized);
    Eigen::AlignedBox3f box;
    for (const auto& p : r.cloud.points) box.extend(p);
    EXPECT_LT(box.diagonal().norm(), 5.f);  // tabletop scenes and objects: metres, not mm
  }
}

TEST(LoadCloudRecordedTest, SugarBoxMeshVerticesSpanTheMeasuredBox) {
  const std::string path = testing_util::SharedCloudPath("ycb_004_sugar_box_mesh.ply");
  SKIP_IF_SHARED_ABSENT(path);
  const LoadResult r = LoadCloud(path);
  Eigen::AlignedBox3f box;
  for (const auto& p : r.cloud.points) box.extend(p);
  constexpr float kExtentTol = 0.005f;  // 5 mm: the scan's rough base and top
  EXPECT_NEAR(box.min().z(), 0.f, kExtentTol);
  EXPECT_NEAR(box.max().z(), 0.177f, kExtentTol);  // measured long axis (PROVENANCE.md)
}

TEST(LoadCloudRecordedTest, MugScenePutsTheMugWhereProvenanceSays) {
  const std::string path = testing_util::SharedCloudPath("pcl_table_scene_mug_stereo_textured.pcd");
  SKIP_IF_SHARED_ABSENT(path);
  const LoadResult r = LoadCloud(path);
  // The points are in the optical frame (+z forward), not rotated by VIEWPOINT's 180 deg about x.
  size_t near_mug = 0;
  for (const auto& p : r.cloud.points) {
    if ((p - Eigen::Vector3f(0.06f, 0.06f, 0.76f)).norm() < 0.05f) ++near_mug;
  }
  EXPECT_GT(near_mug, 1000u);
  for (const auto& p : r.cloud.points) ASSERT_GT(p.z(), 0.f);
}

// Headers PCL would trust into a crash or an assertion are refused first, naming what is wrong.
TEST(LoadCloudTest, HeadersPclWouldMisreadAreRefusedByName) {
  const std::string pcd_head =
      "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 2\nHEIGHT 1\nPOINTS 2\n";
  const std::string ascii_points = "0 0 1\n0.1 0 1\n";
  struct Case {
    const char* name;
    std::string text;
    const char* message;
  };
  const Case cases[] = {
      {"no_size.pcd",
       "FIELDS x y z\nTYPE F F F\nWIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA ascii\n" + ascii_points,
       "SIZE has 0 entries for 3 FIELDS"},
      {"size_3.pcd",
       "FIELDS x y z\nSIZE 4 3 4\nTYPE F F F\nWIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA ascii\n" +
           ascii_points,
       "SIZE of field 'y' must be 1, 2, 4 or 8; got 3"},
      {"later_size.pcd", pcd_head + "SIZE 4 0 4\nDATA ascii\n" + ascii_points,
       "SIZE of field 'y' must be 1, 2, 4 or 8; got 0"},
      // PCL sizes the point with the SIZE line in force at POINTS and allocates there; a later
      // SIZE line does not undo it (this header asked for 25.8 GB).
      {"size_before_points.pcd",
       "FIELDS x y z\nSIZE 8888888888888888887 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 12\n"
       "HEIGHT 1\nPOINTS 12\nSIZE 4 4 4\nDATA ascii\n",
       "SIZE of field 'x' must be 1, 2, 4 or 8; got 8888888888888888887"},
      {"count_0.pcd", pcd_head + "COUNT 1 1 0\nDATA ascii\n" + ascii_points,
       "COUNT of field 'z' must be >= 1"},
      {"count_huge.pcd", pcd_head + "COUNT 1 166666666666666 1\nDATA ascii\n" + ascii_points,
       "COUNT must be at most 1048576; got 166666666666666"},
      {"bad_width.pcd", "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH two\nDATA ascii\n",
       "PCD header WIDTH: 'two' is not a whole number"},
      {"compressed_1gb.pcd",
       pcd_head + "DATA binary_compressed\n" + std::string("\x04\0\0\0\0\0\0\x40", 8) + "abcd",
       "the body declares 1073741824 bytes uncompressed, but the header's 2 points take 24"},
      // PCL reads VIEWPOINT with a stream: after a value that is not a number it leaves the
      // rest of the pose unset (uninitialised memory for the sensor's origin).
      {"viewpoint_words.pcd", pcd_head + "VIEWPOINT a b c d e f g\nDATA ascii\n" + ascii_points,
       "PCD header VIEWPOINT: 'a' is not a finite number"},
      {"viewpoint_six.pcd", pcd_head + "VIEWPOINT 0 0 0 1 0 0\nDATA ascii\n" + ascii_points,
       "PCD header VIEWPOINT: expected 7 numbers \\(tx ty tz qw qx qy qz\\); got 6"},
      {"viewpoint_nan.pcd", pcd_head + "VIEWPOINTS 0 nan 0 1 0 0 0\nDATA ascii\n" + ascii_points,
       "PCD header VIEWPOINTS: 'nan' is not a finite number"},
      {"no_red.ply",
       "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
       "property float z\nproperty uchar blue\nend_header\n0 0 1 7\n",
       "vertex property 'blue' comes without a uchar 'red' before it"},
      // A float red is a field of its own: the uchar blue would overwrite x.
      {"float_red.ply",
       "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
       "property float z\nproperty float red\nproperty uchar green\nproperty uchar blue\n"
       "end_header\n0 0 1 7 8 9\n",
       "vertex property 'green' comes without a uchar 'red' before it"},
      {"between.ply",
       "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
       "property float z\nproperty uchar red\nproperty float w\nproperty uchar blue\n"
       "end_header\n0 0 1 7 8 9\n",
       "vertex property 'w' comes between 'red' and its blue"},
      {"red_only.ply",
       "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
       "property float z\nproperty uchar red\nend_header\n0 0 1 7\n",
       "vertex property 'red' has no blue after it"},
      {"two_alphas.ply",
       "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
       "property float z\nproperty uchar red\nproperty uchar green\nproperty uchar blue\n"
       "property uchar alpha\nproperty uchar diffuse_red\nproperty uchar diffuse_blue\n"
       "property uchar alpha\nproperty uchar alpha\nend_header\n0 0 1 1 2 3 4 5 6 7 8\n",
       "vertex property 'alpha' comes without a uchar red, green, blue before it"},
      // PCL sizes a vertex list by the first vertex and writes the second's longer list past
      // the end (an assertion in PCL).
      {"vertex_list.ply",
       "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
       "property float z\nproperty list uchar int q\nend_header\n0 0 1 0\n0 0 2 3 1 2 3\n",
       "vertex property 'q' is a list"},
      {"blank_obj_info.ply",
       "ply\nformat ascii 1.0\n obj_info is_mesh 0\nelement vertex 1\nproperty float x\n"
       "property float y\nproperty float z\nend_header\n0 0 1\n",
       "header line 3 ' obj_info is_mesh 0': not a PLY header line"},
      {"shape.ply",
       "ply\nformat ascii 1.0\nobj_info num_cols 1\nobj_info num_rows 1\nelement vertex 2\n"
       "property float x\nproperty float y\nproperty float z\nend_header\n0 0 1\n0 0 2\n",
       "num_cols x num_rows = 1, but the header declares 2 vertices"},
      // After 'element vertex', PCL still takes obj_info as the shape: 2 x 0, no room for points.
      {"late_rows.ply",
       "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
       "property float z\nobj_info num_rows 0\nend_header\n0 0 1\n0 0 2\n",
       "num_cols x num_rows = 0, but the header declares 2 vertices"},
      // PCL walks each of the 88,888,888,888 faces (no properties: nothing to read) for hours.
      {"endless_element.ply",
       "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
       "property float z\nelement face 88888888888\nend_header\n0 0 1\n",
       "header line 7 'element face 88888888888': COUNT 88888888888 is more than the file's 131 "
       "bytes can hold"},
      {"two_vertex_elements.ply",
       "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nelement vertex 2\n"
       "property float x\nproperty float y\nproperty float z\nend_header\n0\n0 0 1\n0 0 2\n",
       "header line 5 'element vertex 2': a second 'element vertex'"},
  };
  for (const Case& c : cases) {
    const std::string path = TempPath(c.name);
    WriteText(path, c.text);
    EXPECT_THROW_MESSAGE(LoadCloud(path), std::string(c.name) + ": .*" + c.message);
  }
  // The well-formed versions of the same files load.
  const std::string good = TempPath("good.pcd");
  WriteText(good, pcd_head + "COUNT 1 1 1\nVIEWPOINT 0.5 -1e-1 +2 1 0 0 0\nDATA ascii\n" +
                      ascii_points);
  const LoadResult loaded = LoadCloud(good);
  EXPECT_EQ(loaded.cloud.size(), 2u);
  ASSERT_TRUE(loaded.sensor_origin.has_value());
  EXPECT_NEAR((*loaded.sensor_origin - Eigen::Vector3d(0.5, -0.1, 2)).norm(), 0, 1e-7);
  const std::string good_ply = TempPath("good.ply");
  WriteText(good_ply,
            "ply\nformat ascii 1.0\nobj_info num_cols 2\nobj_info num_rows 1\nelement vertex 2\n"
            "property float x\nproperty float y\nproperty float z\nproperty uchar red\n"
            "property uchar green\nproperty uchar blue\nproperty uchar alpha\n"
            "property float red_gain\nend_header\n0 0 1 1 2 3 4 0.5\n0 0 2 4 5 6 7 0.5\n");
  const LoadResult good_loaded = LoadCloud(good_ply);
  ASSERT_EQ(good_loaded.cloud.size(), 2u);
  EXPECT_FLOAT_EQ(good_loaded.cloud.points[1].z(), 2.0f);
  ASSERT_EQ(good_loaded.colors.size(), 2u);
  EXPECT_EQ(good_loaded.colors[1], (std::array<std::uint8_t, 3>{4, 5, 6}));
}

}  // namespace
}  // namespace perception
