#include "hand/hand_model.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "tests/common/test_util.h"

namespace hand {
namespace {

namespace fs = std::filesystem;

constexpr double kDeg = M_PI / 180;
constexpr double kExactTol = 1e-12;  // values read from text with 16+ digits

const std::string kBarrettDir =
    std::string(PRIMGRASP_DATA_DIR) + "/hands/barrett";

HandModel Barrett() { return HandModel::Load(kBarrettDir); }

std::string ReadText(const fs::path& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// A fresh folder under the test temp dir holding copies of the bundled hand
// files.
class HandDir {
 public:
  explicit HandDir(const std::string& name) {
    const char* tmp = std::getenv("TEST_TMPDIR");
    dir_ = fs::path(tmp ? tmp : fs::temp_directory_path().string()) /
           ("primgrasp_hand_test_" + std::to_string(::getpid())) / name;
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    fs::copy_file(fs::path(kBarrettDir) / "hand.urdf", dir_ / "hand.urdf");
    fs::copy_file(fs::path(kBarrettDir) / "grasp.yaml", dir_ / "grasp.yaml");
  }
  ~HandDir() { fs::remove_all(dir_); }

  // Replaces the one occurrence of `from` in `file` by `to`.
  ::testing::AssertionResult Edit(const std::string& file,
                                  const std::string& from,
                                  const std::string& to) const {
    std::string text = ReadText(dir_ / file);
    const size_t at = text.find(from);
    if (at == std::string::npos ||
        text.find(from, at + 1) != std::string::npos) {
      return ::testing::AssertionFailure()
             << "'" << from << "' is not in " << file << " exactly once";
    }
    text.replace(at, from.size(), to);
    std::ofstream(dir_ / file) << text;
    return ::testing::AssertionSuccess();
  }
  void Remove(const std::string& file) const { fs::remove(dir_ / file); }
  std::string path() const { return dir_.string(); }

 private:
  fs::path dir_;
};

TEST(HandModelTest, LoadsTheBundledBarrettHand) {
  const HandModel hand = Barrett();
  EXPECT_EQ(hand.name(), "barrett_bh8");
  ASSERT_EQ(hand.links().size(), 10u);
  ASSERT_EQ(hand.joints().size(), 9u);
  EXPECT_EQ(hand.links()[0].name, "palm");
  // Depth-first order: joint k carries link k + 1.
  for (size_t k = 0; k < hand.joints().size(); ++k) {
    EXPECT_EQ(hand.joints()[k].child_link, static_cast<int>(k) + 1);
    EXPECT_EQ(hand.links()[k + 1].parent_joint, static_cast<int>(k));
    EXPECT_LT(hand.joints()[k].parent_link, hand.joints()[k].child_link);
  }
  std::vector<std::string> dofs;
  for (const auto& d : hand.dofs()) dofs.push_back(d.name);
  EXPECT_EQ(dofs, (std::vector<std::string>{"spread", "f1_flex", "f2_flex",
                                            "f3_flex"}));
  EXPECT_EQ(hand.joints()[hand.dofs()[0].joint].name, "f1_spread");
  EXPECT_NEAR(hand.dofs()[0].upper, M_PI, kExactTol);
  for (int d = 1; d < 4; ++d) {
    EXPECT_EQ(hand.dofs()[d].lower, 0);
    EXPECT_NEAR(hand.dofs()[d].upper, 144 * kDeg, kExactTol);
  }
  ASSERT_EQ(hand.fingers().size(), 3u);
  EXPECT_TRUE(hand.breakaway());
  EXPECT_TRUE(hand.X_RH().isApprox(Eigen::Isometry3d::Identity()));
}

TEST(HandModelTest, SpreadJointsMirrorAndTheThumbIsFixed) {
  const HandModel hand = Barrett();
  const Joint& s1 = hand.joints()[hand.JointIndex("f1_spread")];
  const Joint& s2 = hand.joints()[hand.JointIndex("f2_spread")];
  EXPECT_EQ(s1.mimic_of, -1);
  EXPECT_EQ(s2.mimic_of, hand.JointIndex("f1_spread"));
  EXPECT_EQ(s2.multiplier, 1);
  EXPECT_TRUE(testing_util::CompareMatrices(s1.axis_J, -s2.axis_J, kExactTol));
  EXPECT_EQ(hand.joints()[hand.JointIndex("f3_mount")].type,
            Joint::Type::kFixed);
  for (const auto& f : hand.fingers()) {
    const Joint& d = hand.joints()[f.distal_joint];
    EXPECT_EQ(d.mimic_of, f.proximal_joint) << f.name;
    EXPECT_NEAR(d.upper, 48 * kDeg, kExactTol);
    EXPECT_EQ(hand.links()[f.tip_link].name, f.name + "_distal_link");
    EXPECT_TRUE(
        testing_util::CompareMatrices(f.p_LT, Eigen::Vector3d(0.055, 0, 0), 0));
  }
}

TEST(HandModelTest, EveryPreshapeIsWithinTheLimits) {
  const HandModel hand = Barrett();
  std::vector<std::string> names;
  for (const auto& [name, v] : hand.preshapes()) {
    names.push_back(name);
    ASSERT_EQ(v.size(), 4);
    for (int d = 0; d < 4; ++d) {
      EXPECT_GE(v[d], hand.dofs()[d].lower)
          << name << " " << hand.dofs()[d].name;
      EXPECT_LE(v[d], hand.dofs()[d].upper)
          << name << " " << hand.dofs()[d].name;
    }
  }
  EXPECT_EQ(names, (std::vector<std::string>{
                       "cylindrical", "cylindrical_claw", "hook",
                       "precision_tip", "spherical", "spherical_claw"}));
  // Fig. 2 of the paper.
  EXPECT_NEAR(hand.Preshape("spherical")[0], 60 * kDeg, kExactTol);
  EXPECT_TRUE(hand.Preshape("cylindrical").isZero());
  EXPECT_NEAR(hand.Preshape("hook")[1], 90 * kDeg, kExactTol);
  EXPECT_EQ(hand.Preshape("hook")[0], 0);
  EXPECT_THROW_MESSAGE(hand.Preshape("pinch"),
                       "unknown preshape 'pinch' \\(known: cylindrical, "
                       "cylindrical_claw, hook, precision_tip, spherical, "
                       "spherical_claw\\)");
}

TEST(HandModelTest, ContactLinksAndMaterials) {
  HandModel hand = Barrett();
  for (const auto& l : hand.links()) {
    EXPECT_EQ(l.can_contact, l.name.find("knuckle") == std::string::npos)
        << l.name;
    EXPECT_EQ(l.material, "plastic") << l.name;
  }
  hand.SetLinkMaterial("rubber");
  for (const auto& l : hand.links()) {
    EXPECT_EQ(l.material, l.name == "palm" ? "plastic" : "rubber") << l.name;
  }
  EXPECT_THROW_MESSAGE(
      hand.SetLinkMaterial("wood"),
      "material 'wood' is not one of its options \\(plastic, rubber\\)");
  EXPECT_THROW_MESSAGE(hand.LinkIndex("thumb"),
                       "unknown link 'thumb' \\(known: palm, f1_knuckle");
}

// --- Malformed files: each gives a message naming the file and the element.

struct BadCase {
  const char* name;
  const char* file;
  const char* from;
  const char* to;
  const char* message;  // regex
};

const BadCase kBadCases[] = {
    {"UrdfJointNamesMissingLink", "hand.urdf",
     "<child link=\"f1_proximal_link\"/>", "<child link=\"f1_prox_link\"/>",
     "hand\\.urdf: invalid URDF: .*f1_prox_link"},
    {"UrdfMimicNamesMissingJoint", "hand.urdf", "<mimic joint=\"f2_proximal\"",
     "<mimic joint=\"f2_prox\"",
     "hand\\.urdf: joint 'f2_distal' <mimic joint=\"f2_prox\">: no such joint"},
    {"UrdfMimicCycle", "hand.urdf", "<axis xyz=\"0 0 -1\"/>",
     "<axis xyz=\"0 0 -1\"/><mimic joint=\"f2_spread\"/>",
     "hand\\.urdf: mimic cycle: f1_spread -> f2_spread -> f1_spread"},
    {"UrdfLowerAboveUpper", "hand.urdf",
     "<limit lower=\"0\" upper=\"2.5132741228718345\" effort=\"1\" "
     "velocity=\"1\"/>\n  </joint>\n\n"
     "  <link name=\"f3_proximal_link\">",
     "<limit lower=\"3\" upper=\"2.5132741228718345\" effort=\"1\" "
     "velocity=\"1\"/>\n  </joint>\n\n"
     "  <link name=\"f3_proximal_link\">",
     "hand\\.urdf: joint 'f3_proximal': <limit> lower 3 > upper 2\\.51327"},
    {"UrdfNotXml", "hand.urdf", "<robot name=\"barrett_bh8\">",
     "<robot name=\"barrett_bh8\"", "hand\\.urdf:[0-9]+: invalid XML: Error reading Attributes"},
    // TinyXML trusts a UTF-8 lead byte's length: cut short at the end, it read past the text.
    {"UrdfUtf8CutShortAtTheEnd", "hand.urdf", "</robot>\n", "</robot>\n<a>\xD3",
     "hand\\.urdf:[0-9]+: not UTF-8 text: byte 0xD3 does not begin a whole character at offset "
     "[0-9]+"},
    {"UrdfLatin1Comment", "hand.urdf", "<robot name=\"barrett_bh8\">",
     "<robot name=\"barrett_bh8\"><!-- caf\xE9 -->",
     "hand\\.urdf:21: not UTF-8 text: byte 0xE9 does not begin a whole character"},
    // urdfdom links parents and children with shared pointers: a loop leaked the model.
    {"UrdfJointFromALinkToItself", "hand.urdf",
     "<parent link=\"f1_knuckle\"/>\n    <child link=\"f1_proximal_link\"/>",
     "<parent link=\"f1_proximal_link\"/>\n    <child link=\"f1_proximal_link\"/>",
     "hand\\.urdf:50: joint 'f1_proximal': link 'f1_proximal_link' is its own ancestor; a "
     "hand's links form a tree"},
    {"UrdfLoopOfTwoJoints", "hand.urdf",
     "<parent link=\"palm\"/>\n    <child link=\"f1_knuckle\"/>",
     "<parent link=\"f1_proximal_link\"/>\n    <child link=\"f1_knuckle\"/>",
     "hand\\.urdf:50: joint 'f1_proximal': link 'f1_proximal_link' is its own ancestor"},
    {"UrdfLinkWithTwoParents", "hand.urdf",
     "<parent link=\"palm\"/>\n    <child link=\"f2_knuckle\"/>",
     "<parent link=\"palm\"/>\n    <child link=\"f1_knuckle\"/>",
     "hand\\.urdf:107: joint 'f2_spread': link 'f1_knuckle' is already the child of joint "
     "'f1_spread'; a hand's links form a tree"},
    {"UrdfMeshGeometry", "hand.urdf",
     "<geometry><cylinder radius=\"0.0445\" length=\"0.083\"/></geometry>",
     "<geometry><mesh filename=\"palm.stl\"/></geometry>",
     "hand\\.urdf: link 'palm' <collision> 1: <mesh> is not supported"},
    {"YamlDofNamesMissingJoint", "grasp.yaml",
     "{name: f2_flex, joint: f2_proximal}",
     "{name: f2_flex, joint: f2_knuckle_joint}",
     "grasp\\.yaml:[0-9]+: dofs\\[2\\]\\.joint: no joint 'f2_knuckle_joint' in "
     ".*hand\\.urdf"},
    {"YamlFingerNamesMissingLink", "grasp.yaml", "tip_link: f3_distal_link",
     "tip_link: f3_tip",
     "grasp\\.yaml:[0-9]+: fingers\\[2\\]\\.tip_link: no link 'f3_tip'"},
    {"YamlLinksNamesMissingLink", "grasp.yaml",
     "f2_knuckle:       {contact: false}",
     "f2_knuckle:       {contact: false}\n  f4_knuckle:       {contact: false}",
     "grasp\\.yaml:[0-9]+: links\\.f4_knuckle: no link 'f4_knuckle'"},
    {"YamlLinkNotListed", "grasp.yaml",
     "  f2_knuckle:       {contact: false}\n", "",
     "grasp\\.yaml:[0-9]+: links: link 'f2_knuckle' of .*hand\\.urdf is not "
     "listed"},
    {"YamlPreshapeOutsideLimits", "grasp.yaml",
     "hook:          {spread: 0, f1_flex: 1.5707963267948966",
     "hook:          {spread: 0, f1_flex: 2.6",
     "grasp\\.yaml:[0-9]+: preshapes\\.hook\\.f1_flex: value 2\\.6 outside the "
     "DOF's limits \\[0, 2\\.51327"},
    {"YamlPreshapeMissingDof", "grasp.yaml",
     "cylindrical:   {spread: 0, f1_flex: 0, f2_flex: 0, f3_flex: 0}",
     "cylindrical:   {spread: 0, f1_flex: 0, f2_flex: 0}",
     "grasp\\.yaml:[0-9]+: preshapes\\.cylindrical\\.f3_flex: missing required "
     "field 'f3_flex'"},
    {"YamlUnknownTopLevelField", "grasp.yaml", "breakaway: true",
     "breakaway: true\nbrakeaway: true",
     "grasp\\.yaml:[0-9]+: brakeaway: unknown field 'brakeaway' \\(expected "
     "one of: name, palm_frame"},
    {"YamlUnknownNestedField", "grasp.yaml",
     "{spread: 0, f1_flex: 0, f2_flex: 0, f3_flex: 0}",
     "{spread: 0, f1_flex: 0, f2_flex: 0, f3_flex: 0, f4_flex: 0}",
     "grasp\\.yaml:[0-9]+: preshapes\\.cylindrical\\.f4_flex: unknown field "
     "'f4_flex'"},
    {"YamlMissingField", "grasp.yaml", "name: barrett_bh8\n", "",
     "grasp\\.yaml:[0-9]+: name: missing required field 'name'"},
    {"YamlWrongType", "grasp.yaml", "breakaway: true", "breakaway: sometimes",
     "grasp\\.yaml:[0-9]+: breakaway: expected true or false; got 'sometimes'"},
    {"YamlNotANumber", "grasp.yaml", "p_LT: [0.055, 0, 0]}\n  - {name: f2",
     "p_LT: [0.055, zero, 0]}\n  - {name: f2",
     "grasp\\.yaml:[0-9]+: fingers\\[0\\]\\.p_LT\\[1\\]: expected a number; "
     "got 'zero'"},
    {"YamlSyntax", "grasp.yaml", "dofs:\n", "dofs: [\n",
     "grasp\\.yaml:[0-9]+: invalid YAML"},
    {"YamlDistalNotCoupled", "grasp.yaml", "distal_joint: f1_distal",
     "distal_joint: f2_distal",
     "grasp\\.yaml:[0-9]+: fingers\\[0\\]\\.distal_joint: joint 'f2_distal' "
     "must <mimic> the "
     "proximal joint 'f1_proximal'"},
    {"YamlJointWithoutDof", "grasp.yaml",
     "  - {name: f3_flex, joint: f3_proximal}", "",
     "grasp\\.yaml:[0-9]+: dofs: joint 'f3_proximal' of .*hand\\.urdf moves "
     "but is neither driven "
     "by a DOF nor a <mimic>"},
    {"YamlDofOnMimicJoint", "grasp.yaml", "{name: spread, joint: f1_spread}",
     "{name: spread, joint: f2_spread}",
     "grasp\\.yaml:[0-9]+: dofs\\[0\\]\\.joint: 'f2_spread' mimics "
     "'f1_spread'"},
    {"YamlUnknownMaterial", "grasp.yaml", "default: plastic", "default: glass",
     "grasp\\.yaml:[0-9]+: materials\\.default: material 'glass' is not in "
     "materials\\.options"},
    {"YamlPalmFrameNotRoot", "grasp.yaml", "  link: palm\n",
     "  link: f1_knuckle\n",
     "grasp\\.yaml:[0-9]+: palm_frame\\.link: must be the URDF root link "
     "'palm'"},
};

class MalformedHandTest : public ::testing::TestWithParam<BadCase> {};

TEST_P(MalformedHandTest, GivesAMessageNamingTheFileAndElement) {
  const BadCase& c = GetParam();
  HandDir dir(c.name);
  ASSERT_TRUE(dir.Edit(c.file, c.from, c.to));
  EXPECT_THROW_MESSAGE(HandModel::Load(dir.path()), c.message);
}

INSTANTIATE_TEST_SUITE_P(AllCases, MalformedHandTest,
                         ::testing::ValuesIn(kBadCases), [](const auto& info) {
                           return std::string(info.param.name);
                         });

TEST(HandModelTest, AUrdfIsUtf8TextWithoutNul) {
  // Whole characters of 2, 3 and 4 bytes load; a NUL is refused with its line.
  HandDir utf8("Utf8");
  ASSERT_TRUE(utf8.Edit("hand.urdf", "<robot name=\"barrett_bh8\">",
                        "<robot name=\"barrett_bh8\">"
                        "<!-- 90\xC2\xB0 \xE2\x86\x92 \xF0\x9F\xA4\x96 -->"));
  EXPECT_EQ(HandModel::Load(utf8.path()).name(), "barrett_bh8");
  HandDir nul("Nul");
  ASSERT_TRUE(nul.Edit("hand.urdf", "</robot>\n", std::string("</robot>\n\0\n", 11)));
  EXPECT_THROW_MESSAGE(HandModel::Load(nul.path()),
                       "hand\\.urdf:[0-9]+: not UTF-8 text: byte 0x00 \\(a NUL\\) at offset");
}

TEST(HandModelTest, MissingFilesAreNamed) {
  HandDir no_yaml("NoYaml");
  no_yaml.Remove("grasp.yaml");
  EXPECT_THROW_MESSAGE(HandModel::Load(no_yaml.path()),
                       "NoYaml/grasp\\.yaml: no such file");
  HandDir no_urdf("NoUrdf");
  no_urdf.Remove("hand.urdf");
  EXPECT_THROW_MESSAGE(HandModel::Load(no_urdf.path()),
                       "NoUrdf/hand\\.urdf: no such file");
  EXPECT_THROW_MESSAGE(HandModel::Load(no_urdf.path() + "/nowhere"),
                       "hand folder '.*NoUrdf/nowhere' does not exist");
  EXPECT_THROW_MESSAGE(HandModel::Load(kBarrettDir + "/hand.urdf"),
                       "is not a folder");
}

TEST(HandModelTest, LoadingTwiceGivesTheSameModel) {
  const HandModel a = Barrett(), b = Barrett();
  ASSERT_EQ(a.links().size(), b.links().size());
  for (size_t l = 0; l < a.links().size(); ++l) {
    EXPECT_EQ(a.links()[l].collision_L.vertices,
              b.links()[l].collision_L.vertices);
  }
}

}  // namespace
}  // namespace hand
