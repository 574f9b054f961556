#include "perception/obstacle_map.h"

#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "model/signed_distance.h"
#include "tests/common/test_util.h"
#include "tests/perception/synthetic_view.h"

namespace perception {
namespace {

constexpr double kPi = 3.14159265358979323846;

using Index = std::tuple<long, long, long>;
Index VoxelOf(const Eigen::Vector3d& p, double res) {
  return {static_cast<long>(std::floor(p.x() / res)), static_cast<long>(std::floor(p.y() / res)),
          static_cast<long>(std::floor(p.z() / res))};
}
std::set<Index> VoxelSet(const model::OccupiedVoxels& v) {
  std::set<Index> s;
  for (const auto& c : v.centers_W) s.insert(VoxelOf(c, v.resolution));
  return s;
}

// A table (W: z up, its top at z = 0), a target cylinder and a box obstacle 20 cm apart, seen from
// 0.8 m at 45° elevation (4 mm spacing, 1 mm axial noise). Labels by the nearest true surface.
struct Scene {
  PointCloud cloud_C;
  std::vector<PointLabel> labels;
  std::vector<model::Primitive> truth_C;  // table, target, obstacle
  Eigen::Vector3d target_C;
};

model::Primitive Prim(model::Shape shape, const Eigen::Vector3d& p_W) {
  model::Primitive p{"p", std::move(shape), Eigen::Isometry3d::Identity(), {}, {}};
  p.X_WP.translation() = p_W;
  return p;
}

Scene MakeScene() {
  Scene s;
  const std::vector<model::Primitive> truth_W{Prim(model::Box(0.8, 0.8, 0.02), {0, 0, -0.01}),
                                              Prim(model::Cylinder(0.035, 0.10), {0, -0.1, 0.05}),
                                              Prim(model::Box(0.06, 0.06, 0.12), {0, 0.1, 0.06})};
  const Eigen::Isometry3d X_CW = testing::LookAt({0, 0, 0.05}, 0.8, 45 * kPi / 180, 0.0).inverse();
  s.truth_C = testing::Transformed(truth_W, X_CW);
  s.target_C = X_CW * Eigen::Vector3d(0, -0.1, 0.05);
  std::mt19937 rng(11);
  s.cloud_C =
      testing::SingleView(s.truth_C, X_CW * Eigen::Vector3d(0, 0, 0.05), 0.3, 0.004, 0.001, &rng);
  for (const auto& p : s.cloud_C.points) {
    int best = 0;
    double best_d = 1e9;
    for (int k = 0; k < 3; ++k) {
      const double d = std::abs(model::SignedDistance(s.truth_C[k], p.cast<double>()));
      if (d < best_d) best_d = d, best = k;
    }
    s.labels.push_back(best == 0   ? PointLabel::kSupport
                       : best == 1 ? PointLabel::kTarget
                                   : PointLabel::kObstacle);
  }
  return s;
}

// The points with a label, and how far they stand above the table (in C, the table's normal).
std::vector<Eigen::Vector3d> PointsOf(const Scene& s, PointLabel label) {
  std::vector<Eigen::Vector3d> out;
  for (size_t i = 0; i < s.cloud_C.size(); ++i)
    if (s.labels[i] == label) out.push_back(s.cloud_C.points[i].cast<double>());
  return out;
}

TEST(BuildObstacleMapTest, ObstacleIsOccupiedTargetIsNotAndRaysClearFreeSpace) {
  const Scene s = MakeScene();
  const ObstacleMapResult r = BuildObstacleMap(s.cloud_C, s.labels);
  const double res = r.voxels_C.resolution;
  ASSERT_DOUBLE_EQ(res, 0.005);
  const std::set<Index> exported = VoxelSet(r.voxels_C);
  const auto obstacle = PointsOf(s, PointLabel::kObstacle);
  const auto target = PointsOf(s, PointLabel::kTarget);
  ASSERT_GT(obstacle.size(), 200u) << r.message;
  ASSERT_GT(target.size(), 200u) << r.message;

  // Between the sensor and the obstacle, space is known to be free. One ray per end voxel (to the
  // mean of its points) leaves a few voxels unknown between neighbouring rays near the surface
  // (8 cm in front of it at f = 0.9 here), none farther out.
  int free_near = 0;
  for (const auto& p : obstacle) {
    ASSERT_EQ(r.map.At(p), Occupancy::kOccupied) << p.transpose();
    ASSERT_TRUE(exported.count(VoxelOf(p, res))) << p.transpose();
    for (double f : {0.3, 0.6}) {
      ASSERT_EQ(r.map.At(f * p), Occupancy::kFree)
          << f << " " << p.transpose() << " " << (f * p).transpose();
    }
    free_near += r.map.At(0.9 * p) == Occupancy::kFree;
  }
  EXPECT_GT(free_near, 0.97 * static_cast<double>(obstacle.size()))
      << free_near << " of " << obstacle.size();
  // Target points are no obstacle (away from where it stands on the table: that voxel holds the
  // table too), and their rays clear space as well.
  const Eigen::Vector3d up_C = s.truth_C[0].X_WP.linear().col(2);
  const double table_C = up_C.dot(s.truth_C[0].X_WP.translation()) + 0.01;
  int checked = 0;
  for (const auto& p : target) {
    if (up_C.dot(p) - table_C < 0.01) continue;
    ++checked;
    EXPECT_NE(r.map.At(p), Occupancy::kOccupied) << p.transpose();
    EXPECT_FALSE(exported.count(VoxelOf(p, res))) << p.transpose();
    EXPECT_EQ(r.map.At(0.8 * p), Occupancy::kFree);
  }
  EXPECT_GT(checked, 100);
  // The support is an obstacle too.
  for (const auto& p : PointsOf(s, PointLabel::kSupport)) {
    ASSERT_EQ(r.map.At(p), Occupancy::kOccupied) << p.transpose();
  }
}

// Fraction of `points`, each moved `depth` farther along its ray, whose voxel is exported.
double ShadowFraction(const std::vector<Eigen::Vector3d>& points, double depth,
                      const ObstacleMapResult& r) {
  const std::set<Index> exported = VoxelSet(r.voxels_C);
  int in = 0;
  for (const auto& p : points) {
    in += exported.count(VoxelOf(p + depth * p.normalized(), r.voxels_C.resolution)) > 0;
  }
  return static_cast<double>(in) / static_cast<double>(points.size());
}

// The scene's two objects (the cylinder 0, the box 1) in one cast: each is the other's obstacle,
// shadow included, and neither is an obstacle of the map of what is not an object.
TEST(SceneObstacleMapTest, EachTargetSeesTheOtherObjectsAsObstacles) {
  const Scene s = MakeScene();
  std::vector<int> owners;
  for (PointLabel l : s.labels) {
    owners.push_back(l == PointLabel::kSupport ? kSupportOwner : l == PointLabel::kTarget ? 0 : 1);
  }
  const SceneObstacleMap scene(s.cloud_C, owners);
  const ObstacleMapResult for0 = scene.For(0, std::nullopt);
  const ObstacleMapResult for1 = scene.For(1, std::nullopt);
  const ObstacleMapResult none = scene.For(-1, std::nullopt);
  // The box as object 1 gives the cylinder the map a box obstacle gives it.
  const ObstacleMapResult single = BuildObstacleMap(s.cloud_C, s.labels);
  EXPECT_EQ(VoxelSet(for0.voxels_C), VoxelSet(single.voxels_C));
  EXPECT_EQ(for0.rays, single.rays);

  const Eigen::Vector3d up_C = s.truth_C[0].X_WP.linear().col(2);
  const double table_C = up_C.dot(s.truth_C[0].X_WP.translation()) + 0.01;
  const std::set<Index> v0 = VoxelSet(for0.voxels_C), v1 = VoxelSet(for1.voxels_C),
                        vn = VoxelSet(none.voxels_C);
  const double res = for0.voxels_C.resolution;
  int cylinder = 0, box = 0;
  for (size_t i = 0; i < s.cloud_C.size(); ++i) {
    const Eigen::Vector3d p = s.cloud_C.points[i].cast<double>();
    if (owners[i] == kSupportOwner || up_C.dot(p) - table_C < 0.01) continue;  // off the table
    const bool own = owners[i] == 0;
    cylinder += own;
    box += !own;
    EXPECT_EQ(v0.count(VoxelOf(p, res)) > 0, !own) << p.transpose();
    EXPECT_EQ(v1.count(VoxelOf(p, res)) > 0, own) << p.transpose();
    EXPECT_FALSE(vn.count(VoxelOf(p, res))) << p.transpose();
    EXPECT_EQ(for0.map.At(p), own ? Occupancy::kUnknown : Occupancy::kOccupied);
    EXPECT_EQ(none.map.At(p), Occupancy::kUnknown);
  }
  EXPECT_GT(cylinder, 100);
  EXPECT_GT(box, 100);
  EXPECT_GT(ShadowFraction(PointsOf(s, PointLabel::kTarget), 0.02, for1), 0.9);
  EXPECT_LT(ShadowFraction(PointsOf(s, PointLabel::kTarget), 0.02, for0), 0.01);
  EXPECT_EQ(none.shadow_voxels, 0);
  EXPECT_THROW_MESSAGE(SceneObstacleMap(s.cloud_C, {0, 1}), "one per point");
}

// The voxels a target's map exports are the occupied leaves of its tree (in the ROI) plus the
// shadows, whether or not the tree is built; and the cast on two threads gives the same tree and
// voxels as on one.
TEST(SceneObstacleMapTest, VoxelsWithoutTheTreeAndOnTwoThreadsAreTheSame) {
  const Scene s = MakeScene();
  std::vector<int> owners;
  for (PointLabel l : s.labels) {
    owners.push_back(l == PointLabel::kSupport ? kSupportOwner : l == PointLabel::kTarget ? 0 : 1);
  }
  ObstacleMapOptions two;
  two.threads = 2;
  const SceneObstacleMap one_thread(s.cloud_C, owners), two_threads(s.cloud_C, owners, two);
  Eigen::AlignedBox3d roi;
  for (const auto& p : PointsOf(s, PointLabel::kTarget)) roi.extend(p);
  roi.min() -= Eigen::Vector3d::Constant(0.1);
  roi.max() += Eigen::Vector3d::Constant(0.1);
  for (int target : {0, 1, -1}) {
    for (const std::optional<Eigen::AlignedBox3d>& box :
         {std::optional<Eigen::AlignedBox3d>(), std::optional<Eigen::AlignedBox3d>(roi)}) {
      const ObstacleMapResult with = one_thread.For(target, box);
      const ObstacleMapResult without = one_thread.For(target, box, /*with_map=*/false);
      const ObstacleMapResult other = two_threads.For(target, box);
      EXPECT_EQ(without.map.num_leaves(), 0u);
      EXPECT_EQ(with.voxels_C.centers_W, without.voxels_C.centers_W) << target;
      EXPECT_EQ(with.voxels_C.centers_W, other.voxels_C.centers_W) << target;
      EXPECT_EQ(with.map.num_leaves(), other.map.num_leaves());
      EXPECT_EQ(with.occupied_voxels, without.occupied_voxels);
      EXPECT_EQ(with.shadow_voxels, without.shadow_voxels);
      // The occupied part is the tree's occupied leaves in the ROI.
      std::set<Index> leaves;
      for (const auto& c : with.map.OccupiedLeaves().centers_W) {
        if (!box || box->contains(c)) leaves.insert(VoxelOf(c, with.voxels_C.resolution));
      }
      EXPECT_EQ(static_cast<int>(leaves.size()), without.occupied_voxels);
      const std::set<Index> exported = VoxelSet(without.voxels_C);
      for (const auto& v : leaves) EXPECT_TRUE(exported.count(v)) << target;
    }
  }
  ObstacleMapOptions bad;
  bad.threads = 0;
  EXPECT_THROW_MESSAGE(SceneObstacleMap(s.cloud_C, owners, bad), "threads must be >= 1; got 0");
}

TEST(BuildObstacleMapTest, ObstacleShadowIsOccupiedOnlyWhenUnknownIsOccupied) {
  const Scene s = MakeScene();
  const auto obstacle = PointsOf(s, PointLabel::kObstacle);
  const auto target = PointsOf(s, PointLabel::kTarget);
  const auto support = PointsOf(s, PointLabel::kSupport);

  const ObstacleMapResult occupied = BuildObstacleMap(s.cloud_C, s.labels);
  EXPECT_GT(occupied.shadow_voxels, 0) << occupied.message;
  // Inside the box, 2 cm behind its visible faces: unknown, so occupied.
  EXPECT_GT(ShadowFraction(obstacle, 0.02, occupied), 0.95);
  // Behind the target and under the table: not.
  EXPECT_LT(ShadowFraction(target, 0.03, occupied), 0.01);
  EXPECT_LT(ShadowFraction(support, 0.05, occupied), 0.01);

  ObstacleMapOptions o;
  o.unknown_occupied = false;
  const ObstacleMapResult free = BuildObstacleMap(s.cloud_C, s.labels, o);
  EXPECT_EQ(free.shadow_voxels, 0);
  EXPECT_LT(ShadowFraction(obstacle, 0.02, free), 0.01);
  // Still unknown in the octree (but where 2 cm along the ray leaves the box near its edges).
  int unknown = 0;
  for (const auto& p : obstacle)
    unknown += free.map.At(p + 0.02 * p.normalized()) == Occupancy::kUnknown;
  EXPECT_GT(unknown, 0.9 * static_cast<double>(obstacle.size()));
  // The octree is the same either way; only the export differs.
  EXPECT_EQ(free.map.num_leaves(), occupied.map.num_leaves());
  EXPECT_EQ(free.occupied_voxels, occupied.occupied_voxels);
}

TEST(BuildObstacleMapTest, RoiLimitsTheExportedVoxels) {
  const Scene s = MakeScene();
  ObstacleMapOptions o;
  o.roi_C = Eigen::AlignedBox3d(s.target_C - Eigen::Vector3d::Constant(0.15),
                                s.target_C + Eigen::Vector3d::Constant(0.15));
  const ObstacleMapResult all = BuildObstacleMap(s.cloud_C, s.labels);
  const ObstacleMapResult roi = BuildObstacleMap(s.cloud_C, s.labels, o);
  ASSERT_GT(roi.voxels_C.size(), 100u) << roi.message;
  EXPECT_LT(roi.voxels_C.size(), all.voxels_C.size());
  for (const auto& c : roi.voxels_C.centers_W) ASSERT_TRUE(o.roi_C->contains(c));
  // Everything the full export has inside the ROI is there.
  const std::set<Index> in = VoxelSet(roi.voxels_C);
  for (const auto& c : all.voxels_C.centers_W) {
    if (o.roi_C->contains(c)) {
      EXPECT_TRUE(in.count(VoxelOf(c, 0.005)));
    }
  }
}

TEST(BuildObstacleMapTest, BtFileReadsBackWithOctomapAndSameLeaves) {
  const Scene s = MakeScene();
  const ObstacleMapResult r = BuildObstacleMap(s.cloud_C, s.labels);
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("primgrasp_obstacle_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "obstacles.bt").string();
  r.map.WriteBt(path);
  octomap::OcTree tree(0.1);
  ASSERT_TRUE(tree.readBinary(path));
  EXPECT_DOUBLE_EQ(tree.getResolution(), 0.005);
  EXPECT_EQ(tree.getNumLeafNodes(), r.map.num_leaves());
  const model::OccupiedVoxels loaded = LoadObstacleVoxels(path);
  EXPECT_EQ(loaded.size(), static_cast<size_t>(r.occupied_voxels));
  EXPECT_EQ(loaded.centers_W, r.map.OccupiedLeaves().centers_W);
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir),
                          std::filesystem::directory_iterator()),
            1);  // no temporary file left
  std::filesystem::remove_all(dir);
}

