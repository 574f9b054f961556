#include "model/scene.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>

#include "model/atomic_file.h"
#include "model/mesh.h"
#include "model/pose.h"
#include "tests/common/test_util.h"

namespace model {
namespace {

namespace fs = std::filesystem;

// A fresh folder per test, so tests may run in parallel.
std::string TestDir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path dir =
      fs::path(::testing::TempDir()) / "scene_test" / info->test_suite_name() / info->name();
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir.string();
}

void WriteText(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

void WriteMesh(const std::string& path) {
  WriteFileAtomically(
      path, [](std::ostream& out) { WritePly(out, Tessellate(Cylinder(0.04, 0.1), 16)); }, true);
}

// The brief's example: line numbers matter to the malformed-file cases below.
const std::vector<std::string> kExample = {
    "units: m",                                           // 1
    "frame: world",                                       // 2
    "objects:",                                           // 3
    "  - name: mug",                                      // 4
    "    material: glass",                                // 5
    "    mesh: mug.ply",                                  // 6
    "    center_of_mass: [0, 0, 0.05]",                   // 7
    "    primitives:",                                    // 8
    "      - name: body",                                 // 9
    "        type: cylinder",                             // 10
    "        position: [0, 0, 0.05]",                     // 11
    "        orientation: [0, 0, 0, 1]",                  // 12
    "        radius: 0.04",                               // 13
    "        height: 0.10",                               // 14
    "        inliers: 1234",                              // 15
    "        rms: 0.0015",                                // 16
    "      - name: handle",                               // 17
    "        type: box",                                  // 18
    "        position: [0.05, 0, 0.05]",                  // 19
    "        orientation: [0, 0, 0.7071068, 0.7071068]",  // 20
    "        size: [0.02, 0.012, 0.06]",                  // 21
    "obstacles:",                                         // 22
    "  - name: table",                                    // 23
    "    primitives:",                                    // 24
    "      - {name: top, type: box, position: [0, 0, -0.01], orientation: [0, "
    "0, 0, 1], "
    "size: [1, 1, 0.02]}",  // 25
    "  - name: shelf",      // 26
    "    mesh: mug.ply",    // 27
};

// The example with some lines replaced (1-based line number -> new text, "" to
// blank it).
std::string Edited(const std::map<int, std::string>& edits) {
  std::ostringstream os;
  for (size_t i = 0; i < kExample.size(); ++i) {
    const auto it = edits.find(static_cast<int>(i) + 1);
    os << (it == edits.end() ? kExample[i] : it->second) << "\n";
  }
  return os.str();
}

TEST(SceneLoadTest, ReadsEveryFieldOfTheExample) {
  const std::string dir = TestDir();
  WriteMesh(dir + "/mug.ply");
  WriteText(dir + "/mug.yaml", Edited({}));
  const Scene s = LoadScene(dir + "/mug.yaml");
  EXPECT_EQ(s.frame, "world");
  EXPECT_EQ(s.source_path, dir + "/mug.yaml");
  ASSERT_EQ(s.objects.size(), 1u);
  const SceneObject& mug = s.objects[0];
  EXPECT_EQ(mug.name, "mug");
  EXPECT_EQ(mug.material, "glass");
  EXPECT_EQ(fs::path(mug.mesh_path), fs::absolute(dir + "/mug.ply").lexically_normal());
  ASSERT_TRUE(mug.center_of_mass_W.has_value());
  EXPECT_TRUE(testing_util::CompareMatrices(*mug.center_of_mass_W, Eigen::Vector3d(0, 0, 0.05), 0));
  ASSERT_EQ(mug.primitives.size(), 2u);
  const Primitive& body = mug.primitives[0];
  EXPECT_EQ(body.name, "body");
  ASSERT_TRUE(std::holds_alternative<Cylinder>(body.shape));
  EXPECT_EQ(std::get<Cylinder>(body.shape).radius(), 0.04);
  EXPECT_EQ(std::get<Cylinder>(body.shape).height(), 0.10);
  EXPECT_TRUE(testing_util::IsometryNear(body.X_WP, MakePose({0, 0, 0.05}, {0, 0, 0, 1}), 0, 0));
  EXPECT_EQ(body.inliers, 1234);
  EXPECT_EQ(body.rms, 0.0015);
  const Primitive& handle = mug.primitives[1];
  ASSERT_TRUE(std::holds_alternative<Box>(handle.shape));
  EXPECT_TRUE(testing_util::CompareMatrices(std::get<Box>(handle.shape).size(),
                                            Eigen::Vector3d(0.02, 0.012, 0.06), 0));
  // A quarter turn about z takes the box's +x to +y.
  constexpr double kRotTol = 1e-12;  // the quaternion is normalised from 7 digits
  EXPECT_TRUE(testing_util::CompareMatrices(handle.X_WP.linear() * Eigen::Vector3d::UnitX(),
                                            Eigen::Vector3d::UnitY(), kRotTol));
  EXPECT_FALSE(handle.inliers.has_value());
  EXPECT_FALSE(handle.rms.has_value());
  ASSERT_EQ(s.obstacles.size(), 2u);
  EXPECT_EQ(s.obstacles[0].name, "table");
  EXPECT_EQ(s.obstacles[0].material, "plastic");  // the default
  EXPECT_EQ(s.obstacles[0].primitives.size(), 1u);
  EXPECT_TRUE(s.obstacles[1].primitives.empty());
  EXPECT_EQ(s.obstacles[1].mesh_path, mug.mesh_path);
  EXPECT_EQ(FindObject(s, "mug"), &s.objects[0]);
  EXPECT_EQ(FindObject(s, "table"), nullptr);  // an obstacle, not an object
}

TEST(SceneLoadTest, OptionalFieldsTakeTheirDefaults) {
  const std::string dir = TestDir();
  WriteText(dir + "/ball.yaml",
            "objects:\n  - name: ball\n    primitives:\n      - {name: b, type: "
            "sphere, "
            "position: [0, 0, 0.03], orientation: [0, 0, 0, 1], radius: 0.03}\n");
  const Scene s = LoadScene(dir + "/ball.yaml");
  EXPECT_EQ(s.frame, "world");
  EXPECT_TRUE(s.obstacles.empty());
  ASSERT_EQ(s.objects.size(), 1u);
  EXPECT_EQ(s.objects[0].material, "plastic");
  EXPECT_TRUE(s.objects[0].mesh_path.empty());
  EXPECT_FALSE(s.objects[0].center_of_mass_W.has_value());
}

TEST(SceneLoadTest, MillimetresAreConvertedToMetres) {
  const std::string dir = TestDir();
  WriteMesh(dir + "/mug.ply");
  WriteText(dir + "/m.yaml", Edited({}));
  WriteText(dir + "/mm.yaml", Edited({{1, "units: mm"},
                                      {7, "    center_of_mass: [0, 0, 50]"},
                                      {11, "        position: [0, 0, 50]"},
                                      {13, "        radius: 40"},
                                      {14, "        height: 100"},
                                      {16, "        rms: 1.5"},
                                      {19, "        position: [50, 0, 50]"},
                                      {21, "        size: [20, 12, 60]"},
                                      {25,
                                       "      - {name: top, type: box, position: [0, 0, -10], "
                                       "orientation: [0, 0, 0, 1], size: [1000, 1000, 20]}"}}));
  const Scene m = LoadScene(dir + "/m.yaml");
  const Scene mm = LoadScene(dir + "/mm.yaml");
  constexpr double kTol = 0;  // whole (and half) millimetres / 1000 are the decimal in metres
  const SceneObject &a = m.objects[0], &b = mm.objects[0];
  EXPECT_TRUE(testing_util::CompareMatrices(*a.center_of_mass_W, *b.center_of_mass_W, kTol));
  for (size_t i = 0; i < a.primitives.size(); ++i) {
    constexpr double kRotTol = 1e-12;  // same quaternion; R1^T R2 is the identity to rounding
    EXPECT_TRUE(
        testing_util::IsometryNear(a.primitives[i].X_WP, b.primitives[i].X_WP, kTol, kRotTol));
  }
  EXPECT_NEAR(std::get<Cylinder>(b.primitives[0].shape).radius(), 0.04, kTol);
  EXPECT_NEAR(std::get<Cylinder>(b.primitives[0].shape).height(), 0.10, kTol);
  EXPECT_NEAR(*b.primitives[0].rms, 0.0015, kTol);
  EXPECT_EQ(b.primitives[0].inliers, 1234);  // a count, not a length
  EXPECT_TRUE(testing_util::CompareMatrices(std::get<Box>(b.primitives[1].shape).size(),
                                            Eigen::Vector3d(0.02, 0.012, 0.06), kTol));
  EXPECT_TRUE(
      testing_util::CompareMatrices(std::get<Box>(mm.obstacles[0].primitives[0].shape).size(),
                                    Eigen::Vector3d(1, 1, 0.02), kTol));
}

TEST(SceneLoadTest, SlightlyOffQuaternionIsNormalised) {
  const std::string dir = TestDir();
  WriteMesh(dir + "/mug.ply");
  WriteText(dir + "/mug.yaml", Edited({{12, "        orientation: [0, 0, 0, 1.0009]"}}));
  const Scene s = LoadScene(dir + "/mug.yaml");
  const Eigen::Matrix3d R = s.objects[0].primitives[0].X_WP.linear();
  constexpr double kOrthoTol = 1e-15;
  EXPECT_TRUE(testing_util::CompareMatrices(R, Eigen::Matrix3d::Identity(), kOrthoTol));
}

struct BadCase {
  std::string what;
  std::map<int, std::string> edits;
  std::string pattern;  // regex the message must contain
};

// A file past kMaxSceneFileBytes is refused before it is read or parsed (a sparse file: the
// size is what counts).
TEST(SceneLoadTest, OversizedFileIsRefusedBeforeParsing) {
  const std::string path = TestDir() + "/huge.yaml";
  WriteText(path, "units: m\n");
  fs::resize_file(path, kMaxSceneFileBytes + 1);
  EXPECT_THROW_MESSAGE(LoadScene(path), "huge.yaml: [0-9]+ bytes, more than a scene file may have");
}

TEST(SceneLoadTest, MalformedFilesNameFileLineAndField) {
  const std::string dir = TestDir();
  WriteMesh(dir + "/mug.ply");
  const std::string p0 = R"(objects\[0\]\.primitives\[0\]\.)";
  const std::string p1 = R"(objects\[0\]\.primitives\[1\]\.)";
  const std::vector<BadCase> cases = {
      {"the brief's example message",
       {{18, "        type: cylinder"}, {21, "        radius: -0.02"}},
       "^" + dir + R"(/mug\.yaml:21: )" + p1 + R"(radius: must be finite and > 0; got -0\.02$)"},
      {"unknown type",
       {{10, "        type: torus"}},
       R"(mug\.yaml:10: )" + p0 + "type: unknown type 'torus'; expected sphere, cylinder"},
      {"unknown primitive field",
       {{15, "        colour: red"}},
       R"(mug\.yaml:15: )" + p0 + "colour: unknown field; expected one of: name, type"},
      {"unknown object field",
       {{5, "    materials: glass"}},
       R"(mug\.yaml:5: objects\[0\]\.materials: unknown field)"},
      {"unknown top-level field", {{2, "frames: world"}}, R"(mug\.yaml:2: frames: unknown field)"},
      {"rests on nothing",
       {{7, "    rests_on: stool"}},
       R"(mug\.yaml:7: objects\[0\]\.rests_on: no object or obstacle is named 'stool')"},
      {"rests on itself",
       {{7, "    rests_on: mug"}},
       R"(mug\.yaml:7: objects\[0\]\.rests_on: an object cannot rest on itself)"},
      {"an obstacle resting",
       {{27, "    rests_on: table"}},
       R"(mug\.yaml:27: obstacles\[1\]\.rests_on: unknown field)"},
      {"field of another type",
       {{21, "        radius: 0.02"}},
       R"(mug\.yaml:21: )" + p1 + "radius: not a field of a box; expected size"},
      {"given twice",
       {{14, "        radius: 0.05"}},
       R"(mug\.yaml:14: )" + p0 + "radius: given twice"},
      {"negative size",
       {{14, "        height: -0.1"}},
       R"(mug\.yaml:14: )" + p0 + R"(height: must be finite and > 0; got -0\.1)"},
      {"zero size",
       {{13, "        radius: 0"}},
       R"(mug\.yaml:13: )" + p0 + "radius: must be finite and > 0; got 0"},
      {"infinite size",
       {{14, "        height: .inf"}},
       R"(mug\.yaml:14: )" + p0 + R"(height: must be finite and > 0; got \.inf)"},
      {"not-a-number size",
       {{21, "        size: [0.02, .nan, 0.06]"}},
       R"(mug\.yaml:21: )" + p1 + R"(size\[1\]: must be finite and > 0; got \.nan)"},
      {"non-finite position",
       {{11, "        position: [0, -.inf, 0.05]"}},
       R"(mug\.yaml:11: )" + p0 + R"(position\[1\]: must be finite; got '-\.inf')"},
      {"quaternion norm off",
       {{12, "        orientation: [0, 0, 0, 1.01]"}},
       R"(mug\.yaml:12: )" + p0 +
           R"(orientation: quaternion \[x, y, z, w\] must have norm 1 \(within 0\.001\); got )"
           R"(\[0, 0, 0, 1\.01\] of norm 1\.01)"},
      {"zero quaternion",
       {{12, "        orientation: [0, 0, 0, 0]"}},
       R"(mug\.yaml:12: )" + p0 + "orientation: quaternion .* of norm 0"},
      {"missing mesh file",
       {{6, "    mesh: meshes/nothere.ply"}},
       R"(mug\.yaml:6: objects\[0\]\.mesh: mesh file not found: .*/meshes/nothere\.ply)"},
      {"missing shape field",
       {{13, ""}},
       R"(mug\.yaml:9: )" + p0 + R"(radius: missing \(required for a cylinder\))"},
      {"missing type", {{10, ""}}, R"(mug\.yaml:9: )" + p0 + R"(type: missing \(required\))"},
      {"missing name",
       {{17, "      - type: box"}, {18, ""}},
       R"(mug\.yaml:17: )" + p1 + R"(name: missing \(required\))"},
      {"missing position",
       {{19, ""}},
       R"(mug\.yaml:17: )" + p1 + R"(position: missing \(required\))"},
      {"missing object name",
       {{4, "  -"}, {5, "    material: glass"}},
       R"(mug\.yaml:5: objects\[0\]\.name: missing \(required\))"},
      {"missing primitives",
       {{8, ""},
        {9, ""},
        {10, ""},
        {11, ""},
        {12, ""},
        {13, ""},
        {14, ""},
        {15, ""},
        {16, ""},
        {17, ""},
        {18, ""},
        {19, ""},
        {20, ""},
        {21, ""}},
       R"(mug\.yaml:4: objects\[0\]\.primitives: missing \(required\))"},
      {"empty primitives",
       {{8, "    primitives: []"},
        {9, ""},
        {10, ""},
        {11, ""},
        {12, ""},
        {13, ""},
        {14, ""},
        {15, ""},
        {16, ""},
        {17, ""},
        {18, ""},
        {19, ""},
        {20, ""},
        {21, ""}},
       R"(mug\.yaml:8: objects\[0\]\.primitives: must list at least one primitive)"},
      {"misspelt objects", {{3, "objectz:"}}, R"(mug\.yaml:3: objectz: unknown field)"},
      {"short vector",
       {{11, "        position: [0, 0]"}},
       R"(mug\.yaml:11: )" + p0 + "position: must be a list of 3 numbers; got a list of 2"},
      {"long quaternion",
       {{12, "        orientation: [0, 0, 0, 1, 0]"}},
       R"(mug\.yaml:12: )" + p0 + "orientation: must be a list of 4 numbers; got a list of 5"},
      {"scalar for a vector",
       {{7, "    center_of_mass: 0.05"}},
       R"(mug\.yaml:7: objects\[0\]\.center_of_mass: must be a list of 3 numbers; got '0\.05')"},
      {"non-numeric size",
       {{13, "        radius: forty"}},
       R"(mug\.yaml:13: )" + p0 + "radius: must be a number; got 'forty'"},
      {"non-numeric element",
       {{11, "        position: [0, zero, 0.05]"}},
       R"(mug\.yaml:11: )" + p0 + R"(position\[1\]: must be a number; got 'zero')"},
      {"number with junk",
       {{13, "        radius: 0.04m"}},
       R"(mug\.yaml:13: )" + p0 + "radius: must be a number; got '0.04m'"},
      {"fractional inliers",
       {{15, "        inliers: 12.5"}},
       R"(mug\.yaml:15: )" + p0 + R"(inliers: must be a whole number; got '12\.5')"},
      {"negative inliers",
       {{15, "        inliers: -3"}},
       R"(mug\.yaml:15: )" + p0 + "inliers: must be >= 0; got -3"},
      {"negative rms",
       {{16, "        rms: -0.001"}},
       R"(mug\.yaml:16: )" + p0 + R"(rms: must be finite and >= 0; got -0\.001)"},
      {"bad units", {{1, "units: cm"}}, R"(mug\.yaml:1: units: must be m or mm; got 'cm')"},
      {"empty name",
       {{4, "  - name: ''"}},
       R"(mug\.yaml:4: objects\[0\]\.name: must be a non-empty string; got '')"},
      {"repeated primitive name",
       {{17, "      - name: body"}},
       R"(mug\.yaml:17: )" + p1 + "name: 'body' is already the name of primitives\\[0\\]"},
      {"repeated object name",
       {{26, "  - name: table"}},
       R"(mug\.yaml:26: obstacles\[1\]\.name: 'table' is already the name of obstacles\[0\])"},
      {"obstacle with nothing",
       {{27, "    material: wood"}},
       R"(mug\.yaml:26: obstacles\[1\]\.primitives: missing \(an obstacle needs primitives or )"
       R"(a mesh\))"},
      {"center of mass on an obstacle",
       {{27, "    center_of_mass: [0, 0, 0]"}},
       R"(mug\.yaml:27: obstacles\[1\]\.center_of_mass: unknown field)"},
      {"objects not a list",
       {{3, "objects: {name: mug}"},
        {4, ""},
        {5, ""},
        {6, ""},
        {7, ""},
        {8, ""},
        {9, ""},
        {10, ""},
        {11, ""},
        {12, ""},
        {13, ""},
        {14, ""},
        {15, ""},
        {16, ""},
        {17, ""},
        {18, ""},
        {19, ""},
        {20, ""},
        {21, ""}},
       R"(mug\.yaml:3: objects: must be a list; got a map)"},
      {"primitive not a map",
       {{9, "      - body"}, {10, ""}, {11, ""}, {12, ""}, {13, ""}, {14, ""}, {15, ""}, {16, ""}},
       R"(mug\.yaml:9: objects\[0\]\.primitives\[0\]: must be a map of fields)"},
      {"garbled YAML", {{11, "        position: [0, 0, 0.05"}}, R"(mug\.yaml:\d+: invalid YAML: )"},
      {"bad indentation", {{13, "       radius: 0.04"}}, R"(mug\.yaml:13: invalid YAML: )"},
  };
  for (const BadCase& c : cases) {
    SCOPED_TRACE(c.what);
    WriteText(dir + "/mug.yaml", Edited(c.edits));
    EXPECT_THROW_MESSAGE(LoadScene(dir + "/mug.yaml"), c.pattern);
  }
}

TEST(SceneLoadTest, MissingEmptyOrNonMapFilesNameTheFile) {
  const std::string dir = TestDir();
  EXPECT_THROW_MESSAGE(LoadScene(dir + "/none.yaml"),
                       R"(none\.yaml: cannot open scene file \(no such file\))");
  EXPECT_THROW_MESSAGE(LoadScene(dir), R"(: cannot open scene file \(not a regular file\))");
  WriteText(dir + "/empty.yaml", "");
  EXPECT_THROW_MESSAGE(LoadScene(dir + "/empty.yaml"),
                       R"(empty\.yaml: must be a map of fields \(units, frame, objects, )"
                       R"(obstacles, arm\); got nothing)");
  WriteText(dir + "/list.yaml", "- a\n- b\n");
  EXPECT_THROW_MESSAGE(LoadScene(dir + "/list.yaml"), R"(list\.yaml:1: must be a map of fields)");
  WriteText(dir + "/noobjects.yaml", "units: m\nframe: sensor\n");
  EXPECT_THROW_MESSAGE(LoadScene(dir + "/noobjects.yaml"),
                       R"(noobjects\.yaml:1: objects: missing \(required\))");
}

// A scene that uses every field, with random poses.
Scene RichScene(const std::string& mesh_path) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  auto pose = [&]() {
    const Eigen::Quaterniond q = Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized();
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = q.toRotationMatrix();
    X.translation() = Eigen::Vector3d(u(rng), u(rng), u(rng)) * 0.3;
    return X;
  };
  Scene s;
  s.frame = "sensor";
  SceneObject a;
  a.name = "thing #1";  // needs quoting in YAML
  a.material = "glass";
  a.mesh_path = mesh_path;
  a.center_of_mass_W = Eigen::Vector3d(0.1, -0.2, 1.0 / 3.0);
  a.primitives.push_back({"s", Sphere(0.031), pose(), 812, 0.00123});
  a.primitives.push_back({"c", Cylinder(0.04, 0.1), pose(), std::nullopt, 0.0});
  a.primitives.push_back({"k", Cone(0.05, 0.07), pose(), 0, std::nullopt});
  a.primitives.push_back({"b", Box(0.1, 0.2, 1e-3 / 3), pose(), std::nullopt, std::nullopt});
  SceneObject b;
  b.name = "123";  // looks like a number
  b.primitives.push_back({"yes", Box(0.01, 0.02, 0.03), pose(), std::nullopt, std::nullopt});
  b.rests_on = "thing #1";  // stands on the first
  s.objects = {a, b};
  SceneObject table;
  table.name = "table";
  table.material = "wood";
  table.primitives.push_back({"top", Box(1, 2, 0.02), pose(), std::nullopt, std::nullopt});
  SceneObject shelf;
  shelf.name = "shelf";
  shelf.mesh_path = mesh_path;
  s.obstacles = {table, shelf};
  return s;
}

void ExpectSameScene(const Scene& a, const Scene& b) {
  constexpr double kRotTol = 1e-14;  // rotation -> quaternion -> rotation loses a few ulps
  EXPECT_EQ(a.frame, b.frame);
  ASSERT_EQ(a.objects.size(), b.objects.size());
  ASSERT_EQ(a.obstacles.size(), b.obstacles.size());
  for (int pass = 0; pass < 2; ++pass) {
    const auto& la = pass == 0 ? a.objects : a.obstacles;
    const auto& lb = pass == 0 ? b.objects : b.obstacles;
    for (size_t i = 0; i < la.size(); ++i) {
      const SceneObject &x = la[i], &y = lb[i];
      SCOPED_TRACE(x.name);
      EXPECT_EQ(x.name, y.name);
      EXPECT_EQ(x.material, y.material);
      EXPECT_EQ(x.mesh_path, y.mesh_path);
      EXPECT_EQ(x.rests_on, y.rests_on);
      ASSERT_EQ(x.center_of_mass_W.has_value(), y.center_of_mass_W.has_value());
      if (x.center_of_mass_W) {
        EXPECT_EQ(*x.center_of_mass_W, *y.center_of_mass_W);
      }
      ASSERT_EQ(x.primitives.size(), y.primitives.size());
      for (size_t k = 0; k < x.primitives.size(); ++k) {
        const Primitive &p = x.primitives[k], &q = y.primitives[k];
        EXPECT_EQ(p.name, q.name);
        EXPECT_EQ(ToString(p.shape), ToString(q.shape));  // 17 digits: exact
        EXPECT_EQ(p.X_WP.translation(), q.X_WP.translation());
        EXPECT_TRUE(testing_util::CompareMatrices(p.X_WP.linear(), q.X_WP.linear(), kRotTol));
        EXPECT_EQ(p.inliers, q.inliers);
        EXPECT_EQ(p.rms, q.rms);
      }
    }
  }
}

TEST(SceneWriteTest, WriteThenLoadRoundTrips) {
  const std::string dir = TestDir();
  fs::create_directories(dir + "/meshes");
  fs::create_directories(dir + "/scenes");
  WriteMesh(dir + "/meshes/thing.ply");
  const Scene s = RichScene(fs::absolute(dir + "/meshes/thing.ply").lexically_normal().string());
  const std::string path = dir + "/scenes/rich.yaml";
  WriteScene(s, path);
  const Scene r = LoadScene(path);
  ExpectSameScene(s, r);
  std::ifstream in(path);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("units: m\n"), std::string::npos) << text;
  EXPECT_NE(text.find("mesh: ../meshes/thing.ply\n"), std::string::npos) << text;  // relative
  // And again: the loaded scene writes out and loads back as itself.
  WriteScene(r, dir + "/again.yaml");
  ExpectSameScene(r, LoadScene(dir + "/again.yaml"));
}

