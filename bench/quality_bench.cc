// Grasp quality: one evaluation of 3, 7 and 12 contacts at 8 cone edges, the
// fast path against the plain qhull reference, with and without the volume,
// and what qhull's options cost for the volume hull.
//   build/quality_bench --benchmark_filter=Quality
// Each grasp set is 16 random force-closure grasps (contacts on a 5 cm sphere,
// normals ~inward); the benchmark cycles through them.

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "planning/quality.h"

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

namespace {

using planning::Contact;
using planning::QualityOptions;

std::vector<Contact> RandomGrasp(std::mt19937& rng, int n, double mu) {
  std::normal_distribution<double> gauss;
  std::vector<Contact> cs;
  for (int i = 0; i < n; ++i) {
    Eigen::Vector3d p(gauss(rng), gauss(rng), gauss(rng));
    p = 0.05 * p.normalized();
    const Eigen::Vector3d noise(gauss(rng), gauss(rng), gauss(rng));
    cs.push_back({p, (-p.normalized() + 0.3 * noise).normalized(), mu});
  }
  return cs;
}

// 16 grasps of n contacts that have force closure (or, with `closure` false,
// that have none).
const std::vector<std::vector<Contact>>& Grasps(int n, bool closure = true) {
  static std::vector<std::vector<Contact>> sets[2][13];
  auto& set = sets[closure][n];
  if (set.empty()) {
    std::mt19937 rng(1000 + n);
    QualityOptions o;
    o.compute_volume = false;
    const double mu = n <= 3 ? 1.0 : 0.5;
    while (set.size() < 16) {
      std::vector<Contact> g = RandomGrasp(rng, n, closure ? mu : 0.2);
      if (planning::EvaluateQuality(g, o).force_closure == closure)
        set.push_back(g);
    }
  }
  return set;
}

void Evaluate(benchmark::State& state, bool reference, bool volume,
              bool closure = true) {
  const auto& grasps = Grasps(static_cast<int>(state.range(0)), closure);
  QualityOptions o;
  o.edges = 8;
  o.compute_volume = volume;
  size_t i = 0;
  for (auto _ : state) {
    const auto& g = grasps[i++ % grasps.size()];
    const planning::QualityResult r =
        reference ? planning::EvaluateQualityReference(g, o)
                  : planning::EvaluateQuality(g, o);
    benchmark::DoNotOptimize(r.epsilon);
    if (r.force_closure != closure) state.SkipWithError("closure changed");
  }
}

void BM_QualityFast(benchmark::State& state) { Evaluate(state, false, false); }
void BM_QualityFastWithVolume(benchmark::State& state) {
  Evaluate(state, false, true);
}
void BM_QualityReference(benchmark::State& state) {
  Evaluate(state, true, false);
}
void BM_QualityReferenceWithVolume(benchmark::State& state) {
  Evaluate(state, true, true);
}
void BM_QualityFastNoClosure(benchmark::State& state) {
  Evaluate(state, false, false, false);
}

BENCHMARK(BM_QualityFast)
    ->Arg(3)
    ->Arg(7)
    ->Arg(12)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_QualityFastWithVolume)
    ->Arg(3)
    ->Arg(7)
    ->Arg(12)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_QualityReference)
    ->Arg(3)
    ->Arg(7)
    ->Arg(12)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_QualityReferenceWithVolume)
    ->Arg(3)
    ->Arg(7)
    ->Arg(12)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_QualityFastNoClosure)
    ->Arg(3)
    ->Arg(7)
    ->Arg(12)
    ->Unit(benchmark::kMicrosecond);

// The volume hull alone under qhull options: default (merged facets), Q0 (no
// merging, what the fast path tries first), Qt (triangulated output), QJ
// (joggled input). 7 contacts x 8 edges.
const char* const kQhullOptions[] = {"qhull", "qhull Q0", "qhull Qt",
                                     "qhull QJ"};

void BM_QhullVolume(benchmark::State& state) {
  const auto& grasps = Grasps(7);
  std::vector<std::vector<coordT>> points;
  for (const auto& g : grasps) {
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (const Contact& k : g) c += k.p_W / static_cast<double>(g.size());
    double rho = 0;
    for (const Contact& k : g) rho = std::max(rho, (k.p_W - c).norm());
    std::vector<coordT> xs;
    for (const planning::Wrench& w : planning::GraspWrenches(g, 8, c, rho)) {
      xs.insert(xs.end(), w.data(), w.data() + 6);
    }
    points.push_back(xs);
  }
  std::string command = kQhullOptions[state.range(0)];
  state.SetLabel(command);
  FILE* devnull = std::fopen("/dev/null", "w");
  size_t i = 0;
  for (auto _ : state) {
    std::vector<coordT>& xs = points[i++ % points.size()];
    qhT qh_struct;
    qhT* qh = &qh_struct;
    qh_zero(qh, devnull);
    const int exitcode =
        qh_new_qhull(qh, 6, static_cast<int>(xs.size() / 6), xs.data(), False,
                     command.data(), nullptr, devnull);
    if (exitcode == 0) {
      qh_getarea(qh, qh->facet_list);
      benchmark::DoNotOptimize(qh->totvol);
    }
    qh_freeqhull(qh, !qh_ALL);
    int curlong = 0, totlong = 0;
    qh_memfreeshort(qh, &curlong, &totlong);
    if (exitcode != 0) state.SkipWithError("qhull failed");
  }
  std::fclose(devnull);
}
BENCHMARK(BM_QhullVolume)->DenseRange(0, 3)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
