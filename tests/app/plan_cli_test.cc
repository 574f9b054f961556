// `primgrasp plan` end to end on the bundled models.

#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/common/cli_runner.h"

namespace {

namespace fs = std::filesystem;
using PlanCliTest = testing_util::CliTest;

const std::string kModels = std::string(PRIMGRASP_DATA_DIR) + "/models/";

TEST_F(PlanCliTest, MugPlanWritesRankedGraspsInTheContractFormatAndPictures) {
  const auto r = Primgrasp("plan '" + kModels + "mug.yaml' --out out --threads 2");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("F-C found"), std::string::npos);
  const auto j = nlohmann::json::parse(ReadText(dir_ / "out/grasps.json"));
  EXPECT_EQ(j["format"], "primgrasp-grasps-1");
  EXPECT_EQ(j["hand"], "barrett_bh8");
  ASSERT_EQ(j["objects"].size(), 1u);
  const auto& o = j["objects"][0];
  EXPECT_EQ(o["name"], "mug");
  const auto& st = o["stats"];
  // Every generated grasp is either evaluated or discarded for a reason.
  int discarded = 0;
  for (const auto& [k, v] : st["discarded"].items()) discarded += v.get<int>();
  EXPECT_EQ(st["tested"].get<int>(), st["evaluated"].get<int>() + discarded);
  // The paper's default sampling gives 50-100 grasps for a hand-sized object.
  EXPECT_GE(st["generated"].get<int>(), 50);
  EXPECT_LE(st["generated"].get<int>(), 100);
  EXPECT_GT(st["force_closure"].get<int>(), 0);
  ASSERT_EQ(o["grasps"].size(), st["evaluated"].get<size_t>());
  double previous = 1e9;
  for (const auto& g : o["grasps"]) {
    EXPECT_LE(g["epsilon"].get<double>(), previous);  // best first
    previous = g["epsilon"].get<double>();
    EXPECT_EQ(g["pose"]["orientation"].size(), 4u);
    EXPECT_EQ(g["dofs"].size(), 4u);
    EXPECT_EQ(g["force_closure"].get<bool>(), g["epsilon"].get<double>() > 0);
    EXPECT_FALSE(g["contacts"].empty());
  }
  EXPECT_GT(fs::file_size(dir_ / "out/mug_candidates.png"), 1000u);
  EXPECT_GT(fs::file_size(dir_ / "out/mug_best.png"), 1000u);
}

TEST_F(PlanCliTest, TheFourPaperModelsPlanWithTheFrankaHandAndFindForceClosure) {
  // Each of the four models has a part narrower than the Franka hand's 80 mm opening, so each
  // must be graspable and its best grasp a two-finger pinch with force closure.
  for (const std::string m : {"mug", "phone", "flask", "airplane"}) {
    const auto r =
        Primgrasp("plan '" + kModels + m + ".yaml' --out " + m + " --hand franka --no-pictures");
    ASSERT_EQ(r.exit_code, 0) << m << ": " << r.err;
    const auto j = nlohmann::json::parse(ReadText(dir_ / m / "grasps.json"));
    EXPECT_EQ(j["hand"], "franka_hand");
    const auto& o = j["objects"][0];
    EXPECT_TRUE(o["graspable"].get<bool>()) << m;
    EXPECT_GT(o["stats"]["force_closure"].get<int>(), 0) << m;
    ASSERT_FALSE(o["grasps"].empty()) << m;
    const auto& best = o["grasps"][0];
    EXPECT_TRUE(best["force_closure"].get<bool>()) << m;
    ASSERT_EQ(best["dofs"].size(), 1u) << m;
    EXPECT_LE(best["dofs"][0].get<double>(), 0.04) << m;
    const std::string rule = best["rule"];
    EXPECT_NE(rule.find("_pinch"), std::string::npos) << m << ": " << rule;
  }
}

TEST_F(PlanCliTest, ReproducibleOutputIsByteIdenticalWhateverTheThreads) {
  ASSERT_EQ(Primgrasp("plan '" + kModels + "phone.yaml' --out a --threads 1 --reproducible --no-pictures")
                .exit_code, 0);
  ASSERT_EQ(Primgrasp("plan '" + kModels + "phone.yaml' --out b --threads 2 --reproducible --no-pictures")
                .exit_code, 0);
  const std::string a = ReadText(dir_ / "a/grasps.json"), b = ReadText(dir_ / "b/grasps.json");
  EXPECT_FALSE(a.empty());
  EXPECT_EQ(a, b);
}

TEST_F(PlanCliTest, NoVolumeKeepsEveryEpsilonAndWritesVolumeZero) {
  ASSERT_EQ(Primgrasp("plan '" + kModels + "flask.yaml' --out a --no-pictures").exit_code, 0);
  ASSERT_EQ(Primgrasp("plan '" + kModels + "flask.yaml' --out b --no-pictures --no-volume").exit_code,
            0);
  const auto a = nlohmann::json::parse(ReadText(dir_ / "a/grasps.json"))["objects"][0]["grasps"];
  const auto b = nlohmann::json::parse(ReadText(dir_ / "b/grasps.json"))["objects"][0]["grasps"];
  ASSERT_EQ(a.size(), b.size());
  std::vector<double> ea, eb;
  for (size_t i = 0; i < a.size(); ++i) {
    ea.push_back(a[i]["epsilon"]);
    eb.push_back(b[i]["epsilon"]);
    EXPECT_EQ(b[i]["volume"].get<double>(), 0.0);
  }
  // The volume only breaks ties in epsilon: the epsilons, best first, are the same list.
  EXPECT_EQ(ea, eb);
  bool some_volume = false;
  for (const auto& g : a) some_volume = some_volume || g["volume"].get<double>() > 0;
  EXPECT_TRUE(some_volume);
}

TEST_F(PlanCliTest, BadInputFailsWithTheFileNamedAndWritesNothing) {
  auto r = Primgrasp("plan missing.yaml --out out");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("missing.yaml"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "out/grasps.json"));

  Write("bad.yaml", "objects:\n  - name: m\n    primitives:\n      - {name: b, type: torus, radius: 1}\n");
  r = Primgrasp("plan bad.yaml --out out");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("bad.yaml:4"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "out/grasps.json"));

  r = Primgrasp("plan '" + kModels + "mug.yaml' --out out --object teapot");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("no object named 'teapot' (objects: mug)"), std::string::npos) << r.err;

  r = Primgrasp("plan '" + kModels + "mug.yaml' --out out --rotations 3");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("not a multiple of 3"), std::string::npos) << r.err;

  r = Primgrasp("plan '" + kModels + "mug.yaml' --out out --hand-material velvet");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("velvet"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "out/grasps.json"));

  // A ranking key is checked for a model too, where the cloud options do not apply.
  r = Primgrasp("plan '" + kModels + "mug.yaml' --out out --ranking-without critical,bogus");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("--ranking-without"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("unknown key \"bogus\""), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "out/grasps.json"));
  r = Primgrasp("plan '" + kModels + "mug.yaml' --out out --octree-resolution 1e-9");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("--octree-resolution: Value 1e-9 not in range 0.002"), std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "out/grasps.json"));
}

}  // namespace
