// Hostile input: small files that ask for gigabytes or hours are refused with a message naming the
// file and the limit (model/input_limits.h, docs/limits.md), well-formed files at the limit load.
#include "model/input_limits.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "arm/arm_model.h"
#include "hand/hand_model.h"
#include "model/mesh.h"
#include "model/scene.h"
#include "pipeline/batch_manifest.h"
#include "pipeline/batch_summary.h"
#include "pipeline/contacts_file.h"
#include "pipeline/grasps_file.h"
#include "pipeline/json_read.h"
#include "tests/common/test_util.h"

namespace {

namespace fs = std::filesystem;

class InputLimitsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("primgrasp_limits_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Write(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    fs::create_directories(p.parent_path());
    std::ofstream(p, std::ios::binary) << text;
    return p.string();
  }
  fs::path dir_;
};

// Ten anchors, each a list of ten aliases of the one before: 10^7 nodes in 400 bytes.
std::string AliasBomb() {
  std::string y = "l0: &l0 [x, x, x, x, x, x, x, x, x, x]\n";
  for (int i = 1; i < 8; ++i) {
    const std::string a = "*l" + std::to_string(i - 1);
    y += "l" + std::to_string(i) + ": &l" + std::to_string(i) + " [" + a;
    for (int k = 1; k < 10; ++k) y += ", " + a;
    y += "]\n";
  }
  return y;
}

TEST_F(InputLimitsTest, YamlAliasBombIsRefusedBySceneHandAndArm) {
  constexpr const char* kRefused = "more than 1048576 YAML nodes";
  EXPECT_THROW_MESSAGE(model::LoadScene(Write("bomb.yaml", AliasBomb())),
                       std::string("bomb\\.yaml: ") + kRefused);
  Write("arm/arm.yaml", AliasBomb());
  EXPECT_THROW_MESSAGE(arm::ArmModel::Load((dir_ / "arm").string()),
                       std::string("arm\\.yaml: ") + kRefused);
  const std::string barrett = std::string(PRIMGRASP_DATA_DIR) + "/hands/barrett/";
  fs::create_directories(dir_ / "hand");
  fs::copy_file(barrett + "hand.urdf", dir_ / "hand/hand.urdf");
  Write("hand/grasp.yaml", AliasBomb());
  EXPECT_THROW_MESSAGE(hand::HandModel::Load((dir_ / "hand").string()),
                       std::string("grasp\\.yaml: ") + kRefused);
}

TEST_F(InputLimitsTest, AliasesWithinTheLimitStillWork) {
  // Two boxes sharing one size through an anchor load as if the size were written twice.
  const std::string y =
      "units: m\nframe: world\nobjects:\n  - name: a\n    primitives:\n"
      "      - {name: p, type: box, position: [0, 0, 0.05], orientation: [0, 0, 0, 1],"
      " size: &s [0.2, 0.1, 0.09]}\n"
      "  - name: b\n    primitives:\n"
      "      - {name: p, type: box, position: [0.5, 0, 0.05], orientation: [0, 0, 0, 1],"
      " size: *s}\n";
  const model::Scene scene = model::LoadScene(Write("shared.yaml", y));
  ASSERT_EQ(scene.objects.size(), 2u);
  const auto& box = std::get<model::Box>(scene.objects[1].primitives.at(0).shape);
  EXPECT_DOUBLE_EQ(box.size().x(), 0.2);
  EXPECT_DOUBLE_EQ(box.size().z(), 0.09);
}

TEST_F(InputLimitsTest, YamlNestedBeyondYamlCppDepthIsAnErrorNotACrash) {
  const std::string deep = std::string(100000, '[') + std::string(100000, ']');
  EXPECT_THROW_MESSAGE(model::LoadScene(Write("deep.yaml", deep)), "deep\\.yaml");
}

TEST_F(InputLimitsTest, JsonNestedDeeperThanTheLimitIsRefused) {
  const auto nested = [](int levels) {
    return std::string(levels, '[') + std::string(levels, ']');
  };
  EXPECT_NO_THROW(pipeline::ReadJsonFile(Write("ok.json", nested(model::kMaxJsonDepth))));
  EXPECT_THROW_MESSAGE(pipeline::ReadJsonFile(Write("deep.json", nested(model::kMaxJsonDepth + 2))),
                       "deep\\.json: nested deeper than 64 levels");
  // A million levels: refused while parsing, no recursion over the document.
  EXPECT_THROW_MESSAGE(pipeline::ReadGraspsFile(Write("grasps.json", nested(1000000))),
                       "grasps\\.json: nested deeper than 64 levels");
  EXPECT_THROW_MESSAGE(pipeline::ReadContactsFile(Write("contacts.json", nested(1000000))),
                       "contacts\\.json: nested deeper");
  const std::string summary = Write("summary.jsonl", nested(1000000) + "\n");
  EXPECT_THROW_MESSAGE(pipeline::ReadBatchSummary(summary, false),
                       "summary\\.jsonl:1: nested deeper");
}

