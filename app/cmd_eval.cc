// `primgrasp eval [--count N] [--seed S] [--out DIR] [--kinds ...] [--threads N]`: generates
// synthetic scenes with known shapes (sim/), fits each one (perception/) and prints how well the
// fit matches the truth per primitive type (app/fit_eval.h; docs/perception.md "Evaluation").

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <string>
#include <system_error>
#include <thread>
#include <vector>

#include "app/commands.h"
#include "app/fit_eval.h"
#include "app/progress.h"
#include "model/atomic_file.h"
#include "model/parallel_for.h"
#include "model/scene.h"
#include "perception/scene_fit.h"
#include "sim/pcd_writer.h"
#include "sim/scene_generator.h"

namespace app {
namespace {

struct EvalArgs {
  int count = 20;
  uint64_t seed = 1;
  std::string out_dir;
  std::vector<std::string> kinds;  // empty: all
  int threads = 0;                 // 0: all cores
};

// What one scene gave.
struct SceneRun {
  uint64_t seed = 0;
  std::vector<std::string> kinds;
  SceneEvaluation evaluation;
  double seconds = 0;  // the fit (stages 2-5), wall time
  std::string fit_message;
};

// The generated cloud as the loader would give it: the finite points only.
perception::PointCloud ToPointCloud(const sim::OrganizedCloud& organized) {
  perception::PointCloud cloud;
  cloud.points.reserve(organized.points.size());
  for (const auto& p : organized.points)
    if (p.allFinite()) cloud.points.push_back(p);
  return cloud;
}

// The fitter's options for a generated scene: the defaults of `primgrasp fit` (the scene's own
// up direction is not given: FindSupport's default takes views down to 80 degrees), no meshes.
perception::SceneFitOptions FitOptionsFor(const sim::GeneratedScene&) {
  perception::SceneFitOptions o;
  o.build_meshes = false;
  return o;
}

std::string SceneDir(const std::string& out_dir, int index) {
  std::ostringstream name;
  name << "scene_" << std::setw(3) << std::setfill('0') << index;
  return (std::filesystem::path(out_dir) / name.str()).string();
}

SceneRun RunScene(const EvalArgs& args, const sim::GeneratorOptions& generator, int index) {
  SceneRun run;
  run.seed = args.seed + static_cast<uint64_t>(index);
  const sim::GeneratedScene scene = sim::GenerateScene(generator, run.seed);
  run.kinds = scene.kinds;
  const perception::PointCloud cloud = ToPointCloud(scene.cloud);
  const auto start = std::chrono::steady_clock::now();
  const perception::SceneFitResult fit = perception::FitCloud(cloud, FitOptionsFor(scene));
  run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  run.fit_message = fit.message;
  run.evaluation = EvaluateFit(scene.truth_C, fit.scene);
  if (!args.out_dir.empty()) {
    const std::string dir = SceneDir(args.out_dir, index);
    std::filesystem::create_directories(dir);
    sim::WritePcd(scene.cloud, dir + "/cloud.pcd");
    model::WriteScene(scene.truth_C, dir + "/truth.yaml");
    model::WriteScene(fit.scene, dir + "/fitted.yaml");
  }
  return run;
}

nlohmann::ordered_json QuantilesJson(const Quantiles& q) {
  nlohmann::ordered_json j;
  j["count"] = q.count;
  j["median"] = q.count ? nlohmann::ordered_json(q.median) : nlohmann::ordered_json();
  j["p90"] = q.count ? nlohmann::ordered_json(q.p90) : nlohmann::ordered_json();
  return j;
}

nlohmann::ordered_json SummaryJson(const EvalArgs& args, const EvalSummary& s,
                                   const std::vector<SceneRun>& runs, const Quantiles& seconds) {
  nlohmann::ordered_json root;
  root["seed"] = args.seed;
  root["count"] = args.count;
  root["kinds"] = args.kinds.empty() ? sim::ObjectKinds() : args.kinds;
  root["types"] = nlohmann::ordered_json::array();
  for (size_t k = 0; k < s.types.size(); ++k) {
    const TypeSummary& t = s.types[k];
    const TargetCheck& c = s.targets[k];
    nlohmann::ordered_json j;
    j["type"] = t.type;
    j["true"] = t.true_count;
    j["found"] = t.found;
    j["type_correct"] = t.type_correct;
    j["fitted"] = t.fitted_count;
    j["fitted_matched"] = t.fitted_matched;
    j["center_mm"] = QuantilesJson(t.center_mm);
    j["axis_deg"] = QuantilesJson(t.axis_deg);
    j["size_percent"] = QuantilesJson(t.size_percent);
    j["height_percent"] = QuantilesJson(t.height_percent);
    j["targets_hold"] = c.Holds();
    root["types"].push_back(j);
  }
  root["objects"] = {{"true", s.objects.true_count},
                     {"found", s.objects.found},
                     {"fitted", s.objects.fitted_count},
                     {"matched", s.objects.fitted_matched}};
  root["seconds_per_scene"] = QuantilesJson(seconds);
  root["scenes"] = nlohmann::ordered_json::array();
  for (const SceneRun& r : runs) {
    nlohmann::ordered_json j;
    j["seed"] = r.seed;
    j["kinds"] = r.kinds;
    j["seconds"] = r.seconds;
    j["primitives"] = nlohmann::ordered_json::array();
    for (const auto& p : r.evaluation.truth) {
      nlohmann::ordered_json jp;
      jp["object"] = p.object;
      jp["primitive"] = p.primitive;
      jp["type"] = p.type;
      jp["found"] = p.found;
      if (p.found) {
        jp["fitted_object"] = p.fitted_object;
        jp["fitted_type"] = p.fitted_type;
        jp["center_mm"] = p.center_error * 1e3;
        if (!std::isnan(p.axis_error)) jp["axis_deg"] = p.axis_error * 180.0 / M_PI;
        if (!std::isnan(p.size_error)) jp["size_percent"] = p.size_error * 100.0;
        if (!std::isnan(p.height_error)) jp["height_percent"] = p.height_error * 100.0;
      }
      j["primitives"].push_back(jp);
    }
    j["unmatched_fitted"] = nlohmann::ordered_json::array();
    for (const auto& f : r.evaluation.fitted)
      if (!f.matched) j["unmatched_fitted"].push_back(f.object + "/" + f.primitive + " " + f.type);
    root["scenes"].push_back(j);
  }
  return root;
}

int RunEval(const EvalArgs& args) {
  if (args.count < 1 || args.count > 100000)
    throw std::invalid_argument("eval: --count: must be in [1, 100000]; got " +
                                std::to_string(args.count));
  if (args.threads < 0)
    throw std::invalid_argument("eval: --threads: must be >= 0; got " +
                                std::to_string(args.threads));
  sim::GeneratorOptions generator;
  if (!args.kinds.empty()) generator.kinds = args.kinds;
  std::string error;
  if (!generator.IsValid(&error)) throw std::invalid_argument("eval: --kinds: " + error);
  if (!args.out_dir.empty()) {
    std::error_code ec;
    if (std::filesystem::exists(args.out_dir, ec) &&
        !std::filesystem::is_directory(args.out_dir, ec))
      throw std::invalid_argument("eval: --out: '" + args.out_dir + "' exists and is not a folder");
    std::filesystem::create_directories(args.out_dir, ec);
    if (ec)
      throw std::runtime_error("eval: --out: cannot create folder '" + args.out_dir +
                               "': " + ec.message());
  }

  // Scenes on threads; each result is stored at its index, so the output does not depend on
  // the number of threads. A worker's exception is rethrown here (main() reports it).
  std::vector<SceneRun> runs(args.count);
  std::atomic<int> done{0};
  Progress progress("eval");
  const int threads =
      args.threads > 0 ? args.threads : static_cast<int>(std::thread::hardware_concurrency());
  model::ParallelFor(args.count, threads, [&](int i) {
    runs[i] = RunScene(args, generator, i);
    progress(++done, args.count);
  });

  std::vector<SceneEvaluation> evaluations;
  std::vector<std::vector<std::string>> kinds;
  std::vector<double> seconds;
  for (const SceneRun& r : runs) {
    evaluations.push_back(r.evaluation);
    kinds.push_back(r.kinds);
    seconds.push_back(r.seconds);
  }
  const EvalSummary summary = Summarize(evaluations);
  const Quantiles time = ComputeQuantiles(seconds);
  std::cout << "eval: seeds " << args.seed << ".." << args.seed + args.count - 1
            << " (scene i is `primgrasp generate --seed S+i`)\n"
            << FormatSummary(summary) << "by object kind (main primitive):\n"
            << FormatKinds(SummarizeKinds(evaluations, kinds));
  std::cout << std::fixed << std::setprecision(3) << "time per scene (fit): median " << time.median
            << " s, 90th percentile " << time.p90 << " s\n";
  if (!args.out_dir.empty()) {
    const std::string path = (std::filesystem::path(args.out_dir) / "summary.json").string();
    const std::string text = SummaryJson(args, summary, runs, time).dump(2) + "\n";
    model::WriteFileAtomically(path, [&](std::ostream& out) { out << text; });
    std::cout << "wrote " << args.count << " scene folders and " << path << "\n";
  }
  return 0;
}

}  // namespace

void AddEvalCommand(CLI::App& app, Runner* runner) {
  auto args = std::make_shared<EvalArgs>();
  auto* sub = app.add_subcommand(
      "eval",
      "Generate synthetic scenes with known shapes, fit each one and print, per primitive type, "
      "detection recall and precision, type accuracy, centre, axis and size errors and the time "
      "per scene (docs/perception.md, Evaluation).");
  sub->add_option("--count", args->count, "Number of scenes")->capture_default_str();
  sub->add_option("--seed", args->seed, "Seed of the first scene (scene i uses S+i)")
      ->check(CLI::Validator(
          [](std::string& text) {
            return text.find_first_not_of("0123456789") == std::string::npos && !text.empty()
                       ? std::string()
                       : "expected a whole number in [0, 2^64); got '" + text + "'";
          },
          "UINT64"))
      ->capture_default_str();
  sub->add_option("--out", args->out_dir,
                  "Folder for each scene's cloud.pcd, truth.yaml, fitted.yaml and summary.json");
  sub->add_option("--kinds", args->kinds,
                  "Object kinds to draw from (default all): sphere cylinder lying_cylinder cone "
                  "lying_cone box mug flask")
      ->delimiter(',');
  sub->add_option("--threads", args->threads, "Worker threads (default 0: all cores)")
      ->capture_default_str();
  sub->callback([args, runner] { *runner = [args] { return RunEval(*args); }; });
}

}  // namespace app
