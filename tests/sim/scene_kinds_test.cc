// The scene kinds (GeneratorOptions::scene): the default is today's tabletop bit for bit, every
// kind is deterministic and its truth matches its cloud in the stated frame, and each kind has
// the property it is named for.

#include <gtest/gtest.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <set>
#include <sstream>

#include "model/scene.h"
#include "perception/load_cloud.h"
#include "planning/friction.h"
#include "sim/pcd_writer.h"
#include "sim/scene_generator.h"
#include "tests/sim/sim_test_util.h"

namespace sim {
namespace {

GeneratorOptions Kind(const std::string& scene, bool noise = true) {
  GeneratorOptions o;
  o.scene = scene;
  o.noise.enabled = noise;
  return o;
}

uint64_t Fnv1a(const std::string& bytes) {
  uint64_t h = 0xcbf29ce484222325ull;
  for (unsigned char c : bytes) h = (h ^ c) * 0x100000001b3ull;
  return h;
}

std::string PcdBytes(const OrganizedCloud& cloud) {
  std::ostringstream out;
  WritePcd(out, cloud);
  return out.str();
}

std::string TempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("primgrasp_kinds_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

const model::SceneObject& Entry(const model::Scene& s, int label) {
  const int n = static_cast<int>(s.objects.size());
  return label < n ? s.objects[label] : s.obstacles[label - n];
}

// The fraction of the cloud's labelled points (objects only when objects_only) within tol of the
// surface of the truth entry they are labelled with, both in the truth's frame.
double FractionOnTruth(const GeneratedScene& g, double tol, bool objects_only) {
  int near = 0, total = 0;
  for (size_t i = 0; i < g.cloud.points.size(); ++i) {
    const int l = g.cloud.labels[i];
    if (l < 0 || (objects_only && l >= static_cast<int>(g.truth_C.objects.size()))) continue;
    ++total;
    const double d =
        sim_test::SurfaceDistance(Entry(g.truth_C, l), g.cloud.points[i].cast<double>());
    near += d <= tol ? 1 : 0;
  }
  return total ? static_cast<double>(near) / total : 0;
}

// The table's top face in the truth's frame: its outward normal and a point on it.
void TableTop(const GeneratedScene& g, Eigen::Vector3d* normal, Eigen::Vector3d* point) {
  const model::SceneObject* table = nullptr;
  for (const auto& o : g.truth_C.obstacles)
    if (o.name == "table") table = &o;
  ASSERT_NE(table, nullptr);
  const auto& top = table->primitives.at(0);
  *normal = top.X_WP.linear().col(2);
  *point = top.X_WP * Eigen::Vector3d(0, 0, std::get<model::Box>(top.shape).size().z() / 2);
}

// Today's `primgrasp generate --seed S` (tabletop), pinned from the code before scene kinds
// existed: the PCD bytes, the truth's YAML and a few exact coordinates.
TEST(SceneKindsTest, DefaultTabletopIsUnchanged) {
  EXPECT_EQ(GeneratorOptions().scene, "tabletop");
  const GeneratedScene g1 = GenerateScene(GeneratorOptions(), 1);
  EXPECT_EQ(g1.scene, "tabletop");
  EXPECT_EQ(Fnv1a(PcdBytes(g1.cloud)), 0x3a68ed27350b1fe5ull);
  EXPECT_EQ(Fnv1a(model::SceneToYaml(g1.truth_C)), 0xa9e5a0c8627a1819ull);
  EXPECT_EQ(g1.cloud.points[153920],
            Eigen::Vector3f(0.0007845197687856853f, 0.0007845197687856853f, 0.8237457871437073f));
  EXPECT_EQ(g1.cloud.points[192100],
            Eigen::Vector3f(-0.2893727719783783f, 0.07975877821445465f, 0.692121684551239f));
  EXPECT_TRUE(std::isnan(g1.cloud.points[0].x()));
  const GeneratedScene g7 = GenerateScene(GeneratorOptions(), 7);
  EXPECT_EQ(Fnv1a(PcdBytes(g7.cloud)), 0xfa9141bd2cc903a8ull);
  EXPECT_EQ(Fnv1a(model::SceneToYaml(g7.truth_C)), 0xebc106cc8e542958ull);
  GeneratorOptions quiet;
  quiet.noise.enabled = false;
  EXPECT_EQ(Fnv1a(PcdBytes(GenerateScene(quiet, 1).cloud)), 0xf0db5e374640bed0ull);
}

TEST(SceneKindsTest, EveryKindIsDeterministicAndNamed) {
  ASSERT_EQ(SceneKinds().size(), 9u);
  EXPECT_EQ(SceneKinds().front(), "tabletop");
  for (const auto& kind : SceneKinds()) {
    for (uint64_t seed : {3, 4}) {
      const GeneratedScene a = GenerateScene(Kind(kind), seed), b = GenerateScene(Kind(kind), seed);
      EXPECT_EQ(a.scene, kind);
      EXPECT_NE(a.message.find("seed " + std::to_string(seed) + ", " + kind + ": "),
                std::string::npos)
          << a.message;
      EXPECT_EQ(PcdBytes(a.cloud), PcdBytes(b.cloud)) << kind;
      EXPECT_EQ(model::SceneToYaml(a.truth_C), model::SceneToYaml(b.truth_C)) << kind;
      EXPECT_EQ(a.message, b.message);
      EXPECT_EQ(a.resting_on.size(), a.truth_C.objects.size());
    }
  }
  std::string error;
  GeneratorOptions o = Kind("bogus");
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("scene: unknown scene kind 'bogus'; known: tabletop, near_far"),
            std::string::npos)
      << error;
  EXPECT_THROW(GenerateScene(o, 1), std::invalid_argument);
}

// Noise-free, every labelled point lies on the entry it is labelled with, in the truth's frame;
// with noise, >= 95% of the object points are within 3 mm (laser: within 3 sigma).
TEST(SceneKindsTest, TruthMatchesTheCloudInItsFrame) {
  for (const auto& kind : SceneKinds()) {
    for (uint64_t seed : {10, 11, 12}) {
      const GeneratedScene quiet = GenerateScene(Kind(kind, false), seed);
      EXPECT_GE(FractionOnTruth(quiet, 1e-5, false), 0.999) << kind << " " << quiet.message;
      EXPECT_EQ(quiet.truth_C.frame, kind == "world_frame" ? "world" : "sensor");
      const GeneratedScene noisy = GenerateScene(Kind(kind), seed);
      if (kind == "tabletop" || kind == "touching" || kind == "stacked" || kind == "wide" ||
          kind == "no_table" || kind == "world_frame") {
        EXPECT_GE(FractionOnTruth(noisy, 0.003, true), 0.95) << kind << " " << noisy.message;
      } else if (kind == "laser") {
        EXPECT_GE(FractionOnTruth(noisy, 3 * noisy.scan.range_sigma, true), 0.95) << noisy.message;
      }
    }
  }
}

// Objects on a table rest on its top face (stacked: the upper one on the lower box's top).
TEST(SceneKindsTest, ObjectsRestOnWhatTheySay) {
  for (const auto& kind : SceneKinds()) {
    if (kind == "no_table") continue;
    for (uint64_t seed = 20; seed < 26; ++seed) {
      const GeneratedScene g = GenerateScene(Kind(kind, false), seed);
      const Eigen::Isometry3d X_TF = g.X_TC * g.X_FS.inverse();
      for (size_t i = 0; i < g.truth_C.objects.size(); ++i) {
        const model::SceneObject o = sim_test::Moved(X_TF, g.truth_C.objects[i]);
        double support = 0;
        if (g.resting_on[i] != "table") {
          const model::SceneObject* under = model::FindObject(g.truth_C, g.resting_on[i]);
          ASSERT_NE(under, nullptr) << g.resting_on[i];
          const auto& box = std::get<model::Box>(under->primitives.at(0).shape);
          support = sim_test::LowestZ(sim_test::Moved(X_TF, *under)) + box.size().z();
        }
        EXPECT_NEAR(sim_test::LowestZ(o), support, 1e-9) << kind << " " << g.message;
      }
    }
  }
}

TEST(SceneKindsTest, NearFarSpansTheWiderRange) {
  double nearest = 9, farthest = 0;
  for (uint64_t seed = 0; seed < 30; ++seed) {
    const GeneratedScene g = GenerateScene(Kind("near_far", false), seed);
    const Eigen::Vector3d z = g.X_TC.linear().col(2);
    const double distance = g.X_TC.translation().z() / -z.z();
    EXPECT_GE(distance, 0.4 - 1e-9);
    EXPECT_LE(distance, 1.5 + 1e-9);
    nearest = std::min(nearest, distance);
    farthest = std::max(farthest, distance);
  }
  EXPECT_LT(nearest, 0.6);
  EXPECT_GT(farthest, 1.1);
}

// A z-up world: the table top level at 0-0.9 m, the origin away from the sensor; the VIEWPOINT
// is X_WC for even seeds (read back by PCL and by perception::LoadCloud's points) and identity
// for odd ones.
TEST(SceneKindsTest, WorldFrameCloudAndTruthAreInTheWorld) {
  int with_viewpoint = 0;
  for (uint64_t seed = 30; seed < 36; ++seed) {
    const GeneratedScene g = GenerateScene(Kind("world_frame"), seed);
    Eigen::Vector3d n, p;
    TableTop(g, &n, &p);
    EXPECT_NEAR(n.z(), 1, 1e-12);
    EXPECT_GE(p.z(), -1e-9);
    EXPECT_LE(p.z(), 0.9 + 1e-9);
    EXPECT_GT(g.X_FS.translation().norm(), 0.3);
    // The table's points are at the table top's height in W (but for outliers and its edges).
    int table = 0, level = 0;
    for (size_t i = 0; i < g.cloud.points.size(); ++i) {
      if (g.cloud.labels[i] != static_cast<int>(g.truth_C.objects.size())) continue;
      ++table;
      level += std::abs(g.cloud.points[i].z() - p.z()) < 0.01 ? 1 : 0;
    }
    EXPECT_GT(level, 0.98 * table) << g.message;
    const std::string path = TempPath("world.pcd");
    WritePcd(g.cloud, path);
    pcl::PointCloud<pcl::PointXYZ> read;
    ASSERT_EQ(pcl::io::loadPCDFile(path, read), 0);
    const Eigen::Vector4f origin = read.sensor_origin_;
    const Eigen::Quaternionf orientation = read.sensor_orientation_;
    const perception::LoadResult loaded = perception::LoadCloud(path);
    std::filesystem::remove(path);
    const Eigen::Isometry3d expected =
        seed % 2 == 0 ? g.X_FS : Eigen::Isometry3d(Eigen::Isometry3d::Identity());
    EXPECT_TRUE(expected.isApprox(g.cloud.viewpoint, 0)) << seed;
    EXPECT_LT((origin.head<3>().cast<double>() - expected.translation()).norm(), 1e-6);
    EXPECT_LT(orientation.cast<double>().angularDistance(Eigen::Quaterniond(expected.linear())),
              1e-6);
    with_viewpoint += seed % 2 == 0 ? 1 : 0;
    ASSERT_EQ(loaded.cloud.size(), static_cast<size_t>(g.cloud.CountValid()));
    size_t k = 0;
    for (const auto& q : g.cloud.points) {
      if (!q.allFinite()) continue;
      ASSERT_EQ(loaded.cloud.points[k++], q);
    }
  }
  EXPECT_EQ(with_viewpoint, 3);
}

// One object, no table, seen from all round (above, below, the side).
TEST(SceneKindsTest, NoTableIsOneObjectFromAnyDirection) {
  int below = 0, above = 0;
  for (uint64_t seed = 40; seed < 60; ++seed) {
    const GeneratedScene g = GenerateScene(Kind("no_table", false), seed);
    ASSERT_EQ(g.truth_C.objects.size(), 1u);
    EXPECT_TRUE(g.truth_C.obstacles.empty());
    EXPECT_GE(g.visible_pixels.at(0), 150);
    EXPECT_EQ(g.cloud.CountValid(), g.visible_pixels[0]);  // nothing else to see
    const double up = g.X_TC.linear().col(2).z();  // the view direction's z in the object frame
    below += up > 0.3 ? 1 : 0;
    above += up < -0.3 ? 1 : 0;
  }
  EXPECT_GT(below, 0);
  EXPECT_GT(above, 0);
}

// A floor 0.6-0.8 m below the table top shows around the table, with a box or two on it.
TEST(SceneKindsTest, FloorShowsAroundTheTable) {
  for (uint64_t seed = 60; seed < 66; ++seed) {
    const GeneratedScene g = GenerateScene(Kind("floor", false), seed);
    const Eigen::Isometry3d X_TF = g.X_TC;
    int floor_label = -1, boxes = 0;
    for (size_t j = 0; j < g.truth_C.obstacles.size(); ++j) {
      const auto& e = g.truth_C.obstacles[j];
      if (e.name == "floor") floor_label = static_cast<int>(g.truth_C.objects.size() + j);
      if (e.name.rfind("floor_box_", 0) == 0) ++boxes;
      if (e.name == "floor") {
        const model::SceneObject f = sim_test::Moved(X_TF, e);
        const double top = sim_test::LowestZ(f) + 0.05;
        EXPECT_GE(-top, 0.6 - 1e-9);
        EXPECT_LE(-top, 0.8 + 1e-9);
      }
    }
    ASSERT_GE(floor_label, 0);
    EXPECT_GE(boxes, 1);
    const int floor_pixels =
        static_cast<int>(std::count(g.cloud.labels.begin(), g.cloud.labels.end(), floor_label));
    EXPECT_GT(floor_pixels, 5000) << g.message;
  }
}

// The footprint (projection on the table) of a primitive as a convex polygon, counter-clockwise.
std::vector<Eigen::Vector2d> Footprint(const model::Primitive& p, const Eigen::Isometry3d& X_TF) {
  model::SceneObject o;
  o.primitives = {p};
  std::vector<Eigen::Vector2d> pts;
  for (const auto& v : model::PrimitivesMesh(sim_test::Moved(X_TF, o), 256).vertices)
    pts.push_back(v.head<2>());
  std::sort(pts.begin(), pts.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  const auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a,
                        const Eigen::Vector2d& b) {
    return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
  };
  std::vector<Eigen::Vector2d> hull(2 * pts.size());
  size_t k = 0;
  for (size_t i = 0; i < pts.size(); ++i) {
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], pts[i]) <= 0) --k;
    hull[k++] = pts[i];
  }
  for (size_t i = pts.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(hull[k - 2], hull[k - 1], pts[i - 1]) <= 0) --k;
    hull[k++] = pts[i - 1];
  }
  hull.resize(k - 1);
  return hull;
}

