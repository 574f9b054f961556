// `primgrasp generate` (PRIMGRASP_BINARY) as a user runs it: the files load back, the same seed
// gives the same files, options take effect, and bad options fail without writing.

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "model/scene.h"
#include "perception/load_cloud.h"
#include "tests/common/cli_runner.h"

namespace {

namespace fs = std::filesystem;
using GenerateCliTest = testing_util::CliTest;

TEST_F(GenerateCliTest, WritesACloudAndTruthThatLoadBack) {
  const auto r = Primgrasp("generate --seed 5 --objects 2 --out scene");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;  // one line
  EXPECT_NE(r.out.find("seed 5, tabletop: 2 objects"), std::string::npos) << r.out;
  const perception::LoadResult c = perception::LoadCloud((dir_ / "scene/cloud.pcd").string());
  EXPECT_TRUE(c.organized);
  EXPECT_EQ(c.width, 640);
  EXPECT_EQ(c.height, 480);
  EXPECT_GT(c.cloud.size(), 10000u);
  const model::Scene truth = model::LoadScene((dir_ / "scene/truth.yaml").string());
  EXPECT_EQ(truth.frame, "sensor");
  EXPECT_EQ(truth.objects.size(), 2u);
  EXPECT_EQ(truth.obstacles.at(0).name, "table");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_ / "scene"), fs::directory_iterator()), 2);
}

TEST_F(GenerateCliTest, SameSeedSameFilesOtherSeedDiffers) {
  ASSERT_EQ(Primgrasp("generate --seed 8 --out a").exit_code, 0);
  ASSERT_EQ(Primgrasp("generate --seed 8 --out b").exit_code, 0);
  ASSERT_EQ(Primgrasp("generate --seed 9 --out c").exit_code, 0);
  for (const char* f : {"cloud.pcd", "truth.yaml"}) {
    EXPECT_EQ(ReadText(dir_ / "a" / f), ReadText(dir_ / "b" / f)) << f;
    EXPECT_NE(ReadText(dir_ / "a" / f), ReadText(dir_ / "c" / f)) << f;
  }
}

TEST_F(GenerateCliTest, KindsNoNoiseAndNoClutterTakeEffect) {
  const auto r = Primgrasp(
      "generate --seed 2 --objects 3 --kinds mug,flask --no-noise "
      "--no-clutter --out s");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const model::Scene truth = model::LoadScene((dir_ / "s/truth.yaml").string());
  ASSERT_EQ(truth.objects.size(), 3u);
  for (const auto& o : truth.objects) {
    EXPECT_TRUE(o.name.rfind("mug_", 0) == 0 || o.name.rfind("flask_", 0) == 0) << o.name;
    EXPECT_EQ(o.primitives.size(), 2u);
  }
  ASSERT_EQ(truth.obstacles.size(), 1u);
  EXPECT_EQ(truth.obstacles[0].name, "table");
}

TEST_F(GenerateCliTest, SceneKindsWriteTheirCloudsAndTruth) {
  auto r = Primgrasp("generate --scene laser --seed 4 --out laser");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("seed 4, laser: "), std::string::npos) << r.out;
  const perception::LoadResult c = perception::LoadCloud((dir_ / "laser/cloud.pcd").string());
  EXPECT_FALSE(c.organized);
  EXPECT_EQ(c.height, 1);
  EXPECT_EQ(c.non_finite_dropped, 0u);
  EXPECT_NE(ReadText(dir_ / "laser/truth.yaml").find("--scene laser --seed 4"), std::string::npos);

  r = Primgrasp("generate --scene world_frame --seed 2 --out world");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("VIEWPOINT = X_WC"), std::string::npos) << r.out;
  EXPECT_EQ(model::LoadScene((dir_ / "world/truth.yaml").string()).frame, "world");
  EXPECT_EQ(ReadText(dir_ / "world/cloud.pcd").find("VIEWPOINT 0 0 0 1 0 0 0"), std::string::npos);

  r = Primgrasp("generate --scene stacked --seed 2 --out stacked");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(ReadText(dir_ / "stacked/truth.yaml").find("# box_1 rests on box_0 (its top face)"),
            std::string::npos);
}

TEST_F(GenerateCliTest, BadOptionsFailNamingThemAndWriteNothing) {
  struct Case {
    std::string args, expect;
  };
  const Case cases[] = {
      {"--objects 9", "--objects: expected N or MIN-MAX with 0 <= MIN <= MAX <= 6; got '9'"},
      {"--objects 3-1", "got '3-1'"},
      {"--objects two", "got 'two'"},
      {"--kinds mug,teapot", "--kinds: unknown kind 'teapot'"},
      {"--scene bogus",
       "--scene: unknown scene kind 'bogus'; known: tabletop,near_far,world_frame,no_table,floor,"
       "touching,stacked,laser,wide"},
      {"--seed -1", "--seed: expected a whole number in [0, 2^64); got '-1'"},
      {"--seed 99999999999999999999999", "--seed"},
  };
  for (const auto& c : cases) {
    const auto r = Primgrasp("generate " + c.args + " --out bad");
    EXPECT_NE(r.exit_code, 0) << c.args;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << c.args << "\n" << r.err;
    EXPECT_FALSE(fs::exists(dir_ / "bad")) << c.args;
  }
  Write("file", "x");
  const auto r = Primgrasp("generate --out file");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("--out: 'file' exists and is not a folder"), std::string::npos) << r.err;
  EXPECT_NE(Primgrasp("generate --seed 1").exit_code, 0);  // --out is required
}

}  // namespace
