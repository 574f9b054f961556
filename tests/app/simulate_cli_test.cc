// `primgrasp simulate` end to end: the grasps of a plan tried in physics.

#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "tests/common/cli_runner.h"

namespace {

using SimulateCliTest = testing_util::CliTest;

const std::string kModels = std::string(PRIMGRASP_DATA_DIR) + "/models/";

class SimulatePlanned : public SimulateCliTest {
 protected:
  void SetUp() override {
    SimulateCliTest::SetUp();
    const auto r = Primgrasp("plan '" + kModels + "mug.yaml' --out plan --no-pictures --no-volume");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    plan_ = nlohmann::json::parse(ReadText(dir_ / "plan/grasps.json"));
  }
  nlohmann::json plan_;
};

TEST_F(SimulatePlanned, ResultsInFileOrderWhateverTheThreads) {
  const std::string args =
      "simulate plan/grasps.json --model '" + kModels + "mug.yaml' --top 3 --json --write-xml xml";
  const auto one = Primgrasp(args + " --threads 1");
  ASSERT_EQ(one.exit_code, 0) << one.err;
  const auto two = Primgrasp(args + " --threads 2");
  ASSERT_EQ(two.exit_code, 0) << two.err;
  EXPECT_EQ(one.out, two.out);  // byte for byte
  const auto j = nlohmann::json::parse(one.out);
  ASSERT_EQ(j["objects"].size(), 1u);
  EXPECT_EQ(j["objects"][0]["name"], "mug");
  const auto& got = j["objects"][0]["grasps"];
  ASSERT_EQ(got.size(), 3u);
  int held = 0;
  for (size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i]["rank"], plan_["objects"][0]["grasps"][i]["rank"]);
    EXPECT_EQ(got[i]["object"], "mug");
    EXPECT_GT(got[i]["contacts"].get<int>(), 0);
    EXPECT_TRUE(got[i]["stopped_by"].is_string());  // the mug or the table plane added under it
    held += got[i]["held"].get<bool>();
    // Held means within the tolerance (2 cm) to the end; not held, out of it at some time.
    EXPECT_EQ(got[i]["held"].get<bool>(),
              got[i]["slip"].get<double>() <= 0.02 && got[i]["slip_deg"].get<double>() <= 10);
    EXPECT_EQ(got[i]["held"].get<bool>(), got[i]["lost_at"].is_null());
  }
  EXPECT_GE(held, 1);  // the mug's best grasps are not all dropped
  for (int rank = 1; rank <= 3; ++rank) {
    const std::string xml = ReadText(dir_ / "xml" / ("mug_rank" + std::to_string(rank) + ".xml"));
    EXPECT_NE(xml.find("<mujoco model=\"primgrasp\">"), std::string::npos);
    EXPECT_NE(xml.find("<key name=\"start\""), std::string::npos);
  }
}

// The paper's four models, each planned and its first grasp tried: every one is simulated to the
// end on the table plane simulate adds, and the verdict agrees with the slip it reports.
TEST_F(SimulateCliTest, EveryBundledModelSimulates) {
  for (const std::string m : {"mug", "phone", "flask", "airplane"}) {
    SCOPED_TRACE(m);
    auto r = Primgrasp("plan '" + kModels + m + ".yaml' --out " + m + " --no-pictures --no-volume");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    r = Primgrasp("simulate " + m + "/grasps.json --model '" + kModels + m +
                  ".yaml' --top 1 --json");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    ASSERT_EQ(j["objects"].size(), 1u);
    ASSERT_EQ(j["objects"][0]["grasps"].size(), 1u);
    const auto& g = j["objects"][0]["grasps"][0];
    EXPECT_EQ(g["rank"], 1);
    EXPECT_EQ(g["object"], m);
    EXPECT_FALSE(g["unstable"].get<bool>());
    EXPECT_TRUE(g["stopped_by"].is_string());
    EXPECT_EQ(g["held"].get<bool>(), g["lost_at"].is_null());
    EXPECT_EQ(g["held"].get<bool>(), g["contacts"].get<int>() > 0 &&
                                         g["slip"].get<double>() <= 0.02 &&
                                         g["slip_deg"].get<double>() <= 10);
  }
}