// The distance between two convex polygons, negative (the separating-axis overlap) when they
// overlap.
double PolygonDistance(const std::vector<Eigen::Vector2d>& a,
                       const std::vector<Eigen::Vector2d>& b) {
  double separation = -1e9;
  for (const auto* poly : {&a, &b}) {
    const auto& other = poly == &a ? b : a;
    for (size_t i = 0; i < poly->size(); ++i) {
      const Eigen::Vector2d e = (*poly)[(i + 1) % poly->size()] - (*poly)[i];
      const Eigen::Vector2d n = Eigen::Vector2d(e.y(), -e.x()).normalized();  // outward
      double lo = 1e9;
      for (const auto& q : other) lo = std::min(lo, (q - (*poly)[i]).dot(n));
      separation = std::max(separation, lo);
    }
  }
  if (separation < 0) return separation;
  double d = 1e9;
  for (const auto* poly : {&a, &b}) {
    const auto& other = poly == &a ? b : a;
    for (size_t i = 0; i < poly->size(); ++i)
      for (const auto& q : other)
        d = std::min(d, sim_test::SegmentDistance(q, (*poly)[i], (*poly)[(i + 1) % poly->size()]));
  }
  return d;
}

double ObjectDistance(const model::SceneObject& a, const model::SceneObject& b,
                      const Eigen::Isometry3d& X_TF) {
  double d = 1e9;
  for (const auto& p : a.primitives)
    for (const auto& q : b.primitives)
      d = std::min(d, PolygonDistance(Footprint(p, X_TF), Footprint(q, X_TF)));
  return d;
}

