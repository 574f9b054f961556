// Runs `primgrasp hand` (PRIMGRASP_BINARY) as a user would, from a folder that
// is not the repo.

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "hand/hand_model.h"
#include "model/mesh.h"
#include "tests/common/cli_runner.h"
#include "tests/common/test_util.h"

namespace {

namespace fs = std::filesystem;

constexpr double kPrintedTol = 1e-12;  // JSON numbers round-trip doubles

using RunResult = testing_util::CliRun;
using CmdHandTest = testing_util::CliTest;

TEST_F(CmdHandTest, JsonHasFourDofsAndEveryLinkPose) {
  const RunResult r = Primgrasp("hand --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["hand"], "barrett_bh8");
  ASSERT_EQ(j["dofs"].size(), 4u);
  EXPECT_EQ(j["dofs"][0]["name"], "spread");
  EXPECT_EQ(j["preshapes"].size(), 6u);  // the paper's four and the two claws
  ASSERT_EQ(j["links"].size(), 10u);
  for (const auto& l : j["links"]) {
    ASSERT_EQ(l["position"].size(), 3u) << l["name"];
    ASSERT_EQ(l["quaternion_xyzw"].size(), 4u) << l["name"];
    Eigen::Vector4d q;
    for (int k = 0; k < 4; ++k) q[k] = l["quaternion_xyzw"][k];
    EXPECT_NEAR(q.norm(), 1, 1e-12) << l["name"];
  }
  ASSERT_EQ(j["fingertips"].size(), 3u);
  EXPECT_EQ(j["fingertips"][2]["finger"], "f3");
  constexpr double kTipTol =
      1e-4;  // 0.1 mm: 50 + 70 cos 5 + 55 cos 45 mm out at the open pose
  EXPECT_NEAR(j["fingertips"][2]["position"][0].get<double>(), 0.1586245,
              kTipTol);
}

TEST_F(CmdHandTest, JsonPosesMatchTheLibrary) {
  const RunResult r = Primgrasp("hand --preshape precision_tip --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const hand::HandModel hand = hand::HandModel::Load(hand::BundledHandDir());
  const hand::HandState s =
      hand::StateFromDofs(hand, hand.Preshape("precision_tip"));
  const auto X_HL = hand::LinkPoses(hand, s);
  for (size_t l = 0; l < X_HL.size(); ++l) {
    const auto& jl = j["links"][l];
    EXPECT_EQ(jl["name"], hand.links()[l].name);
    const Eigen::Vector3d p(jl["position"][0], jl["position"][1],
                            jl["position"][2]);
    const Eigen::Quaterniond q(
        jl["quaternion_xyzw"][3].get<double>(), jl["quaternion_xyzw"][0],
        jl["quaternion_xyzw"][1], jl["quaternion_xyzw"][2]);
    EXPECT_TRUE(
        testing_util::CompareMatrices(p, X_HL[l].translation(), kPrintedTol));
    EXPECT_TRUE(testing_util::QuaternionNear(
        q, Eigen::Quaterniond(X_HL[l].linear()), kPrintedTol));
  }
}

TEST_F(CmdHandTest, TextListsDofsLimitsAndPreshapes) {
  const RunResult r = Primgrasp("hand --dofs 1.0,0.5,0.5,0.5");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* s :
       {"spread", "f3_flex", "3.1416", "2.5133", "spherical", "cylindrical",
        "precision_tip", "hook", "fingertips in H"}) {
    EXPECT_NE(r.out.find(s), std::string::npos) << s << "\n" << r.out;
  }
}

TEST_F(CmdHandTest, OutWritesThePosedHandAsPly) {
  const RunResult r = Primgrasp("hand --preshape spherical --out hand.ply");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const model::TriangleMesh read = model::ReadPly((dir_ / "hand.ply").string());
  const hand::HandModel hand = hand::HandModel::Load(hand::BundledHandDir());
  const model::TriangleMesh expected = hand::PosedHandMesh(
      hand, hand::StateFromDofs(hand, hand.Preshape("spherical")));
  ASSERT_EQ(read.vertices.size(), expected.vertices.size());
  EXPECT_EQ(read.triangles.size(), expected.triangles.size());
  constexpr double kFloatTol = 1e-6;  // PLY may store float32
  for (size_t v = 0; v < read.vertices.size(); v += 37) {
    EXPECT_TRUE(testing_util::CompareMatrices(read.vertices[v],
                                              expected.vertices[v], kFloatTol));
  }
}

TEST_F(CmdHandTest, MissingHandFolderFailsWithAClearMessage) {
  const RunResult r = Primgrasp("hand --hand no_such_hand --json");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("hand folder 'no_such_hand' does not exist"),
            std::string::npos)
      << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
}

TEST_F(CmdHandTest, BadInputFailsWithoutOutput) {
  struct Case {
    const char* args;
    const char* message;
  };
  for (const Case& c :
       {Case{"hand --dofs 0,1", "--dofs: expected 4 comma-separated values"},
        Case{"hand --dofs 0,1,x,2", "'x' is not a finite number"},
        Case{"hand --preshape pinch", "unknown preshape 'pinch'"},
        Case{"hand --hand-material wood", "material 'wood' is not one of"},
        Case{"hand --out missing_dir/hand.ply", "missing_dir/hand.ply"}}) {
    const RunResult r = Primgrasp(c.args);
    EXPECT_NE(r.exit_code, 0) << c.args;
    EXPECT_NE(r.err.find(c.message), std::string::npos)
        << c.args << ": " << r.err;
    EXPECT_TRUE(r.out.empty()) << c.args << ": " << r.out;
  }
  EXPECT_FALSE(fs::exists(dir_ / "missing_dir"));
}

}  // namespace
