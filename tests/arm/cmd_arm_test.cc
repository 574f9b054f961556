// Runs `primgrasp arm` (PRIMGRASP_BINARY) as a user would, from a folder that is not the repo.

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "tests/common/cli_runner.h"
#include "tests/common/test_util.h"

namespace {

constexpr double kPrintedTol = 1e-12;  // JSON numbers round-trip doubles

using CmdArmTest = testing_util::CliTest;

TEST_F(CmdArmTest, JsonListsTheSixDhRows) {
  const auto r = Primgrasp("arm --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["arm"], "puma560");
  ASSERT_EQ(j["joints"].size(), 6u);
  EXPECT_NEAR(j["joints"][1]["a"].get<double>(), 0.4318, kPrintedTol);
  EXPECT_NEAR(j["joints"][5]["upper"].get<double>(), 266 * M_PI / 180, kPrintedTol);
}

TEST_F(CmdArmTest, ForwardKinematicsAtZero) {
  const auto r = Primgrasp("arm --q 0 0 0 0 0 0 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["within_limits"].get<bool>());
  const auto& p = j["flange"]["position"];
  EXPECT_NEAR(p[0].get<double>(), 0.4521, kPrintedTol);
  EXPECT_NEAR(p[1].get<double>(), -0.15005, kPrintedTol);
  EXPECT_NEAR(p[2].get<double>(), 0.4318, kPrintedTol);
  EXPECT_NEAR(j["flange"]["orientation"][3].get<double>(), 1, kPrintedTol);
  EXPECT_EQ(j["links"].size(), 7u);
}

TEST_F(CmdArmTest, InverseKinematicsMarksTheSolutionNearestQ) {
  const auto r = Primgrasp("arm --pose 0.4521 -0.15005 0.4318 0 0 0 1 --q 0 0 0 0 0 0 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_GE(j["solutions"].size(), 1u);
  int marked = 0;
  for (const auto& s : j["solutions"]) {
    if (!s["nearest"].get<bool>()) continue;
    ++marked;
    for (int i = 0; i < 6; ++i) EXPECT_NEAR(s["q"][i].get<double>(), 0, 1e-9) << i;
    EXPECT_TRUE(s["within_limits"].get<bool>());
  }
  EXPECT_EQ(marked, 1);
}

TEST_F(CmdArmTest, UnreachablePoseSaysSo) {
  const auto r = Primgrasp("arm --pose 2 0 0 0 0 0 1");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("unreachable"), std::string::npos) << r.out;
}

TEST_F(CmdArmTest, BadInputFailsWithAMessage) {
  auto r = Primgrasp("arm --q 1 2");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("--q"), std::string::npos) << r.err;
  r = Primgrasp("arm --arm /no/such/arm");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("/no/such/arm"), std::string::npos) << r.err;
  r = Primgrasp("arm --pose 0.4 0 0.4 0 0 0 2");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("norm"), std::string::npos) << r.err;
}

}  // namespace
