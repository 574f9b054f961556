// The synthetic scene generator's speed: ray casting one 640x480 frame of a four-object scene
// (with the table and clutter), and drawing whole scenes.
// Run: build/sim_bench

#include <benchmark/benchmark.h>

#include "sim/render_depth.h"
#include "sim/scene_generator.h"

namespace {

sim::GeneratedScene FourObjects() {
  sim::GeneratorOptions o;
  o.min_objects = o.max_objects = 4;
  return sim::GenerateScene(o, 1);
}

void BM_RenderDepth4Objects(benchmark::State& state) {
  const sim::GeneratedScene g = FourObjects();
  sim::DepthNoise noise;
  noise.enabled = state.range(0) != 0;
  int primitives = 0;
  for (const auto& o : g.truth_C.objects) primitives += static_cast<int>(o.primitives.size());
  for (const auto& o : g.truth_C.obstacles) primitives += static_cast<int>(o.primitives.size());
  sim::OrganizedCloud c;
  for (auto _ : state) {
    c = sim::RenderDepth(g.truth_C, Eigen::Isometry3d::Identity(), {}, noise, 7);
    benchmark::DoNotOptimize(c);
  }
  state.counters["primitives"] = primitives;
  state.counters["returns"] = c.CountValid();
}
BENCHMARK(BM_RenderDepth4Objects)->Arg(0)->Arg(1)->ArgName("noise")->Unit(benchmark::kMillisecond);

void BM_GenerateScene(benchmark::State& state) {
  uint64_t seed = 0;
  int attempts = 0, scenes = 0;
  for (auto _ : state) {
    const sim::GeneratedScene g = sim::GenerateScene(sim::GeneratorOptions(), seed++);
    attempts += g.attempts;
    ++scenes;
    benchmark::DoNotOptimize(g);
  }
  state.counters["attempts/scene"] = static_cast<double>(attempts) / scenes;
}
BENCHMARK(BM_GenerateScene)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
