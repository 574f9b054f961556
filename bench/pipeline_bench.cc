// The whole job on one 640x480 frame: perception (every stage), the obstacle octrees and the
// planner. Each case reports its stages' times as counters (seconds, wall clock, last iteration).
//
// BM_FitMugFrame: FitSceneFile on the PCL mug scene (../shared/data/clouds), meshes included.
// BM_WholeJob/N/T: a generated frame with N objects (sim::GenerateScene, fixed seed) on T threads,
// as `primgrasp plan CLOUD --threads T` does it: FitCloud; the obstacles (the scene's octree cast
// once and each object's obstacle map from it, beside the meshes' collision trees); then each
// object's plan.

#include <benchmark/benchmark.h>

#include <chrono>
#include <ctime>
#include <filesystem>
#include <string>

#include "hand/hand_model.h"
#include "perception/obstacle_map.h"
#include "perception/scene_fit.h"
#include "pipeline/grasp_scene.h"
#include "pipeline/plan_cloud.h"
#include "pipeline/scene_obstacles.h"
#include "planning/planner.h"
#include "sim/scene_generator.h"

namespace {

const std::string kMug = std::string(PRIMGRASP_BENCH_SHARED_DIR) +
                         "/data/clouds/pcl_table_scene_mug_stereo_textured.pcd";

double Since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// CPU seconds of the whole process (every thread) since `c0`: the work of a stage, which a busy
// machine does not inflate as it does wall time (with one thread, about the wall time on a quiet
// machine).
double CpuSince(std::clock_t c0) { return static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC; }

void StageCounters(const perception::SceneFitResult& r, benchmark::State* state) {
  state->counters["load_s"] = r.seconds_load;
  state->counters["clean_s"] = r.seconds_clean;
  state->counters["voxel_s"] = r.clean.seconds_voxel;
  state->counters["outliers_s"] = r.clean.seconds_outliers;
  state->counters["normals_s"] = r.clean.seconds_normals;
  state->counters["support_s"] = r.seconds_support;
  state->counters["clusters_s"] = r.seconds_cluster;
  state->counters["primitives_s"] = r.seconds_fit;
  state->counters["meshes_s"] = r.seconds_mesh;
  state->counters["objects"] = static_cast<double>(r.objects.size());
}

void BM_FitMugFrame(benchmark::State& state) {
  if (!std::filesystem::exists(kMug)) {
    state.SkipWithError(("missing " + kMug).c_str());
    return;
  }
  perception::SceneFitResult r;
  for (auto _ : state) {
    r = perception::FitSceneFile(kMug);
    benchmark::DoNotOptimize(r);
  }
  StageCounters(r, &state);
}
BENCHMARK(BM_FitMugFrame)->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_WholeJob(benchmark::State& state) {
  sim::GeneratorOptions g;
  g.min_objects = g.max_objects = static_cast<int>(state.range(0));
  const int threads = static_cast<int>(state.range(1));
  const sim::GeneratedScene scene = sim::GenerateScene(g, 7);
  perception::PointCloud cloud;
  for (const auto& p : scene.cloud.points) {
    if (p.allFinite()) cloud.points.push_back(p);
  }
  const hand::HandModel hand = hand::HandModel::Load(hand::BundledHandDir());
  planning::PlannerOptions options;
  options.threads = threads;
  const pipeline::CloudPlanOptions settings;  // plan CLOUD's defaults (robust ranking)
  perception::SceneFitOptions fit_options;
  fit_options.threads = threads;
  double fit_s = 0, maps_s = 0, octrees_s = 0, trees_s = 0, plan_s = 0, fit_cpu = 0, maps_cpu = 0,
         plan_cpu = 0;
  int force_closure = 0, objects = 0;
  for (auto _ : state) {
    auto t0 = std::chrono::steady_clock::now();
    std::clock_t c0 = std::clock();
    perception::SceneFitResult fit = perception::FitCloud(cloud, fit_options);
    fit_s = Since(t0);
    fit_cpu = CpuSince(c0);
    options.generation.support = pipeline::SupportOf(fit.scene);  // plan CLOUD's table rules
    force_closure = 0;
    objects = static_cast<int>(fit.objects.size());
    t0 = std::chrono::steady_clock::now();
    c0 = std::clock();
    // The reconstructed meshes as plan CLOUD has them (it writes each and reads it back; here
    // they stay in memory): each target's object, and every other target's obstacle.
    pipeline::MeshCache meshes;
    std::vector<int> targets;
    for (int t = 0; t < objects; ++t) {
      fit.scene.objects[t].mesh_path = "memory:" + fit.scene.objects[t].name;
      meshes[fit.scene.objects[t].mesh_path] = fit.objects[t].mesh.mesh_C;
      targets.push_back(t);
    }
    std::vector<planning::GraspScene> scenes;
    for (int t : targets) {
      scenes.push_back(pipeline::MakeGraspScene(fit.scene, fit.scene.objects[t], &meshes));
    }
    // plan CLOUD's obstacles: the octrees beside the meshes' collision trees.
    const pipeline::SceneObstacles obstacles = pipeline::BuildSceneObstacles(
        fit.cloud, fit.labels, fit.scene, targets, perception::ObstacleMapOptions{},
        pipeline::kDefaultRoiMargin, pipeline::SupportOf(fit.scene), &scenes, &meshes, threads);
    maps_s = Since(t0);
    maps_cpu = CpuSince(c0);
    octrees_s = obstacles.seconds_octrees;
    trees_s = obstacles.seconds_meshes;
    t0 = std::chrono::steady_clock::now();
    c0 = std::clock();
    for (int t = 0; t < objects; ++t) {
      const planning::ObjectPlan plan = pipeline::PlanFittedObject(
          fit.scene, fit.scene, t, scenes[t], hand, options, settings, &meshes);
      force_closure += plan.stats.force_closure;
    }
    plan_s = Since(t0);
    plan_cpu = CpuSince(c0);
    StageCounters(fit, &state);
  }
  state.counters["fit_s"] = fit_s;
  state.counters["obstacles_s"] = maps_s;
  state.counters["octrees_s"] = octrees_s;
  state.counters["trees_s"] = trees_s;
  state.counters["planning_s"] = plan_s;
  state.counters["all_s"] = fit_s + maps_s + plan_s;
  state.counters["fit_cpu_s"] = fit_cpu;
  state.counters["obstacles_cpu_s"] = maps_cpu;
  state.counters["planning_cpu_s"] = plan_cpu;
  state.counters["all_cpu_s"] = fit_cpu + maps_cpu + plan_cpu;
  state.counters["force_closure"] = force_closure;
  state.counters["points"] = static_cast<double>(cloud.size());
}
// {objects, threads}: one thread, and both cores of the 2-core machines the issue names.
BENCHMARK(BM_WholeJob)->Args({3, 1})->Args({3, 2})->Unit(benchmark::kMillisecond)->Iterations(2);

}  // namespace

BENCHMARK_MAIN();
