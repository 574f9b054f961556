// Render times of the headless canvas: a 640x480 picture of a ~20k-triangle mesh (the size of an
// object mesh with the Barrett hand closed on it), a point cloud, translucency, PNG writing.

#include <benchmark/benchmark.h>

#include <random>

#include "model/mesh.h"
#include "model/shapes.h"
#include "viz/canvas.h"

namespace {

// A sphere of 142 segments and 71 rings: 2 * 142 + 69 * 284 = 19880 triangles, most of the view.
model::TriangleMesh BigMesh() { return model::Tessellate(model::Sphere(0.1), 142); }

viz::Camera View() {
  return viz::Camera::LookAt(Eigen::Vector3d(0.25, -0.3, 0.2), Eigen::Vector3d::Zero(),
                             Eigen::Vector3d::UnitZ(), 640, 480, 0.7);
}

void BM_Mesh20k(benchmark::State& state) {
  const model::TriangleMesh mesh = BigMesh();
  const int supersampling = static_cast<int>(state.range(0));
  for (auto _ : state) {
    viz::Canvas canvas(View(), {245, 245, 245}, supersampling);
    canvas.DrawMesh(mesh, viz::Color{120, 160, 215});
    canvas.DrawText("title", 10, 10);
    benchmark::DoNotOptimize(canvas.Finish());
  }
  state.counters["triangles"] = static_cast<double>(mesh.triangles.size());
}
BENCHMARK(BM_Mesh20k)->Arg(1)->Arg(2)->Arg(3)->Unit(benchmark::kMillisecond);

// The parts of BM_Mesh20k/2: a fresh canvas (allocating and clearing the supersampled colour and
// depth buffers), and Finish alone (outline, downsample, text).
void BM_NewCanvas(benchmark::State& state) {
  for (auto _ : state) {
    viz::Canvas canvas(View());
    benchmark::DoNotOptimize(&canvas);
  }
}
BENCHMARK(BM_NewCanvas)->Unit(benchmark::kMillisecond);

void BM_FinishOnly(benchmark::State& state) {
  viz::Canvas canvas(View());
  canvas.DrawMesh(BigMesh(), viz::Color{120, 160, 215});
  canvas.DrawText("title", 10, 10);
  for (auto _ : state) benchmark::DoNotOptimize(canvas.Finish());
}
BENCHMARK(BM_FinishOnly)->Unit(benchmark::kMillisecond);

void BM_Mesh20kTranslucent(benchmark::State& state) {
  const model::TriangleMesh mesh = BigMesh();
  for (auto _ : state) {
    viz::Canvas canvas(View());
    canvas.DrawMesh(mesh, viz::Color{120, 160, 215}, 0.5);
    benchmark::DoNotOptimize(canvas.Finish());
  }
}
BENCHMARK(BM_Mesh20kTranslucent)->Unit(benchmark::kMillisecond);

void BM_Cloud(benchmark::State& state) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> uni(-0.1, 0.1);
  std::vector<Eigen::Vector3d> cloud(static_cast<size_t>(state.range(0)));
  for (auto& p : cloud) p = Eigen::Vector3d(uni(rng), uni(rng), uni(rng));
  for (auto _ : state) {
    viz::Canvas canvas(View());
    canvas.DrawPoints(cloud, {viz::Color{40, 40, 40}}, 1);
    benchmark::DoNotOptimize(canvas.Finish());
  }
}
BENCHMARK(BM_Cloud)->Arg(100000)->Unit(benchmark::kMillisecond);

void BM_Balls(benchmark::State& state) {
  for (auto _ : state) {
    viz::Canvas canvas(View());
    for (int i = 0; i < 100; ++i) {
      const Eigen::Vector3d p(0.001 * i, 0, 0);
      canvas.DrawBall(p, 0.005, viz::Color{230, 200, 40});
      canvas.DrawArrow(p, p + Eigen::Vector3d(0, 0, 0.05), viz::Color{200, 50, 40});
    }
    benchmark::DoNotOptimize(canvas.Finish());
  }
}
BENCHMARK(BM_Balls)->Unit(benchmark::kMillisecond);

void BM_WritePng(benchmark::State& state) {
  viz::Canvas canvas(View());
  canvas.DrawMesh(BigMesh(), viz::Color{120, 160, 215});
  const viz::Image image = canvas.Finish();
  for (auto _ : state) viz::WritePng("/tmp/primgrasp_viz_bench.png", image);
}
BENCHMARK(BM_WritePng)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