TEST_F(InputLimitsTest, FilesLargerThanTheirLimitAreRefusedBeforeReading) {
  // Sparse files: the size is declared, no disk is used.
  const auto sparse = [&](const std::string& name, std::uintmax_t bytes) {
    const std::string p = Write(name, "");
    fs::resize_file(p, bytes);
    return p;
  };
  const std::uintmax_t text = model::kMaxTextFileBytes + 1;
  EXPECT_THROW_MESSAGE(model::LoadScene(sparse("big.yaml", text)),
                       "big\\.yaml: 16777217 bytes, more than a scene file may have");
  fs::create_directories(dir_ / "arm");
  sparse("arm/arm.yaml", text);
  EXPECT_THROW_MESSAGE(arm::ArmModel::Load((dir_ / "arm").string()),
                       "arm\\.yaml: 16777217 bytes, more than an arm file may have \\(16 MiB\\)");
  sparse("hand/hand.urdf", text);
  Write("hand/grasp.yaml", "");
  EXPECT_THROW_MESSAGE(hand::HandModel::Load((dir_ / "hand").string()),
                       "hand\\.urdf: 16777217 bytes, more than a hand file may have");
  EXPECT_THROW_MESSAGE(
      pipeline::ReadJsonFile(sparse("big.json", model::kMaxJsonFileBytes + 1)),
      "big\\.json: 1073741825 bytes, more than a JSON file may have \\(1024 MiB\\)");
  EXPECT_THROW_MESSAGE(model::ReadPly(sparse("big.ply", model::kMaxMeshFileBytes + 1)),
                       "big\\.ply: 1073741825 bytes, more than a mesh file may have");
}

TEST_F(InputLimitsTest, PlyCountBeyondTheFileIsRefusedNotLooped) {
  // A binary element without properties takes no bytes: a billion of them would loop for minutes.
  const std::string ply =
      "ply\nformat binary_little_endian 1.0\nelement vertex 0\nproperty float x\n"
      "property float y\nproperty float z\nelement pad 1000000000\nend_header\n";
  EXPECT_THROW_MESSAGE(model::ReadPly(Write("pad.ply", ply)),
                       "pad\\.ply: element 'pad' declares 1000000000 entries, more than the "
                       "file's 1[0-9][0-9] bytes can hold");
}

TEST_F(InputLimitsTest, HandWithTooManyLinksOrTooDeepXmlIsRefused) {
  const std::string grasp = std::string(PRIMGRASP_DATA_DIR) + "/hands/barrett/grasp.yaml";
  // A chain of 300 links (the tree walk is recursive).
  std::string urdf = "<robot name=\"chain\">\n<link name=\"l0\"/>\n";
  for (int i = 1; i <= 300; ++i) {
    urdf += "<link name=\"l" + std::to_string(i) + "\"/>\n<joint name=\"j" + std::to_string(i) +
            "\" type=\"fixed\"><parent link=\"l" + std::to_string(i - 1) + "\"/><child link=\"l" +
            std::to_string(i) + "\"/></joint>\n";
  }
  urdf += "</robot>\n";
  Write("chain/hand.urdf", urdf);
  fs::copy_file(grasp, dir_ / "chain/grasp.yaml");
  EXPECT_THROW_MESSAGE(hand::HandModel::Load((dir_ / "chain").string()),
                       "hand\\.urdf: 301 links and 300 joints; a hand may have 256 of each");
  // Half a million nested elements: TinyXML would recurse through them all.
  std::string deep = "<robot name=\"deep\">";
  for (int i = 0; i < 500000; ++i) deep += "<a>";
  Write("deep/hand.urdf", deep);
  fs::copy_file(grasp, dir_ / "deep/grasp.yaml");
  EXPECT_THROW_MESSAGE(hand::HandModel::Load((dir_ / "deep").string()),
                       "hand\\.urdf: XML nested deeper than 64 elements");
  // Comments, quoted '>' and self-closing tags do not count as nesting.
  std::string fine = std::string(PRIMGRASP_DATA_DIR) + "/hands/barrett";
  EXPECT_NO_THROW(hand::HandModel::Load(fine));
}

TEST_F(InputLimitsTest, ManifestWithANulByteIsRefusedNamingItsLine) {
  Write("a.pcd", "");
  const std::string text = std::string("a.pcd\n/*/*/*") + '\0' + "x.pcd\n";
  EXPECT_THROW_MESSAGE(pipeline::ReadBatchManifest(Write("m.txt", text)),
                       "m\\.txt:2: a NUL byte: a manifest is text");
}

}  // namespace
