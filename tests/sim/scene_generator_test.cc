// The scene generator: physical placement (resting on the table, footprints apart), graspable
// sizes, visibility, the camera's range, the clutter, the truth's frame, determinism, options.

#include "sim/scene_generator.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <map>

#include "model/scene.h"
#include "tests/common/test_util.h"
#include "tests/sim/sim_test_util.h"

namespace sim {
namespace {

constexpr double kOnTable = 1e-9;  // the spec's resting tolerance
constexpr int kSeeds = 40;

GeneratorOptions NoNoise() {
  GeneratorOptions o;
  o.noise.enabled = false;
  return o;
}

std::vector<GeneratedScene> Scenes(const GeneratorOptions& o, int count) {
  std::vector<GeneratedScene> out;
  for (int s = 0; s < count; ++s) out.push_back(GenerateScene(o, 1000 + s));
  return out;
}

// The truth in the table frame T, where the table top is z = 0.
model::SceneObject InT(const GeneratedScene& g, const model::SceneObject& o_C) {
  return sim_test::Moved(g.X_TC, o_C);
}

TEST(GenerateSceneTest, ObjectsRestOnTheTable) {
  for (const auto& g : Scenes(NoNoise(), kSeeds)) {
    for (const auto& o : g.truth_C.objects) {
      const model::SceneObject t = InT(g, o);
      EXPECT_NEAR(sim_test::LowestZ(t), 0, kOnTable) << g.message << "\n" << model::ToString(t);
    }
    // The table's top face is z = 0 too.
    const model::SceneObject table = InT(g, g.truth_C.obstacles.at(0));
    ASSERT_EQ(table.name, "table");
    const auto& top = table.primitives.at(0);
    EXPECT_NEAR(sim_test::LowestZ(top) + std::get<model::Box>(top.shape).size().z(), 0, kOnTable);
  }
}

// Projections on the table of the true surfaces (mesh vertices lie on them) keep min_gap apart,
// between any two of the objects and clutter items.
TEST(GenerateSceneTest, FootprintsKeepTheGap) {
  const GeneratorOptions o = NoNoise();
  double closest = 1;
  for (const auto& g : Scenes(o, kSeeds)) {
    std::vector<std::vector<Eigen::Vector2d>> prints;
    for (const auto* list : {&g.truth_C.objects, &g.truth_C.obstacles}) {
      for (const auto& e : *list) {
        if (e.name == "table") continue;
        std::vector<Eigen::Vector2d> xy;
        for (const auto& v : model::PrimitivesMesh(InT(g, e), 32).vertices)
          xy.push_back(v.head<2>());
        prints.push_back(xy);
      }
    }
    for (size_t a = 0; a < prints.size(); ++a) {
      for (size_t b = a + 1; b < prints.size(); ++b) {
        double d = 1e9;
        for (const auto& p : prints[a])
          for (const auto& q : prints[b]) d = std::min(d, (p - q).norm());
        EXPECT_GE(d, o.min_gap - 1e-9) << g.message;
        closest = std::min(closest, d);
      }
    }
  }
  std::cout << "closest footprints over " << kSeeds << " scenes: " << closest << " m\n";
}

TEST(GenerateSceneTest, SizesAreGraspableByABarrettHand) {
  for (const auto& g : Scenes(NoNoise(), kSeeds)) {
    ASSERT_EQ(g.kinds.size(), g.truth_C.objects.size());
    for (size_t i = 0; i < g.kinds.size(); ++i) {
      const auto& o = g.truth_C.objects[i];
      for (const auto& p : o.primitives) {
        if (const auto* s = std::get_if<model::Sphere>(&p.shape)) {
          EXPECT_TRUE(s->radius() >= 0.02 && s->radius() <= 0.05) << model::ToString(o);
        } else if (const auto* c = std::get_if<model::Cylinder>(&p.shape)) {
          if (p.name == "neck") continue;  // a flask's neck
          EXPECT_TRUE(c->radius() >= 0.02 && c->radius() <= 0.05) << model::ToString(o);
          EXPECT_TRUE(c->height() >= 0.05 && c->height() <= 0.2) << model::ToString(o);
        } else if (const auto* k = std::get_if<model::Cone>(&p.shape)) {
          EXPECT_TRUE(k->radius() >= 0.02 && k->radius() <= 0.052) << model::ToString(o);
          EXPECT_TRUE(k->height() >= 0.05 && k->height() <= 0.2) << model::ToString(o);
        } else if (const auto* b = std::get_if<model::Box>(&p.shape)) {
          if (p.name == "handle") continue;
          EXPECT_TRUE(b->size().minCoeff() >= 0.03 && b->size().maxCoeff() <= 0.15)
              << model::ToString(o);
        }
      }
      // Whole object: at most 20 cm tall.
      const model::SceneObject t = InT(g, o);
      double top = -1;
      for (const auto& v : model::PrimitivesMesh(t, 32).vertices) top = std::max(top, v.z());
      EXPECT_LE(top, 0.2 + 1e-9) << model::ToString(o);
    }
  }
}

// Every object shows at least min_visible_pixels in the image, counted again from the labels.
TEST(GenerateSceneTest, EveryObjectIsVisible) {
  const GeneratorOptions o = NoNoise();
  int fewest = 1 << 30;
  for (const auto& g : Scenes(o, kSeeds)) {
    std::vector<int> count(g.truth_C.objects.size(), 0);
    for (int l : g.cloud.labels)
      if (l >= 0 && l < static_cast<int>(count.size())) ++count[l];
    EXPECT_EQ(count, g.visible_pixels);
    for (int c : count) {
      EXPECT_GE(c, o.min_visible_pixels) << g.message;
      fewest = std::min(fewest, c);
    }
  }
  std::cout << "fewest visible pixels of an object over " << kSeeds << " scenes: " << fewest
            << "\n";
}

TEST(GenerateSceneTest, CameraIsWithinTheRequestedRange) {
  const GeneratorOptions o;
  for (int s = 0; s < kSeeds; ++s) {
    const GeneratedScene g = GenerateScene(o, 2000 + s);
    const Eigen::Vector3d z = g.X_TC.linear().col(2), x = g.X_TC.linear().col(0);
    const Eigen::Vector3d p = g.X_TC.translation();
    const double elevation = std::asin(-z.z());
    EXPECT_GE(elevation, o.min_elevation - 1e-9);
    EXPECT_LE(elevation, o.max_elevation + 1e-9);
    const double distance = p.z() / -z.z();  // along the optical axis to the table top
    EXPECT_GE(distance, o.min_distance - 1e-9);
    EXPECT_LE(distance, o.max_distance + 1e-9);
    EXPECT_NEAR(x.z(), 0, 1e-12);  // no roll: image rows are level
    const Eigen::Vector3d target = p + distance * z;
    EXPECT_LT(target.head<2>().norm(), 0.08);  // the table centre region
    EXPECT_LT(p.x(), 0);                       // the camera is on the table's front (-x) side
  }
}

// The clutter is not graspable: a box with a side over 0.4 m at the back edge, and an item lower
// than 5 mm lying on the table; without clutter only the table.
TEST(GenerateSceneTest, ClutterIsLargeOrFlat) {
  int large = 0, flat = 0;
  for (const auto& g : Scenes(NoNoise(), kSeeds)) {
    for (const auto& e : g.truth_C.obstacles) {
      const model::SceneObject t = InT(g, e);
      const auto& size = std::get<model::Box>(t.primitives.at(0).shape).size();
      if (e.name == "large_box") {
        ++large;
        EXPECT_GT(size.maxCoeff(), 0.4);
        EXPECT_NEAR(sim_test::LowestZ(t), 0, kOnTable);
      } else if (e.name == "flat_item") {
        ++flat;
        EXPECT_NEAR(sim_test::LowestZ(t), 0, kOnTable);
        EXPECT_LT(sim_test::LowestZ(t) + size.z(), 0.005);
      } else {
        EXPECT_EQ(e.name, "table");
      }
    }
  }
  EXPECT_GT(large, kSeeds * 3 / 4);
  EXPECT_GT(flat, kSeeds * 3 / 4);
  GeneratorOptions o = NoNoise();
  o.clutter = false;
  const GeneratedScene g = GenerateScene(o, 5);
  ASSERT_EQ(g.truth_C.obstacles.size(), 1u);
  EXPECT_EQ(g.truth_C.obstacles[0].name, "table");
}

// Each kind alone gives its primitives in its resting pose.
TEST(GenerateSceneTest, EachKindHasItsPrimitivesAndPose) {
  const std::map<std::string, std::vector<std::string>> types = {
      {"sphere", {"sphere"}},           {"cylinder", {"cylinder"}},
      {"lying_cylinder", {"cylinder"}}, {"cone", {"cone"}},
      {"lying_cone", {"cone"}},         {"box", {"box"}},
      {"mug", {"cylinder", "box"}},     {"flask", {"cone", "cylinder"}}};
  for (const auto& kind : ObjectKinds()) {
    GeneratorOptions o = NoNoise();
    o.kinds = {kind};
    o.min_objects = o.max_objects = 2;
    for (int s = 0; s < 4; ++s) {
      const GeneratedScene g = GenerateScene(o, 300 + s);
      ASSERT_EQ(g.truth_C.objects.size(), 2u) << kind;
      for (const auto& obj : g.truth_C.objects) {
        EXPECT_EQ(obj.name.rfind(kind + "_", 0), 0u) << obj.name;
        std::vector<std::string> got;
        for (const auto& p : obj.primitives) got.push_back(model::TypeName(p.shape));
        EXPECT_EQ(got, types.at(kind)) << kind;
        const double axis_z = InT(g, obj).primitives[0].X_WP.linear()(2, 2);
        if (kind == "cylinder" || kind == "cone" || kind == "mug" || kind == "flask") {
          EXPECT_NEAR(axis_z, 1, 1e-12) << kind;  // upright
        } else if (kind == "lying_cylinder") {
          EXPECT_NEAR(axis_z, 0, 1e-12);
        } else if (kind == "lying_cone") {
          const auto& k = std::get<model::Cone>(obj.primitives[0].shape);
          // The axis points down to the apex at the half angle.
          EXPECT_NEAR(std::asin(-axis_z), std::atan2(k.radius(), k.height()), 1e-9);
        }
      }
    }
  }
}

// Rendering the truth from the origin of C gives the generated cloud back: the truth is posed
// in the sensor frame.
TEST(GenerateSceneTest, TruthRendersToTheCloudInTheSensorFrame) {
  constexpr double kDepthTol = 1e-6;
  const GeneratorOptions o = NoNoise();
  for (int s = 0; s < 5; ++s) {
    const GeneratedScene g = GenerateScene(o, 70 + s);
    EXPECT_EQ(g.truth_C.frame, "sensor");
    const OrganizedCloud c =
        RenderDepth(g.truth_C, Eigen::Isometry3d::Identity(), o.intrinsics, o.noise, 0);
    int differ = 0;
    for (size_t i = 0; i < c.points.size(); ++i) {
      if (c.labels[i] != g.cloud.labels[i]) {
        ++differ;  // a ray grazing an edge, within rounding
      } else if (c.labels[i] != kNoHit) {
        ASSERT_NEAR(c.points[i].z(), g.cloud.points[i].z(), kDepthTol);
      }
    }
    EXPECT_LE(differ, 10) << g.message;
  }
}

// With noise, residuals against the noise-free depths of the same scene are N(0, sigma(z)):
// normalized by sigma(z) their standard deviation is 1 (outliers, beyond 6 sigma, left out).
TEST(GenerateSceneTest, NoisyCloudsFollowTheNoiseModel) {
  const GeneratorOptions quiet = NoNoise();
  const GeneratorOptions noisy;
  double sum2 = 0;
  int n = 0, outliers = 0, valid = 0;
  for (int s = 0; s < 3; ++s) {
    const GeneratedScene a = GenerateScene(quiet, 500 + s), b = GenerateScene(noisy, 500 + s);
    ASSERT_EQ(a.cloud.labels, b.cloud.labels);  // the same scene, only the depths move
    for (size_t i = 0; i < a.cloud.points.size(); ++i) {
      if (a.cloud.labels[i] == kNoHit) continue;
      ++valid;
      const double z = a.cloud.points[i].z();
      const double e = (b.cloud.points[i].z() - z) / noisy.noise.Sigma(z);
      if (std::abs(e) > 6) {
        ++outliers;
        continue;
      }
      sum2 += e * e;
      ++n;
    }
  }
  EXPECT_NEAR(std::sqrt(sum2 / n), 1.0, 0.03);
  EXPECT_NEAR(static_cast<double>(outliers) / valid, noisy.noise.outlier_fraction, 0.001);
}

TEST(GenerateSceneTest, SameSeedSameSceneOtherSeedDiffers) {
  const GeneratorOptions o;
  const GeneratedScene a = GenerateScene(o, 77), b = GenerateScene(o, 77), c = GenerateScene(o, 78);
  EXPECT_EQ(model::SceneToYaml(a.truth_C), model::SceneToYaml(b.truth_C));
  EXPECT_EQ(a.message, b.message);
  ASSERT_EQ(a.cloud.points.size(), b.cloud.points.size());
  EXPECT_EQ(std::memcmp(a.cloud.points.data(), b.cloud.points.data(),
                        a.cloud.points.size() * sizeof(Eigen::Vector3f)),
            0);
  EXPECT_NE(model::SceneToYaml(a.truth_C), model::SceneToYaml(c.truth_C));
}

TEST(GenerateSceneTest, TruthRoundTripsThroughTheModelFormat) {
  const GeneratedScene g = GenerateScene(GeneratorOptions(), 12);
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("primgrasp_sim_truth_" + std::to_string(::getpid()) + ".yaml"))
                               .string();
  model::WriteScene(g.truth_C, path);
  const model::Scene back = model::LoadScene(path);
  std::filesystem::remove(path);
  EXPECT_EQ(back.frame, "sensor");
  ASSERT_EQ(back.objects.size(), g.truth_C.objects.size());
  ASSERT_EQ(back.obstacles.size(), g.truth_C.obstacles.size());
  EXPECT_EQ(model::SceneToYaml(back), model::SceneToYaml(g.truth_C));
  for (size_t i = 0; i < back.objects.size(); ++i) {
    for (size_t j = 0; j < back.objects[i].primitives.size(); ++j) {
      EXPECT_TRUE(testing_util::IsometryNear(back.objects[i].primitives[j].X_WP,
                                             g.truth_C.objects[i].primitives[j].X_WP, 1e-12,
                                             1e-12));
    }
  }
}

TEST(GenerateSceneTest, InvalidOptionsNameTheField) {
  const auto expect_bad = [](const GeneratorOptions& o, const std::string& pattern) {
    std::string error;
    EXPECT_FALSE(o.IsValid(&error));
    EXPECT_NE(error.find(pattern), std::string::npos) << error;
    EXPECT_THROW(GenerateScene(o, 0), std::invalid_argument);
  };
  GeneratorOptions o;
  o.max_objects = 7;
  expect_bad(o, "max_objects 7");
  o = GeneratorOptions();
  o.min_objects = 3;
  o.max_objects = 2;
  expect_bad(o, "min_objects 3");
  o = GeneratorOptions();
  o.kinds = {"box", "teapot"};
  expect_bad(o, "unknown kind 'teapot'");
  o = GeneratorOptions();
  o.kinds.clear();
  expect_bad(o, "kinds must not be empty");
  o = GeneratorOptions();
  o.min_distance = 0.1;
  expect_bad(o, "min_distance");
  o = GeneratorOptions();
  o.max_elevation = 1.6;
  expect_bad(o, "max_elevation");
  o = GeneratorOptions();
  o.min_gap = -0.01;
  expect_bad(o, "min_gap");
  o = GeneratorOptions();
  o.noise.sigma0 = -1;
  expect_bad(o, "sigma0");
  o = GeneratorOptions();
  o.intrinsics.height = -5;
  expect_bad(o, "height");
  EXPECT_TRUE(GeneratorOptions().IsValid(nullptr));
}

TEST(GenerateSceneTest, ImpossibleScenesFailNamingTheSeed) {
  GeneratorOptions o;
  o.min_visible_pixels = 300000;  // more than any object can show
  o.max_attempts = 3;
  EXPECT_THROW_MESSAGE(GenerateScene(o, 9), "seed 9: no scene in 3 attempts.*shows only");
}

}  // namespace
}  // namespace sim