// Each object after the first is 0-5 mm from one placed before it; none overlaps another.
TEST(SceneKindsTest, TouchingFootprintsAreWithinFiveMillimetres) {
  double widest = 0;
  for (uint64_t seed = 70; seed < 80; ++seed) {
    const GeneratedScene g = GenerateScene(Kind("touching", false), seed);
    const auto& objects = g.truth_C.objects;
    ASSERT_GE(objects.size(), 2u);
    ASSERT_LE(objects.size(), 4u);
    for (size_t i = 1; i < objects.size(); ++i) {
      double nearest = 1e9;
      for (size_t j = 0; j < objects.size(); ++j) {
        if (j == i) continue;
        const double d = ObjectDistance(objects[i], objects[j], g.X_TC);
        EXPECT_GE(d, -1e-7) << objects[i].name << " overlaps " << objects[j].name << "\n"
                            << g.message;
        if (j < i) nearest = std::min(nearest, d);
      }
      EXPECT_LE(nearest, 0.005 + 5e-5) << objects[i].name << "\n" << g.message;
      widest = std::max(widest, nearest);
    }
  }
  std::cout << "widest touching gap over 10 scenes: " << widest << " m\n";
}

TEST(SceneKindsTest, StackedHasAnObjectOnABox) {
  for (uint64_t seed = 80; seed < 86; ++seed) {
    const GeneratedScene g = GenerateScene(Kind("stacked", false), seed);
    ASSERT_GE(g.truth_C.objects.size(), 2u);
    EXPECT_EQ(g.truth_C.objects[0].name, "box_0");
    EXPECT_EQ(g.resting_on[0], "table");
    EXPECT_EQ(g.resting_on[1], "box_0");
    EXPECT_TRUE(g.kinds[1] == "box" || g.kinds[1] == "cylinder") << g.kinds[1];
    // The upper footprint lies within the lower box's top.
    const auto lower = Footprint(g.truth_C.objects[0].primitives[0], g.X_TC);
    const auto upper = Footprint(g.truth_C.objects[1].primitives[0], g.X_TC);
    for (const auto& q : upper) {
      for (size_t i = 0; i < lower.size(); ++i) {
        const Eigen::Vector2d e = lower[(i + 1) % lower.size()] - lower[i];
        EXPECT_LE((q - lower[i]).dot(Eigen::Vector2d(e.y(), -e.x()).normalized()), 1e-9);
      }
    }
    EXPECT_NE(g.message.find(g.truth_C.objects[1].name + " stands on box_0"), std::string::npos);
  }
}

