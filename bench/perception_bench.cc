// Load and clean the PCL mug scene (640x480 stereo cloud, 209,280 finite points).
// Run: build/perception_bench (needs ../shared/data/clouds).

#include <benchmark/benchmark.h>

#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "perception/clean_cloud.h"
#include "perception/clusters.h"
#include "perception/fit_primitives.h"
#include "perception/load_cloud.h"
#include "perception/object_mesh.h"
#include "perception/obstacle_map.h"
#include "perception/support_plane.h"
#include "tests/perception/synthetic_view.h"

namespace {

const std::string kMug = std::string(PRIMGRASP_BENCH_SHARED_DIR) +
                         "/data/clouds/pcl_table_scene_mug_stereo_textured.pcd";

// Marks the benchmark skipped, naming the file, when the PCL mug scene is absent.
bool SkipWithoutMug(benchmark::State& state) {
  if (std::filesystem::exists(kMug)) return false;
  state.SkipWithError(("missing " + kMug).c_str());
  return true;
}

void BM_LoadMugScene(benchmark::State& state) {
  if (SkipWithoutMug(state)) return;
  for (auto _ : state) benchmark::DoNotOptimize(perception::LoadCloud(kMug));
}
BENCHMARK(BM_LoadMugScene)->Unit(benchmark::kMillisecond);

void BM_CleanMugScene(benchmark::State& state) {
  if (SkipWithoutMug(state)) return;
  const perception::PointCloud cloud = perception::LoadCloud(kMug).cloud;
  perception::CleanResult r;
  for (auto _ : state) {
    r = perception::CleanCloud(cloud);
    benchmark::DoNotOptimize(r);
  }
  state.counters["crop"] = static_cast<double>(r.after_crop);
  state.counters["voxel"] = static_cast<double>(r.after_voxel);
  state.counters["outliers"] = static_cast<double>(r.after_outliers);
  state.counters["out"] = static_cast<double>(r.cloud.size());
}
BENCHMARK(BM_CleanMugScene)->Unit(benchmark::kMillisecond);

// The same with 8 neighbours for the normals instead of the 1.5 cm radius.
void BM_CleanMugSceneNormalK8(benchmark::State& state) {
  if (SkipWithoutMug(state)) return;
  const perception::PointCloud cloud = perception::LoadCloud(kMug).cloud;
  perception::CleanOptions o;
  o.normal_k = 8;
  for (auto _ : state) benchmark::DoNotOptimize(perception::CleanCloud(cloud, o));
}
BENCHMARK(BM_CleanMugSceneNormalK8)->Unit(benchmark::kMillisecond);

// BuildObjectMesh of a synthetic single view (0.8 m, 40° elevation, 3 mm spacing, 1.5 mm axial
// noise) of a mug: a cylinder r = 40 mm, h = 100 mm with a box handle, on a table. Arguments: the
// cell size (mm), and 1 to simplify the surface (the default), 0 to keep it as extracted.
void BM_ObjectMeshMug(benchmark::State& state) {
  namespace t = perception::testing;
  const double kPi = 3.14159265358979323846;
  auto prim = [](model::Shape shape, const Eigen::Vector3d& p_W) {
    model::Primitive p{"p", std::move(shape), Eigen::Isometry3d::Identity(), {}, {}};
    p.X_WP.translation() = p_W;
    return p;
  };
  const std::vector<model::Primitive> truth_W{
      prim(model::Cylinder(0.04, 0.10), {0, 0, 0.05}),
      prim(model::Box(0.03, 0.012, 0.07), {0.052, 0, 0.05})};
  const Eigen::Isometry3d X_WC = t::LookAt({0.01, 0, 0.05}, 0.8, 40 * kPi / 180, 1.0);
  const Eigen::Isometry3d X_CW = X_WC.inverse();
  const std::vector<model::Primitive> truth_C = t::Transformed(truth_W, X_CW);
  std::mt19937 rng(4);
  const perception::PointCloud cloud =
      t::SingleView(truth_C, X_CW * Eigen::Vector3d(0.01, 0, 0.05), 0.09, 0.003, 0.0015, &rng);
  Eigen::Vector4d plane;
  plane << X_CW.linear() * Eigen::Vector3d::UnitZ(), X_WC.translation().z();
  perception::ObjectMeshOptions o;
  o.cell_size = state.range(0) * 1e-3;
  if (state.range(1) == 0) o.simplify_error = 0;
  perception::ObjectMeshResult r;
  for (auto _ : state) {
    r = perception::BuildObjectMesh(cloud, truth_C, plane, o);
    benchmark::DoNotOptimize(r);
  }
  state.counters["points"] = static_cast<double>(cloud.size());
  state.counters["triangles"] = static_cast<double>(r.mesh_C.triangles.size());
  state.counters["closed"] = r.reconstructed ? 1 : 0;
}
BENCHMARK(BM_ObjectMeshMug)
    ->Args({3, 1})
    ->Args({4, 0})
    ->Args({4, 1})
    ->Args({5, 1})
    ->Unit(benchmark::kMillisecond);

// BuildObstacleMap of the cleaned PCL mug scene: the mug (the largest cluster) is the target, the
// table's inliers the support, the rest obstacles.
void BM_ObstacleMapMugScene(benchmark::State& state) {
  if (SkipWithoutMug(state)) return;
  const perception::PointCloud cloud =
      perception::CleanCloud(perception::LoadCloud(kMug).cloud).cloud;
  const perception::SupportResult support = perception::FindSupport(cloud);
  const perception::ClusterResult clusters = perception::ClusterObjects(support.above);
  std::vector<perception::PointLabel> labels(cloud.size(), perception::PointLabel::kObstacle);
  for (int i : support.inliers) labels[i] = perception::PointLabel::kSupport;
  if (!clusters.objects.empty()) {
    for (int k : clusters.object_indices[0]) {
      labels[support.above_indices[k]] = perception::PointLabel::kTarget;
    }
  }
  perception::ObstacleMapOptions o;
  o.unknown_occupied = state.range(0) != 0;
  perception::ObstacleMapResult r;
  for (auto _ : state) {
    r = perception::BuildObstacleMap(cloud, labels, o);
    benchmark::DoNotOptimize(r);
  }
  state.counters["points"] = static_cast<double>(cloud.size());
  state.counters["leaves"] = static_cast<double>(r.map.num_leaves());
  state.counters["occupied"] = r.occupied_voxels;
  state.counters["shadow"] = r.shadow_voxels;
  state.counters["target"] = r.target_points;
}
BENCHMARK(BM_ObstacleMapMugScene)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond);

// FitPrimitives on the mug's cluster (load, clean, support and clusters run once, untimed).
void BM_FitMugCluster(benchmark::State& state) {
  if (SkipWithoutMug(state)) return;
  const perception::PointCloud cloud =
      perception::CleanCloud(perception::LoadCloud(kMug).cloud).cloud;
  const perception::SupportResult support = perception::FindSupport(cloud);
  const perception::ClusterResult clusters = perception::ClusterObjects(support.above);
  if (!support.found || clusters.objects.empty()) {
    state.SkipWithError("no support or no cluster in the mug scene");
    return;
  }
  perception::FitOptions options;
  options.pcl_iterations = static_cast<int>(state.range(0));
  perception::FitResult r;
  for (auto _ : state) {
    r = perception::FitPrimitives(clusters.objects[0], support.plane, options);
    benchmark::DoNotOptimize(r);
  }
  state.counters["points"] = static_cast<double>(clusters.objects[0].size());
  state.counters["primitives"] = static_cast<double>(r.primitives.size());
}
// The defaults (PCL's models with 200 iterations), and without PCL's models.
BENCHMARK(BM_FitMugCluster)->Arg(200)->Arg(0)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