TEST(SceneWriteTest, MillimetreFileIsWrittenInMetres) {
  const std::string dir = TestDir();
  WriteMesh(dir + "/mug.ply");
  WriteText(dir + "/mm.yaml",
            "units: mm\nobjects:\n  - name: ball\n    primitives:\n      - {name: b, "
            "type: sphere, "
            "position: [0, 0, 30], orientation: [0, 0, 0, 1], radius: 30, rms: 2}\n");
  const Scene mm = LoadScene(dir + "/mm.yaml");
  const std::string text = SceneToYaml(mm);
  EXPECT_NE(text.find("units: m\n"), std::string::npos) << text;
  EXPECT_NE(text.find("radius: 0.03\n"), std::string::npos) << text;
  EXPECT_NE(text.find("position: [0, 0, 0.03]"), std::string::npos) << text;
  EXPECT_NE(text.find("rms: 0.002\n"), std::string::npos) << text;
}

TEST(SceneWriteTest, SceneThatWouldNotLoadBackThrowsAndWritesNothing) {
  const std::string dir = TestDir();
  const Scene good = RichScene("/data/thing.ply");  // the writer does not open meshes
  const std::string path = dir + "/bad.yaml";
  struct Case {
    std::string what;
    std::function<void(Scene*)> spoil;
    std::string pattern;
  };
  const std::vector<Case> cases = {
      {"repeated name", [](Scene* s) { s->obstacles[0].name = s->objects[0].name; },
       "obstacles\\[0\\]: name 'thing #1' is used twice"},
      {"empty name", [](Scene* s) { s->objects[1].name = ""; }, "objects\\[1\\]: name is empty"},
      {"no primitives", [](Scene* s) { s->objects[1].primitives.clear(); },
       "objects\\[1\\] '123': has no primitives"},
      {"empty obstacle", [](Scene* s) { s->obstacles[1].mesh_path = ""; },
       "obstacles\\[1\\] 'shelf': has neither primitives nor mesh"},
      {"repeated primitive", [](Scene* s) { s->objects[0].primitives[1].name = "s"; },
       "primitives\\[1\\]: name 's' is used twice"},
      {"not a rotation", [](Scene* s) { s->objects[0].primitives[0].X_WP.linear() *= 1.1; },
       "primitives\\[0\\]: pose is not a finite rigid transform"},
      {"non-finite position",
       [](Scene* s) { s->objects[0].primitives[0].X_WP.translation().x() = std::nan(""); },
       "primitives\\[0\\]: pose is not a finite rigid transform"},
      {"negative rms", [](Scene* s) { s->objects[0].primitives[0].rms = -1e-3; },
       "rms must be finite and >= 0"},
      {"negative inliers", [](Scene* s) { s->objects[0].primitives[0].inliers = -1; },
       "inliers < 0"},
      {"obstacle with centre of mass",
       [](Scene* s) { s->obstacles[0].center_of_mass_W = Eigen::Vector3d::Zero(); },
       "an obstacle has no center_of_mass"},
      {"empty frame", [](Scene* s) { s->frame = ""; }, "frame: is empty"},
      {"resting on nothing", [](Scene* s) { s->objects[1].rests_on = "floor"; },
       "objects\\[1\\] '123': rests_on 'floor', which is no object or obstacle"},
      {"resting on itself", [](Scene* s) { s->objects[1].rests_on = "123"; },
       "objects\\[1\\] '123': rests_on itself"},
      {"obstacle resting", [](Scene* s) { s->obstacles[0].rests_on = "123"; },
       "obstacles\\[0\\] 'table': an obstacle has no rests_on"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.what);
    Scene s = good;
    c.spoil(&s);
    EXPECT_THROW_MESSAGE(WriteScene(s, path), "^SceneToYaml: .*" + c.pattern);
    EXPECT_FALSE(fs::exists(path));
  }
}

