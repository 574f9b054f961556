#include "arm/arm_model.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "tests/common/test_util.h"

namespace arm {
namespace {

namespace fs = std::filesystem;

constexpr double kDeg = M_PI / 180;
constexpr double kExactTol = 1e-12;  // values read from text with 16+ digits

const std::string kPumaDir = std::string(PRIMGRASP_DATA_DIR) + "/arms/puma560";

// A fresh folder holding a copy of the bundled arm.yaml, to break one field at a time.
class ArmDir {
 public:
  explicit ArmDir(const std::string& name) {
    const char* tmp = std::getenv("TEST_TMPDIR");
    dir_ = fs::path(tmp ? tmp : fs::temp_directory_path().string()) /
           ("primgrasp_arm_test_" + std::to_string(::getpid())) / name;
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    fs::copy_file(fs::path(kPumaDir) / "arm.yaml", dir_ / "arm.yaml");
  }
  ~ArmDir() { fs::remove_all(dir_); }

  ::testing::AssertionResult Edit(const std::string& from, const std::string& to) const {
    std::ifstream in(dir_ / "arm.yaml");
    std::ostringstream s;
    s << in.rdbuf();
    std::string text = s.str();
    const size_t at = text.find(from);
    if (at == std::string::npos || text.find(from, at + 1) != std::string::npos)
      return ::testing::AssertionFailure() << "'" << from << "' is not in arm.yaml exactly once";
    text.replace(at, from.size(), to);
    std::ofstream(dir_ / "arm.yaml") << text;
    return ::testing::AssertionSuccess();
  }
  std::string path() const { return dir_.string(); }

