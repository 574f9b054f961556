// `primgrasp eval` (PRIMGRASP_BINARY) as a user runs it: the table, the same output whatever
// --threads (apart from the timing line), the files of --out, and bad options.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "model/scene.h"
#include "tests/common/cli_runner.h"

namespace {

namespace fs = std::filesystem;
using EvalCliTest = testing_util::CliTest;

// The output without its timing line (the only one that may differ between runs).
std::string WithoutTiming(const std::string& out) {
  std::istringstream in(out);
  std::string line, kept;
  while (std::getline(in, line))
    if (line.rfind("time per scene", 0) != 0) kept += line + "\n";
  return kept;
}

TEST_F(EvalCliTest, PrintsTheTableAndIsTheSameWhateverTheThreads) {
  const auto one = Primgrasp("eval --count 2 --seed 1 --threads 1");
  ASSERT_EQ(one.exit_code, 0) << one.err;
  for (const char* word : {"sphere", "cylinder", "cone", "box", "objects", "recall", "prec.",
                           "type ok", "centre (mm)", "axis (deg)", "targets", "time per scene"})
    EXPECT_NE(one.out.find(word), std::string::npos) << word << "\n" << one.out;
  EXPECT_NE(one.out.find("2 scenes"), std::string::npos) << one.out;
  const auto two = Primgrasp("eval --count 2 --seed 1 --threads 2");
  ASSERT_EQ(two.exit_code, 0) << two.err;
  EXPECT_EQ(WithoutTiming(one.out), WithoutTiming(two.out));
  EXPECT_NE(WithoutTiming(one.out), one.out);  // the timing line was there
}

TEST_F(EvalCliTest, OutWritesEachSceneAndTheSummary) {
  const auto r = Primgrasp("eval --count 2 --seed 4 --kinds cylinder,box --out ev");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* scene : {"scene_000", "scene_001"}) {
    for (const char* f : {"cloud.pcd", "truth.yaml", "fitted.yaml"})
      EXPECT_TRUE(fs::is_regular_file(dir_ / "ev" / scene / f)) << scene << "/" << f;
    const model::Scene truth = model::LoadScene((dir_ / "ev" / scene / "truth.yaml").string());
    EXPECT_EQ(truth.frame, "sensor");
    for (const auto& o : truth.objects)
      EXPECT_TRUE(o.name.rfind("cylinder_", 0) == 0 || o.name.rfind("box_", 0) == 0) << o.name;
    EXPECT_EQ(model::LoadScene((dir_ / "ev" / scene / "fitted.yaml").string()).frame, "sensor");
  }
  const nlohmann::json j = nlohmann::json::parse(ReadText(dir_ / "ev/summary.json"));
  EXPECT_EQ(j.at("seed"), 4);
  EXPECT_EQ(j.at("count"), 2);
  ASSERT_EQ(j.at("scenes").size(), 2u);
  EXPECT_EQ(j.at("scenes")[1].at("seed"), 5);
  ASSERT_EQ(j.at("types").size(), 4u);
  int true_primitives = 0;
  for (const auto& t : j.at("types")) true_primitives += t.at("true").get<int>();
  int listed = 0;
  for (const auto& s : j.at("scenes")) listed += static_cast<int>(s.at("primitives").size());
  EXPECT_EQ(true_primitives, listed);
  EXPECT_EQ(j.at("objects").at("true").get<int>(), listed);  // one primitive per object here
}

TEST_F(EvalCliTest, BadOptionsFailNamingThem) {
  const auto count = Primgrasp("eval --count 0");
  EXPECT_NE(count.exit_code, 0);
  EXPECT_NE(count.err.find("--count"), std::string::npos) << count.err;
  const auto kinds = Primgrasp("eval --count 1 --kinds cube");
  EXPECT_NE(kinds.exit_code, 0);
  EXPECT_NE(kinds.err.find("cube"), std::string::npos) << kinds.err;
  const auto seed = Primgrasp("eval --count 1 --seed -1");
  EXPECT_NE(seed.exit_code, 0);
  EXPECT_NE(seed.err.find("--seed"), std::string::npos) << seed.err;
  Write("file", "x");
  const auto out = Primgrasp("eval --count 1 --out file");
  EXPECT_NE(out.exit_code, 0);
  EXPECT_NE(out.err.find("--out"), std::string::npos) << out.err;
}

}  // namespace
