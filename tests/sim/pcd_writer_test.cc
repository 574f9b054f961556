// The PCD the generator writes reads back through perception::LoadCloud, point for point.

#include "sim/pcd_writer.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <sstream>

#include "perception/load_cloud.h"
#include "sim/scene_generator.h"
#include "tests/common/test_util.h"

namespace sim {
namespace {

namespace fs = std::filesystem;

fs::path TempPath(const std::string& name) {
  return fs::temp_directory_path() / ("primgrasp_sim_" + std::to_string(::getpid()) + "_" + name);
}

TEST(WritePcdTest, OrganizedCloudLoadsBackPointForPoint) {
  const GeneratedScene g = GenerateScene(GeneratorOptions(), 4);
  const fs::path path = TempPath("cloud.pcd");
  WritePcd(g.cloud, path.string());
  const perception::LoadResult r = perception::LoadCloud(path.string());
  fs::remove(path);
  EXPECT_TRUE(r.organized);
  EXPECT_EQ(r.width, 640);
  EXPECT_EQ(r.height, 480);
  EXPECT_EQ(r.points_read, 640u * 480u);
  EXPECT_EQ(r.units_detected, "m");
  const int valid = g.cloud.CountValid();
  EXPECT_EQ(r.non_finite_dropped, g.cloud.points.size() - valid);
  ASSERT_EQ(r.cloud.size(), static_cast<size_t>(valid));
  size_t k = 0;
  for (const auto& p : g.cloud.points) {
    if (!p.allFinite()) continue;
    ASSERT_EQ(r.cloud.points[k], p) << "point " << k;  // bit for bit: float in, float out
    ++k;
  }
}

TEST(WritePcdTest, HeaderIsPcdV07Binary) {
  OrganizedCloud c;
  c.width = 2;
  c.height = 1;
  c.points = {Eigen::Vector3f(1, 2, 3), Eigen::Vector3f::Constant(std::nanf(""))};
  std::ostringstream out;
  WritePcd(out, c);
  const std::string s = out.str();
  EXPECT_NE(s.find("VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 2\n"
                   "HEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 2\nDATA binary\n"),
            std::string::npos);
  const size_t data = s.find("DATA binary\n") + 12;
  EXPECT_EQ(s.size() - data, 24u);
  EXPECT_EQ(s.substr(data, 4), std::string("\x00\x00\x80\x3f", 4));  // 1.0f little-endian
}

TEST(WritePcdTest, BadCloudOrPathWritesNothing) {
  OrganizedCloud c;
  c.width = 3;
  c.height = 2;
  c.points.resize(5);
  const fs::path path = TempPath("bad.pcd");
  EXPECT_THROW_MESSAGE(WritePcd(c, path.string()), "5 points for width 3 x height 2");
  EXPECT_FALSE(fs::exists(path));
  c.points.resize(6, Eigen::Vector3f::Zero());
  EXPECT_THROW(WritePcd(c, "/nonexistent_folder_xyz/cloud.pcd"), std::runtime_error);
}

}  // namespace
}  // namespace sim