TEST(VolumeCentroidTest, WeighsPrimitivesByVolume) {
  SceneObject o;
  o.name = "o";
  // A 1x1x1 box at x = 0 and a 2x1x1 box at x = 3: (1 * 0 + 2 * 3) / 3 = 2.
  o.primitives.push_back({"a", Box(1, 1, 1), Eigen::Isometry3d::Identity(), {}, {}});
  o.primitives.push_back({"b", Box(2, 1, 1), MakePose({3, 0, 0}, {0, 0, 0, 1}), {}, {}});
  constexpr double kTol = 1e-15;
  EXPECT_TRUE(testing_util::CompareMatrices(VolumeCentroid(o), Eigen::Vector3d(2, 0, 0), kTol));
  EXPECT_TRUE(testing_util::CompareMatrices(CenterOfMass(o), Eigen::Vector3d(2, 0, 0), kTol));
  o.center_of_mass_W = Eigen::Vector3d(1, 1, 1);
  EXPECT_EQ(CenterOfMass(o), Eigen::Vector3d(1, 1, 1));
  // A cone's centroid is h/4 below its centre (toward the base); a half turn
  // about x puts the base on top, so the centroid is h/4 = 0.05 above the
  // centre.
  SceneObject cone;
  cone.name = "cone";
  cone.primitives.push_back({"k", Cone(0.05, 0.2), MakePose({0, 0, 1}, {1, 0, 0, 0}), {}, {}});
  EXPECT_TRUE(
      testing_util::CompareMatrices(VolumeCentroid(cone), Eigen::Vector3d(0, 0, 1.05), kTol));
  SceneObject empty;
  empty.name = "empty";
  EXPECT_THROW_MESSAGE(VolumeCentroid(empty), "object 'empty' has no primitives");
}