// Unorganized, no NaN, every point on the stated angular grid (its nearest neighbour's direction
// one azimuth step away), a z-up (table below, at negative z) or tilted frame.
TEST(SceneKindsTest, LaserIsAnUnorganizedGridScan) {
  int level = 0, tilted = 0;
  for (uint64_t seed = 90; seed < 96; ++seed) {
    const GeneratedScene g = GenerateScene(Kind("laser"), seed);
    const OrganizedCloud& c = g.cloud;
    EXPECT_EQ(c.height, 1);
    EXPECT_EQ(c.width, static_cast<int>(c.points.size()));
    EXPECT_EQ(c.CountValid(), c.width);
    const int rays = g.scan.columns * g.scan.rows;
    EXPECT_LE(c.width, rays);
    EXPECT_GT(c.width, rays / 4);
    EXPECT_LT(rays, 640 * 480 / 4);  // sparser than the camera
    EXPECT_GE(g.scan.range_sigma, 0.001);
    EXPECT_LE(g.scan.range_sigma, 0.003);
    // Nearest-neighbour angles of a sample of directions.
    std::vector<double> nn;
    for (size_t i = 0; i < c.points.size(); i += c.points.size() / 300) {
      const Eigen::Vector3d a = c.points[i].cast<double>().normalized();
      double best = 1;
      for (size_t j = 0; j < c.points.size(); ++j) {
        if (j != i)
          best = std::min(best,
                          std::acos(std::min(1.0, a.dot(c.points[j].cast<double>().normalized()))));
      }
      nn.push_back(best);
    }
    std::sort(nn.begin(), nn.end());
    const double step = g.scan.azimuth_step;
    EXPECT_GE(nn.front(), 0.99 * step * std::cos(28 * M_PI / 180)) << g.message;
    EXPECT_NEAR(nn[nn.size() / 2], step, 0.12 * step) << g.message;
    Eigen::Vector3d n, p;
    TableTop(g, &n, &p);
    if (std::abs(n.z() - 1) < 1e-9) {
      ++level;
      EXPECT_LT(p.z(), -0.1);  // the table below the scanner
    } else {
      ++tilted;
    }
    EXPECT_LT(std::abs(n.dot(-Eigen::Vector3d::UnitY())), 0.999);  // "up" is not -y
    // It writes and reads back unorganized.
    const std::string path = TempPath("laser.pcd");
    WritePcd(c, path);
    const perception::LoadResult loaded = perception::LoadCloud(path);
    std::filesystem::remove(path);
    EXPECT_FALSE(loaded.organized);
    EXPECT_EQ(loaded.cloud.size(), c.points.size());
    EXPECT_EQ(loaded.non_finite_dropped, 0u);
  }
  EXPECT_GT(level, 0);
  EXPECT_GT(tilted, 0);
}

