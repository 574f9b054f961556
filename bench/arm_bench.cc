// The arm: closed-form IK of one flange pose (all solutions, each checked by FK), and a Reach
// query in a workbench like data/worlds/workbench_mug.yaml (bench and two boxes as primitives),
// without and with a previous configuration.
//   build/arm_bench
// Poses are FK of 64 random joint vectors within the limits (seed 5); the benchmark cycles
// through them.

#include <benchmark/benchmark.h>

#include <random>
#include <string>
#include <vector>

#include "arm/arm_model.h"
#include "planning/arm_reach.h"

namespace {

const arm::ArmModel& Puma() {
  static const arm::ArmModel a =
      arm::ArmModel::Load(std::string(PRIMGRASP_BENCH_DATA_DIR) + "/arms/puma560");
  return a;
}

std::vector<arm::JointVector> RandomJoints(int n) {
  std::mt19937 rng(5);
  std::vector<arm::JointVector> out;
  for (int k = 0; k < n; ++k) {
    arm::JointVector q;
    for (int i = 0; i < 6; ++i)
      q[i] = std::uniform_real_distribution<double>(Puma().lower()[i], Puma().upper()[i])(rng);
    out.push_back(q);
  }
  return out;
}

Eigen::Isometry3d Translation(double x, double y, double z) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() << x, y, z;
  return X;
}

void BM_InverseKinematics(benchmark::State& state) {
  std::vector<Eigen::Isometry3d> poses;
  for (const auto& q : RandomJoints(64)) poses.push_back(Puma().ForwardKinematics(q));
  size_t i = 0;
  for (auto _ : state)
    benchmark::DoNotOptimize(Puma().InverseKinematics(poses[i++ % poses.size()]));
}
BENCHMARK(BM_InverseKinematics);

void BM_ReachWorkbench(benchmark::State& state) {
  const bool with_previous = state.range(0) != 0;
  const Eigen::Isometry3d X_WB = Translation(-0.62, 0, 0.22), X_FH = Translation(0, 0, 0.139);
  const std::vector<model::Primitive> boxes = {
      {"bench", model::Box(1.0, 1.0, 0.45), Translation(0, 0, -0.225), std::nullopt, std::nullopt},
      {"toolbox", model::Box(0.3, 0.16, 0.2), Translation(0.1, 0.32, 0.1), std::nullopt,
       std::nullopt},
      {"crate", model::Box(0.18, 0.18, 0.18), Translation(0.25, -0.28, 0.09), std::nullopt,
       std::nullopt}};
  const planning::ArmReach reach(Puma(), X_WB, X_FH, {}, boxes);
  const auto joints = RandomJoints(64);
  std::vector<Eigen::Isometry3d> palms;
  for (const auto& q : joints) palms.push_back(X_WB * Puma().ForwardKinematics(q) * X_FH);
  size_t i = 0;
  for (auto _ : state) {
    const size_t k = i++ % palms.size();
    const Eigen::VectorXd previous = joints[k];
    benchmark::DoNotOptimize(reach.Reach(palms[k], with_previous ? &previous : nullptr));
  }
}
BENCHMARK(BM_ReachWorkbench)->Arg(0)->Arg(1);

}  // namespace

BENCHMARK_MAIN();
