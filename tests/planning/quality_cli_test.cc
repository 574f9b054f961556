// Runs `primgrasp quality` (PRIMGRASP_BINARY) as a user would, on files it
// writes into its own temporary folder.

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "tests/common/cli_runner.h"

namespace {

namespace fs = std::filesystem;

constexpr double kPrintedTol = 1e-12;  // the command prints 17 digits

// Six contacts on the unit sphere's axis points, mu = 0.5: epsilon = 1/sqrt 6.
constexpr const char* kSphere = R"({"contacts": [
  {"position": [1, 0, 0], "normal": [-1, 0, 0], "friction": 0.5},
  {"position": [-1, 0, 0], "normal": [1, 0, 0], "friction": 0.5},
  {"position": [0, 1, 0], "normal": [0, -1, 0], "friction": 0.5},
  {"position": [0, -1, 0], "normal": [0, 1, 0], "friction": 0.5},
  {"position": [0, 0, 1], "normal": [0, 0, -1], "friction": 0.5},
  {"position": [0, 0, -1], "normal": [0, 0, 1], "friction": 0.5}],
  "center": [0, 0, 0], "torque_scale": 1})";

using testing_util::CliRun;

class QualityCliTest : public testing_util::CliTest {
 protected:
  // Expects a failure with no output and `message` on stderr.
  void ExpectError(const std::string& file_text,
                   const std::string& message) const {
    Write("contacts.json", file_text);
    const CliRun r = Primgrasp("quality contacts.json");
    EXPECT_NE(r.exit_code, 0) << file_text;
    EXPECT_EQ(r.out, "") << file_text;
    EXPECT_NE(r.err.find(message), std::string::npos)
        << "stderr: " << r.err << "\nexpected: " << message;
  }
};

TEST_F(QualityCliTest, PrintsSphereEpsilonAsText) {
  Write("sphere.json", kSphere);
  const CliRun r = Primgrasp("quality sphere.json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("force closure: yes"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("epsilon: 0.408248290463863"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("weakest wrench direction: ["), std::string::npos)
      << r.out;
}

TEST_F(QualityCliTest, JsonHasTheDocumentedFieldsAndValues) {
  Write("sphere.json", kSphere);
  for (const char* extra : {"", " --reference"}) {
    const CliRun r =
        Primgrasp(std::string("quality sphere.json --json") + extra);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const nlohmann::json j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j.size(), 5u);
    EXPECT_TRUE(j.at("force_closure").get<bool>());
    EXPECT_NEAR(j.at("epsilon").get<double>(), 1 / std::sqrt(6.0), kPrintedTol);
    EXPECT_GT(j.at("volume").get<double>(), 0);
    ASSERT_EQ(j.at("weakest").size(), 6u);
    EXPECT_EQ(j.at("reason").get<std::string>(), "");
  }
  // Four edges per cone: mu / sqrt 3; --no-volume prints volume 0.
  const CliRun r =
      Primgrasp("quality sphere.json --json --edges 4 --no-volume");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j.at("epsilon").get<double>(), 0.5 / std::sqrt(3.0), kPrintedTol);
  EXPECT_EQ(j.at("volume").get<double>(), 0);
}

TEST_F(QualityCliTest, DefaultFrameComesFromTheContacts) {
  // Without center and torque_scale: mean of the points (0) and the farthest
  // point (1), the same frame as given explicitly.
  std::string text = kSphere;
  text = text.substr(0, text.find(",\n  \"center\"")) + "}";
  Write("sphere.json", text);
  const CliRun r = Primgrasp("quality sphere.json --json");
  ASSERT_EQ(r.exit_code, 0) << r.err << "\n" << text;
  EXPECT_NEAR(nlohmann::json::parse(r.out).at("epsilon").get<double>(),
              1 / std::sqrt(6.0), kPrintedTol);
}

TEST_F(QualityCliTest, NoClosureIsAResultNotAnError) {
  Write("two.json", R"({"contacts": [
    {"position": [1, 0, 0], "normal": [-1, 0, 0], "friction": 0},
    {"position": [-1, 0, 0], "normal": [1, 0, 0], "friction": 0}]})");
  const CliRun r = Primgrasp("quality two.json --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_FALSE(j.at("force_closure").get<bool>());
  EXPECT_EQ(j.at("epsilon").get<double>(), 0);
  EXPECT_NE(j.at("reason").get<std::string>(), "");
}

TEST_F(QualityCliTest, MalformedFilesNameTheFileAndField) {
  const std::string c0 =
      R"({"position": [1, 0, 0], "normal": [-1, 0, 0], "friction": 0.5})";
  const std::string c1 =
      R"({"position": [-1, 0, 0], "normal": [1, 0, 0], "friction": 0.5})";
  ExpectError(
      R"({"contacts": [)" + c0 + "," + c1 +
          R"(, {"position": [0, 1, 0], "normal": [0, -1], "friction": 0.5}]})",
      "contacts.json: contacts[2].normal: expected 3 numbers; got [0,-1]");
  ExpectError(R"({"contacts": [)" + c0 +
                  R"(, {"position": [0, 1, 0], "normal": [0, -1, 0]}]})",
              "contacts.json: contacts[1].friction: missing");
  ExpectError(
      R"({"contacts": [)" + c0 +
          R"(, {"position": [0, "a", 0], "normal": [0, -1, 0], "friction": 1}]})",
      "contacts.json: contacts[1].position: expected 3 numbers");
  ExpectError(
      R"({"contacts": [)" + c0 +
          R"(, {"position": [0, 1, 0], "normal": [0, 0, 0], "friction": 1}]})",
      "contacts.json: contacts[1].normal: must be non-zero");
  ExpectError(
      R"({"contacts": [)" + c0 +
          R"(, {"position": [0, 1, 0], "normal": [0, -1, 0], "friction": "high"}]})",
      "contacts.json: contacts[1].friction: expected a number; got \"high\"");
  ExpectError(
      R"({"contacts": [)" + c0 +
          R"(, {"position": [0, 1, 0], "normal": [0, -1, 0], "friction": -0.1}]})",
      "contacts.json: contacts[1].friction: expected a number >= 0");
  ExpectError(R"({"contacts": [)" + c0 + "," + c1 + R"(], "torque_scale": 0})",
              "contacts.json: torque_scale: expected a number > 0");
  ExpectError(R"({"contacts": [)" + c0 + "," + c1 + R"(], "center": [0, 0]})",
              "contacts.json: center: expected 3 numbers");
  ExpectError(
      R"({"contacts": [)" + c0 + "," + c1 + R"(], "centre": [0, 0, 0]})",
      "contacts.json: centre: unknown field");
  ExpectError(R"({"contacts": {"position": [1, 0, 0]}})",
              "contacts.json: contacts: expected an array of contacts");
  ExpectError(R"({"points": []})", "contacts.json: points: unknown field");
  ExpectError(R"({})", "contacts.json: contacts: missing");
  ExpectError(R"({"contacts": [)", "contacts.json: not valid JSON");
  ExpectError("", "contacts.json: not valid JSON");
}

TEST_F(QualityCliTest, MissingFileAndBadEdgesFail) {
  CliRun r = Primgrasp("quality nowhere.json");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_EQ(r.out, "");
  EXPECT_NE(r.err.find("nowhere.json: cannot open file"), std::string::npos)
      << r.err;
  Write("sphere.json", kSphere);
  r = Primgrasp("quality sphere.json --edges 2");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_EQ(r.out, "");
  EXPECT_NE(r.err.find("edges must be in [3, 1024]; got 2"), std::string::npos)
      << r.err;
}

}  // namespace