// Wide draws go past the default ranges, and materials come from the friction table.
TEST(SceneKindsTest, WideSizesReachBeyondTheDefaults) {
  double box = 0, sphere = 0, min_angle = 1, max_angle = 0, cyl_min = 1, cyl_max = 0;
  std::set<std::string> materials;
  for (uint64_t seed = 100; seed < 140; ++seed) {
    const GeneratedScene g = GenerateScene(Kind("wide", false), seed);
    for (const auto& o : g.truth_C.objects) {
      materials.insert(o.material);
      for (const auto& p : o.primitives) {
        if (const auto* b = std::get_if<model::Box>(&p.shape)) {
          if (p.name == "box") box = std::max(box, b->size().maxCoeff());
        } else if (const auto* s = std::get_if<model::Sphere>(&p.shape)) {
          sphere = std::max(sphere, s->radius());
        } else if (const auto* k = std::get_if<model::Cone>(&p.shape)) {
          const double a = std::atan2(k->radius(), k->height());
          min_angle = std::min(min_angle, a);
          max_angle = std::max(max_angle, a);
        } else if (const auto* c = std::get_if<model::Cylinder>(&p.shape)) {
          if (p.name == "neck") continue;
          cyl_min = std::min(cyl_min, c->radius());
          cyl_max = std::max(cyl_max, c->radius());
        }
      }
    }
  }
  std::cout << "wide: largest box side " << box << ", sphere radius " << sphere
            << ", cone half angles " << min_angle * 180 / M_PI << "-" << max_angle * 180 / M_PI
            << " deg, cylinder radii " << cyl_min << "-" << cyl_max << " m, " << materials.size()
            << " materials\n";
  EXPECT_GT(box, 0.15);
  EXPECT_LE(box, 0.25);
  EXPECT_GT(sphere, 0.05);
  EXPECT_LE(sphere, 0.07);
  EXPECT_LT(min_angle, 15 * M_PI / 180);
  EXPECT_GT(max_angle, 45 * M_PI / 180);
  EXPECT_LT(cyl_min, 0.02);
  EXPECT_GT(cyl_max, 0.08);
  EXPECT_GE(materials.size(), 5u);
  for (const auto& m : materials) EXPECT_TRUE(planning::IsKnownMaterial(m)) << m;
  GeneratorOptions o;
  o.wide_sizes = true;  // the option alone, on any kind
  EXPECT_NO_THROW(GenerateScene(o, 1));
}

TEST(SceneKindsTest, FrictionMaterialsMatchThePlannersTable) {
  std::vector<std::string> known = planning::KnownMaterials();
  known.erase(std::remove(known.begin(), known.end(), "frictionless"), known.end());
  std::vector<std::string> ours = FrictionMaterials();
  std::sort(ours.begin(), ours.end());
  std::sort(known.begin(), known.end());
  EXPECT_EQ(ours, known);
}

}  // namespace
}  // namespace sim