TEST_F(SimulatePlanned, BadInputIsNamedAndWritesNothing) {
  // A frame other than "world" needs a table to say where gravity points.
  Write("sensor.yaml",
        "frame: sensor\nobjects:\n  - name: mug\n    material: glass\n    primitives:\n"
        "      - {name: body, type: cylinder, position: [0, 0, 0.05], orientation: [0, 0, 0, 1], "
        "radius: 0.04, height: 0.1}\n");
  std::string grasps = ReadText(dir_ / "plan/grasps.json");
  grasps.replace(grasps.find("\"frame\": \"world\""), 16, "\"frame\": \"sensor\"");
  Write("sensor.json", grasps);
  auto r = Primgrasp("simulate sensor.json --model sensor.yaml --write-xml xml");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("sensor.yaml: frame: 'sensor' has no known gravity direction"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir_ / "xml"));
  r = Primgrasp("simulate missing.json --model '" + kModels + "mug.yaml'");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("missing.json: cannot open file"), std::string::npos) << r.err;
  // A planned grasp's DOF values must be the hand's: four for the Barrett hand.
  nlohmann::json short_dofs = plan_;
  short_dofs["objects"][0]["grasps"][1]["dofs"] = {0.1, 0.2};
  Write("short_dofs.json", short_dofs.dump());
  r = Primgrasp("simulate short_dofs.json --model '" + kModels + "mug.yaml' --write-xml xml");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("short_dofs.json: objects 'mug' rank 2: dofs: 2 values, but"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir_ / "xml"));
  short_dofs["objects"][0]["grasps"][1]["dofs"] = {0.1, "a", 0, 0};
  Write("short_dofs.json", short_dofs.dump());
  r = Primgrasp("simulate short_dofs.json --model '" + kModels + "mug.yaml'");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("objects[0].grasps[1].dofs[1]"), std::string::npos) << r.err;
  r = Primgrasp("simulate plan/grasps.json --model '" + kModels + "mug.yaml' --density -3");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("--density"), std::string::npos) << r.err;
}

TEST_F(SimulateCliTest, AParallelJawIsSimulatedWithItsFingersForce) {
  auto r =
      Primgrasp("plan '" + kModels + "mug.yaml' --hand franka --out jaw --no-pictures --no-volume");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = Primgrasp("simulate jaw/grasps.json --model '" + kModels +
                "mug.yaml' --hand franka --top 2 --json --write-xml xml");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["objects"][0]["grasps"].size(), 2u);
  // Each finger a slide joint whose servo pushes with at most the URDF's 20 N.
  const std::string xml = ReadText(dir_ / "xml/mug_rank1.xml");
  EXPECT_NE(xml.find("name=\"hand/panda_finger_joint1\" type=\"slide\""), std::string::npos);
  EXPECT_NE(xml.find("forcerange=\"-20 20\""), std::string::npos);
  // A jaw whose URDF gives its finger no force is refused by name, before any file is written.
  std::filesystem::create_directories(dir_ / "weak");
  std::string urdf = ReadText(std::filesystem::path(PRIMGRASP_DATA_DIR) / "hands/franka/hand.urdf");
  for (size_t at; (at = urdf.find("effort=\"20\"")) != std::string::npos;)
    urdf.replace(at, 11, "effort=\"0\"");
  Write("weak/hand.urdf", urdf);
  Write("weak/grasp.yaml",
        ReadText(std::filesystem::path(PRIMGRASP_DATA_DIR) / "hands/franka/grasp.yaml"));
  r = Primgrasp("simulate jaw/grasps.json --model '" + kModels +
                "mug.yaml' --hand weak --top 1 --write-xml xml2");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("weak/hand.urdf: joint 'panda_finger_joint1': <limit effort> is 0"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir_ / "xml2"));
}

}  // namespace