 private:
  fs::path dir_;
};

TEST(ArmModelTest, LoadsThePuma560) {
  const ArmModel arm = ArmModel::Load(kPumaDir);
  EXPECT_EQ(arm.name(), "puma560");
  ASSERT_EQ(arm.joints().size(), 6u);
  ASSERT_EQ(arm.links().size(), 7u);
  // puma560.md's table.
  EXPECT_NEAR(arm.joints()[1].a, 0.4318, kExactTol);
  EXPECT_NEAR(arm.joints()[2].d, 0.15005, kExactTol);
  EXPECT_NEAR(arm.joints()[2].a, 0.0203, kExactTol);
  EXPECT_NEAR(arm.joints()[3].d, 0.4318, kExactTol);
  const double lower_deg[6] = {-160, -45, -225, -110, -100, -266};
  const double upper_deg[6] = {160, 225, 45, 170, 100, 266};
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(arm.lower()[i], lower_deg[i] * kDeg, kExactTol) << "joint " << i + 1;
    EXPECT_NEAR(arm.upper()[i], upper_deg[i] * kDeg, kExactTol) << "joint " << i + 1;
  }
  EXPECT_EQ(arm.links()[0].name, "base");
  EXPECT_EQ(arm.links()[6].name, "flange");
}

TEST(ArmModelTest, LinkGeometrySpansTheArm) {
  const ArmModel arm = ArmModel::Load(kPumaDir);
  // At q = 0 the upper arm lies along +x of B at shoulder height and the forearm points up.
  JointVector q = JointVector::Zero();
  const model::TriangleMesh mesh = PosedArmMesh(arm, q);
  ASSERT_FALSE(mesh.empty());
  const Eigen::AlignedBox3d box = mesh.Bounds();
  EXPECT_NEAR(box.min().z(), -0.67, 1e-9);  // the pedestal reaches the floor
  EXPECT_GT(box.max().x(), 0.4318);         // the elbow housing
  EXPECT_GT(box.max().z(), 0.4318 + 0.03);  // the wrist
  EXPECT_LT(box.max().z(), 0.4318 + 0.1);
  // Radii within 0.035-0.1 m as the reference suggests.
  for (const auto& link : arm.links()) {
    for (const auto& piece : link.pieces_L) {
      const double r = model::BoundingRadius(piece.shape);
      EXPECT_GT(r, 0.035) << link.name;
    }
  }
}

TEST(ArmModelTest, BundledArmDirFindsThePuma) {
  EXPECT_TRUE(fs::is_regular_file(fs::path(BundledArmDir()) / "arm.yaml"));
  EXPECT_THROW_MESSAGE(BundledArmDir("no_such_arm"), "bundled arm 'no_such_arm'");
}

TEST(ArmModelTest, BadFilesGiveErrorsNamingFileAndField) {
  EXPECT_THROW_MESSAGE(ArmModel::Load("/no/such/folder"), "arm folder '/no/such/folder'");
  struct Case {
    std::string from, to, message;
  };
  const Case cases[] = {
      {"name: puma560", "name: puma560\nspeed: 3", R"(arm\.yaml:\d+: speed: unknown field)"},
      {"name: puma560", "nome: puma560", R"(arm\.yaml:\d+: nome: unknown field)"},
      {"a: 0.4318, alpha: 0,", "alpha: 0,", R"(arm\.yaml:\d+: joints\[1\]\.a: missing)"},
      {"a: 0.4318,", "a: long,", R"(joints\[1\]\.a: expected a number; got 'long')"},
      {"a: 0.4318,", "a: .nan,", R"(joints\[1\]\.a: must be finite)"},
      {"lower: -0.7853981633974483, upper: 3.9269908169872414", "lower: 1, upper: 0.5",
       R"(joints\[1\]: lower 1 > upper 0\.5)"},
      {"alpha: -1.5707963267948966, theta_offset: 0,\n     lower: -3.9",
       "alpha: 0, theta_offset: 0,\n     lower: -3.9", R"(joints\[2\]\.alpha: must be -1\.57.*IK)"},
      {"d: 0,       a: 0,      alpha: -1.5707963267948966",
       "d: 0.1,     a: 0,      alpha: -1.5707963267948966",
       R"(joints\[4\]\.d: must be 0 \(a spherical wrist\))"},
      {"  - {name: wrist_3,",
       "  - {name: wrist_4, d: 0, a: 0, alpha: 0, lower: 0, upper: 1}\n  - {name: wrist_3,",
       R"(joints: expected a list of 6 entries)"},
      {"radius: 0.09, height: 0.5", "radius: -0.09, height: 0.5",
       R"(links\[0\]\.shapes\[0\]\.radius: must be > 0; got -0\.09)"},
      {"type: sphere, radius: 0.09", "type: cone, radius: 0.09",
       R"(links\[1\]\.shapes\[1\]\.type: unknown shape type 'cone')"},
      {"type: sphere, radius: 0.09", "type: sphere, height: 1, radius: 0.09",
       R"(links\[1\]\.shapes\[1\]\.height: not a field of a sphere)"},
      {"orientation: [0, 0.7071067811865476, 0, 0.7071067811865476]",
       "orientation: [0, 0.8, 0, 0.8]", R"(links\[2\]\.shapes\[0\]\.orientation: .*norm)"},
      {"position: [0, 0, 0.145]", "position: [0, 0.145]",
       R"(links\[3\]\.shapes\[0\]\.position: expected a list of 3)"},
      {"    shapes: []", "    shape: []", R"(links\[5\]\.shape: unknown field)"},
      {"joints:", "joints: [", R"(arm\.yaml:\d+: invalid YAML)"},
  };
  int n = 0;
  for (const Case& c : cases) {
    SCOPED_TRACE(c.to);
    ArmDir dir("case" + std::to_string(n++));
    ASSERT_TRUE(dir.Edit(c.from, c.to));
    EXPECT_THROW_MESSAGE(ArmModel::Load(dir.path()), c.message);
  }
  ArmDir empty("missing");
  fs::remove(fs::path(empty.path()) / "arm.yaml");
  EXPECT_THROW_MESSAGE(ArmModel::Load(empty.path()), R"(arm\.yaml: no such file)");
}

TEST(ArmModelTest, ThetaOffsetShiftsTheJoint) {
  ArmDir dir("offset");
  ASSERT_TRUE(dir.Edit("a: 0.4318, alpha: 0,                  theta_offset: 0,",
                       "a: 0.4318, alpha: 0,                  theta_offset: 0.25,"));
  const ArmModel shifted = ArmModel::Load(dir.path());
  const ArmModel puma = ArmModel::Load(kPumaDir);
  JointVector q;
  q << 0.1, 0.2, -0.3, 0.4, 0.5, 0.6;
  JointVector q_plus = q;
  q_plus[1] += 0.25;
  EXPECT_TRUE(testing_util::IsometryNear(shifted.ForwardKinematics(q),
                                         puma.ForwardKinematics(q_plus), 1e-14, 1e-14));
  // IK honours the offset: the solutions reproduce the pose and contain q.
  const auto solutions = shifted.InverseKinematics(shifted.ForwardKinematics(q));
  bool found = false;
  for (const auto& s : solutions) {
    EXPECT_TRUE(testing_util::IsometryNear(shifted.ForwardKinematics(s),
                                           shifted.ForwardKinematics(q), 1e-9, 1e-9));
    found = found || (s - q).cwiseAbs().maxCoeff() < 1e-6;
  }
  EXPECT_TRUE(found);
}

}  // namespace
}  // namespace arm
