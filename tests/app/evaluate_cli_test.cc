// `primgrasp evaluate` end to end: the grasps of a plan re-executed in a scene.

#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/common/cli_runner.h"

namespace {

using EvaluateCliTest = testing_util::CliTest;

const std::string kModels = std::string(PRIMGRASP_DATA_DIR) + "/models/";

// The mug model with the cup and its handle moved `dx` along x; the true mesh dropped (so the
// primitives are the geometry) and `frame` as given.
std::string MovedMug(double dx, const std::string& frame = "world") {
  const std::string x = std::to_string(dx), hx = std::to_string(dx + 0.05875);
  return "frame: " + frame +
         "\nobjects:\n  - name: cup\n    material: glass\n    primitives:\n"
         "      - {name: body, type: cylinder, position: [" + x + ", 0, 0.05], orientation: [0, 0, 0, 1], radius: 0.04, height: 0.1}\n"
         "      - {name: handle, type: box, position: [" + hx + ", 0, 0.056], orientation: [0, 0, 0, 1], size: [0.0375, 0.016, 0.06]}\n";
}

class EvaluatePlanned : public EvaluateCliTest {
 protected:
  void SetUp() override {
    EvaluateCliTest::SetUp();
    const auto r = Primgrasp("plan '" + kModels + "mug.yaml' --out plan --no-pictures --no-volume");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    plan_ = nlohmann::json::parse(ReadText(dir_ / "plan/grasps.json"));
  }
  nlohmann::json plan_;
};

TEST_F(EvaluatePlanned, InTheSceneTheyWerePlannedInTheGraspsCloseOnTheObjectAgain) {
  const auto r = Primgrasp("evaluate plan/grasps.json --model '" + kModels + "mug.yaml' --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["objects"].size(), 1u);
  EXPECT_EQ(j["objects"][0]["name"], "mug");
  const auto& got = j["objects"][0]["grasps"];
  const auto& planned = plan_["objects"][0]["grasps"];
  ASSERT_EQ(got.size(), planned.size());
  ASSERT_GT(got.size(), 20u);
  int same_closure = 0;
  for (size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i]["rank"], planned[i]["rank"]);  // the file's order is kept
    EXPECT_EQ(got[i]["closed_on"], "mug");
    same_closure += got[i]["force_closure"] == planned[i]["force_closure"];
    // Start poses are written to 1 nm, so the bisections stop a little differently: epsilon
    // agrees to the tester's rigid-motion tolerance (planner tests), not exactly.
    EXPECT_NEAR(got[i]["epsilon"].get<double>(), planned[i]["epsilon"].get<double>(), 0.05);
  }
  EXPECT_GE(same_closure, static_cast<int>(0.9 * got.size()));
  EXPECT_TRUE(got[0]["force_closure"].get<bool>());
}