TEST(BuildObstacleMapTest, UnwritablePathGivesAClearErrorAndNoFile) {
  const Scene s = MakeScene();
  const ObstacleMapResult r = BuildObstacleMap(s.cloud_C, s.labels);
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("primgrasp_obstacle_bad_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string missing = (dir / "no_such_dir" / "obstacles.bt").string();
  EXPECT_THROW_MESSAGE(r.map.WriteBt(missing), "no_such_dir/obstacles.bt");
  std::ofstream((dir / "a_file").string()) << "x";
  const std::string under_file = (dir / "a_file" / "obstacles.bt").string();
  EXPECT_THROW_MESSAGE(r.map.WriteBt(under_file), "a_file/obstacles.bt");
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir),
                          std::filesystem::directory_iterator()),
            1);  // only a_file
  EXPECT_THROW_MESSAGE(LoadObstacleVoxels(missing), "no such file");
  EXPECT_THROW_MESSAGE(LoadObstacleVoxels((dir / "a_file").string()), "not an OctoMap");
  std::filesystem::remove_all(dir);
}

TEST(BuildObstacleMapTest, FarPointsOnlyClearSpaceAndBadInputThrows) {
  PointCloud c;
  c.points.emplace_back(1.f, 0.f, 3.f);  // beyond the 2 m default, elsewhere
  c.points.emplace_back(0.f, 0.f, 1.f);
  const ObstacleMapResult r = BuildObstacleMap(c, {});
  EXPECT_EQ(r.beyond_range, 1);
  EXPECT_EQ(r.map.At({0, 0, 1.0}), Occupancy::kOccupied);
  EXPECT_EQ(r.map.At({0, 0, 0.5}), Occupancy::kFree);
  EXPECT_EQ(r.map.At({0.5, 0, 1.5}), Occupancy::kFree);           // on the far point's ray
  EXPECT_EQ(r.map.At({0.75, 0, 2.25}), Occupancy::kUnknown);      // beyond 2 m on it
  EXPECT_EQ(r.map.At({0.002, 0.002, 1.5}), Occupancy::kUnknown);  // the near point's shadow
  EXPECT_GT(r.shadow_voxels, 0);

  EXPECT_THROW_MESSAGE(BuildObstacleMap(c, {PointLabel::kTarget}), "one per point");
  ObstacleMapOptions o;
  o.resolution = 0;
  EXPECT_THROW_MESSAGE(BuildObstacleMap(c, {}, o), "resolution");
  o = {};
  o.roi_C = Eigen::AlignedBox3d();  // empty
  std::string error;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("roi_C"), std::string::npos) << error;

  EXPECT_THROW_MESSAGE(ObstacleMap(-0.01), "resolution.*-0.01");

  const ObstacleMapResult empty = BuildObstacleMap(PointCloud{}, {});
  EXPECT_TRUE(empty.voxels_C.empty());
  EXPECT_EQ(empty.map.num_leaves(), 0u);
}

}  // namespace
}  // namespace perception