TEST(PrimitiveTest, ToStringNamesShapePoseAndFit) {
  const Primitive p{"body", Cylinder(0.04, 0.1), MakePose({0, 0, 0.05}, {0, 0, 0, 1}), 12, 0.5};
  EXPECT_EQ(ToString(p),
            "body: Cylinder(radius=0.040000000000000001, "
            "height=0.10000000000000001) at "
            "p=[0, 0, 0.050000000000000003] q=[0, 0, 0, 1] inliers=12 rms=0.5");
}

}  // namespace
}  // namespace model

namespace model {
namespace {

TEST(SceneArmTest, ArmBlockIsReadInMetresAndWrittenBack) {
  const std::string dir = TestDir();
  WriteText(dir + "/world.yaml",
            "units: mm\nobjects:\n  - {name: can, primitives: [{name: body, type: cylinder, "
            "position: [0, 0, 50], orientation: [0, 0, 0, 1], radius: 30, height: 100}]}\n"
            "arm: {model: puma560, base: {position: [600, 0, 0], orientation: [0, 0, 1, 0]},\n"
            "      tool: {position: [0, 0, 10], orientation: [0, 0, 0, 1]}}\n");
  const Scene s = LoadScene(dir + "/world.yaml");
  ASSERT_TRUE(s.arm.has_value());
  EXPECT_EQ(s.arm->model, "puma560");
  EXPECT_TRUE(
      testing_util::CompareMatrices(s.arm->X_WB.translation(), Eigen::Vector3d(0.6, 0, 0), 0));
  EXPECT_TRUE(testing_util::CompareMatrices(
      s.arm->X_WB.linear(), Eigen::Vector3d(-1, -1, 1).asDiagonal().toDenseMatrix(), 1e-15));
  EXPECT_TRUE(
      testing_util::CompareMatrices(s.arm->X_FH.translation(), Eigen::Vector3d(0, 0, 0.01), 0));
  WriteScene(s, dir + "/again.yaml");
  const Scene r = LoadScene(dir + "/again.yaml");
  ASSERT_TRUE(r.arm.has_value());
  EXPECT_EQ(r.arm->model, "puma560");
  EXPECT_TRUE(testing_util::IsometryNear(r.arm->X_WB, s.arm->X_WB, 0, 1e-15));
  EXPECT_TRUE(testing_util::IsometryNear(r.arm->X_FH, s.arm->X_FH, 0, 1e-15));
  EXPECT_FALSE(LoadScene(dir + "/again.yaml").arm->model.empty());
}

TEST(SceneArmTest, BadArmBlocksNameTheField) {
  const std::string dir = TestDir();
  const std::string objects =
      "objects:\n  - {name: can, primitives: [{name: body, type: sphere, position: [0, 0, 0], "
      "orientation: [0, 0, 0, 1], radius: 0.03}]}\n";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"arm: {base: {position: [0, 0, 0], orientation: [0, 0, 0, 1]}, tool: {position: [0, 0, 0], "
       "orientation: [0, 0, 0, 1]}}",
       R"(:3: arm\.model: missing)"},
      {"arm: {model: puma560, base: {position: [0, 0], orientation: [0, 0, 0, 1]}, tool: "
       "{position: [0, 0, 0], orientation: [0, 0, 0, 1]}}",
       R"(arm\.base\.position: must be a list of 3 numbers)"},
      {"arm: {model: puma560, base: {position: [0, 0, 0], orientation: [0, 0, 0, 2]}, tool: "
       "{position: [0, 0, 0], orientation: [0, 0, 0, 1]}}",
       R"(arm\.base\.orientation: quaternion)"},
      {"arm: {model: puma560, base: {position: [0, 0, 0], orientation: [0, 0, 0, 1]}}",
       R"(arm\.tool: missing)"},
      {"arm: {model: puma560, reach: 1, base: {position: [0, 0, 0], orientation: [0, 0, 0, 1]}, "
       "tool: {position: [0, 0, 0], orientation: [0, 0, 0, 1]}}",
       R"(arm\.reach: unknown field)"},
  };
  for (const auto& [arm, pattern] : cases) {
    WriteText(dir + "/w.yaml", objects + arm + "\n");
    EXPECT_THROW_MESSAGE(LoadScene(dir + "/w.yaml"), pattern);
  }
}

}  // namespace
}  // namespace model