TEST_F(EvaluateCliTest, AFrankaPlanReExecutedWhereItWasPlannedOpensTheJawAsPlanned) {
  // The pinches' openings are in grasps.json, so the re-executed jaws start as planned and close
  // on the same pads: the same closure for nearly every grasp, epsilon within the tolerance.
  ASSERT_EQ(Primgrasp("plan '" + kModels + "phone.yaml' --out plan --hand franka --no-pictures")
                .exit_code,
            0);
  const auto planned = nlohmann::json::parse(ReadText(dir_ / "plan/grasps.json"));
  const auto r = Primgrasp("evaluate plan/grasps.json --model '" + kModels +
                           "phone.yaml' --hand franka --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto evaluated = nlohmann::json::parse(r.out);
  const auto& got = evaluated["objects"][0]["grasps"];
  const auto& want = planned["objects"][0]["grasps"];
  ASSERT_EQ(got.size(), want.size());
  ASSERT_GT(got.size(), 20u);
  int same_closure = 0;
  for (size_t i = 0; i < got.size(); ++i) {
    EXPECT_GT(want[i]["opening"].get<double>(), 0.0);
    same_closure += got[i]["force_closure"] == want[i]["force_closure"];
    EXPECT_NEAR(got[i]["epsilon"].get<double>(), want[i]["epsilon"].get<double>(), 0.05);
  }
  EXPECT_GE(same_closure, static_cast<int>(0.9 * got.size()));
  // Without --hand the file's hand is not the one loaded.
  const auto wrong = Primgrasp("evaluate plan/grasps.json --model '" + kModels + "phone.yaml'");
  EXPECT_NE(wrong.exit_code, 0);
  EXPECT_NE(wrong.err.find("the grasps are for 'franka_hand'"), std::string::npos) << wrong.err;
}

TEST_F(EvaluatePlanned, WithTheObjectMovedAwayNothingIsGrasped) {
  Write("moved.yaml", MovedMug(0.6));
  const auto r = Primgrasp("evaluate plan/grasps.json --model moved.yaml --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const auto& g : j["objects"][0]["grasps"]) {
    EXPECT_TRUE(g["closed_on"].is_null());
    EXPECT_FALSE(g["force_closure"].get<bool>());
    EXPECT_EQ(g["epsilon"].get<double>(), 0.0);
  }
  // Moved by 5 mm the object is still grasped, by its own name in that scene.
  Write("near.yaml", MovedMug(0.005));
  const auto n = Primgrasp("evaluate plan/grasps.json --model near.yaml --json");
  ASSERT_EQ(n.exit_code, 0) << n.err;
  const auto jn = nlohmann::json::parse(n.out);
  int on_cup = 0;
  for (const auto& g : jn["objects"][0]["grasps"]) on_cup += g["closed_on"] == "cup";
  EXPECT_GT(on_cup, 0.8 * jn["objects"][0]["grasps"].size());
}

TEST_F(EvaluatePlanned, AFrameMismatchIsAnError) {
  Write("sensor.yaml", MovedMug(0.0, "sensor"));
  const auto r = Primgrasp("evaluate plan/grasps.json --model sensor.yaml");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("frame"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("sensor"), std::string::npos) << r.err;
}

TEST_F(EvaluateCliTest, BadGraspFilesNameTheFileAndTheField) {
  const std::string model = " --model '" + kModels + "mug.yaml'";
  auto r = Primgrasp("evaluate missing.json" + model);
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("missing.json: cannot open file"), std::string::npos) << r.err;
  Write("garbled.json", "{\"format\": \"primgrasp-grasps-1\", \"objects\": [");
  r = Primgrasp("evaluate garbled.json" + model);
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("garbled.json: not valid JSON"), std::string::npos) << r.err;
  Write("wrong.json",
        R"({"format": "primgrasp-grasps-1", "hand": "barrett_bh8", "objects": [{"name": "mug",
            "grasps": [{"rank": 1, "preshape": "cylindrical",
                        "start_pose": {"position": [0, 0], "orientation": [0, 0, 0, 1]}}]}]})");
  r = Primgrasp("evaluate wrong.json" + model);
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("wrong.json: objects[0].grasps[0].start_pose.position: expected 3 numbers"),
            std::string::npos)
      << r.err;
  // A rank past int's range (converting it to int would be undefined) is refused like 1.5.
  for (const char* rank : {"2.16824e13", "1.5"}) {
    Write("rank.json", std::string(R"({"format": "primgrasp-grasps-1", "hand": "barrett_bh8",
        "objects": [{"name": "mug", "grasps": [{"rank": )") + rank + R"(,
        "preshape": "cylindrical"}]}]})");
    r = Primgrasp("evaluate rank.json" + model);
    EXPECT_NE(r.exit_code, 0);
    EXPECT_NE(r.err.find("rank.json: objects[0].grasps[0].rank: expected a whole number >= 1"),
              std::string::npos)
        << r.err;
  }
  Write("other.json", R"({"format": "primgrasp-grasps-2", "hand": "x", "objects": []})");
  r = Primgrasp("evaluate other.json" + model);
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("other.json: format"), std::string::npos) << r.err;
}

}  // namespace
