// Load, clean and fit the PCL mug scene (640x480 stereo cloud, 209,280 finite points).
// Run: build/perception_bench (needs ../shared/data/clouds).

#include <benchmark/benchmark.h>

#include <filesystem>
#include <string>

#include "perception/clean_cloud.h"
#include "perception/clusters.h"
#include "perception/fit_primitives.h"
#include "perception/load_cloud.h"
#include "perception/support_plane.h"

namespace {

const std::string kMug = std::string(PRIMGRASP_BENCH_SHARED_DIR) +
                         "/data/clouds/pcl_table_scene_mug_stereo_textured.pcd";

void BM_LoadMugScene(benchmark::State& state) {
  if (!std::filesystem::exists(kMug)) {
    state.SkipWithError(("missing " + kMug).c_str());
    return;
  }
  for (auto _ : state) benchmark::DoNotOptimize(perception::LoadCloud(kMug));
}
BENCHMARK(BM_LoadMugScene)->Unit(benchmark::kMillisecond);

void BM_CleanMugScene(benchmark::State& state) {
  if (!std::filesystem::exists(kMug)) {
    state.SkipWithError(("missing " + kMug).c_str());
    return;
  }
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
  if (!std::filesystem::exists(kMug)) {
    state.SkipWithError(("missing " + kMug).c_str());
    return;
  }
  const perception::PointCloud cloud = perception::LoadCloud(kMug).cloud;
  perception::CleanOptions o;
  o.normal_k = 8;
  for (auto _ : state) benchmark::DoNotOptimize(perception::CleanCloud(cloud, o));
}
BENCHMARK(BM_CleanMugSceneNormalK8)->Unit(benchmark::kMillisecond);

// FitPrimitives on the mug's cluster (load, clean, support and clusters run once, untimed).
void BM_FitMugCluster(benchmark::State& state) {
  if (!std::filesystem::exists(kMug)) {
    state.SkipWithError(("missing " + kMug).c_str());
    return;
  }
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
