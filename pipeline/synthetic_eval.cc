#include "pipeline/synthetic_eval.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <thread>

#include "model/parallel_for.h"

namespace pipeline {
namespace {

// The generated cloud as the loader would give it: the finite points only.
perception::PointCloud ToPointCloud(const sim::OrganizedCloud& organized) {
  perception::PointCloud cloud;
  cloud.points.reserve(organized.points.size());
  for (const auto& p : organized.points)
    if (p.allFinite()) cloud.points.push_back(p);
  return cloud;
}

// The fitter's options for a generated scene: the defaults of `primgrasp fit` of its cloud.pcd
// (no up direction given; the VIEWPOINT's origin, when it is not the origin, as the sensor; the
// image border rule for organized clouds only), no meshes.
perception::SceneFitOptions FitOptionsFor(const sim::GeneratedScene& scene) {
  perception::SceneFitOptions o;
  o.build_meshes = false;
  o.border_rule = scene.cloud.height > 1;
  const Eigen::Vector3d origin = scene.cloud.viewpoint.translation().cast<float>().cast<double>();
  if (!origin.isZero()) o.sensor_C = origin;
  return o;
}

SceneRun RunScene(const SyntheticEvalOptions& options, int index) {
  SceneRun run;
  run.seed = options.seed + static_cast<uint64_t>(index);
  const sim::GeneratedScene scene = sim::GenerateScene(options.generator, run.seed);
  run.kinds = scene.kinds;
  const perception::PointCloud cloud = ToPointCloud(scene.cloud);
  const auto start = std::chrono::steady_clock::now();
  const perception::SceneFitResult fit = perception::FitCloud(cloud, FitOptionsFor(scene));
  run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  run.fit_message = fit.message;
  run.evaluation = EvaluateFit(scene.truth_C, fit.scene);
  if (options.on_scene) options.on_scene(index, scene, fit);
  return run;
}

nlohmann::ordered_json QuantilesJson(const Quantiles& q) {
  nlohmann::ordered_json j;
  j["count"] = q.count;
  j["median"] = q.count ? nlohmann::ordered_json(q.median) : nlohmann::ordered_json();
  j["p90"] = q.count ? nlohmann::ordered_json(q.p90) : nlohmann::ordered_json();
  return j;
}

}  // namespace

nlohmann::ordered_json SummaryJson(const SyntheticEvalOptions& options,
                                   const std::vector<std::string>& kinds,
                                   const SyntheticEval& eval) {
  const EvalSummary& s = eval.summary;
  const std::vector<SceneRun>& runs = eval.runs;
  const Quantiles& seconds = eval.seconds;
  nlohmann::ordered_json root;
  root["seed"] = options.seed;
  root["count"] = options.count;
  root["kinds"] = kinds.empty() ? sim::ObjectKinds() : kinds;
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

SyntheticEval RunSyntheticEval(const SyntheticEvalOptions& options) {
  std::string error;
  if (!options.generator.IsValid(&error)) throw std::invalid_argument(error);
  // Scenes on threads; each result is stored at its index, so the output does not depend on
  // the number of threads. A worker's exception is rethrown here.
  SyntheticEval out;
  out.runs.resize(static_cast<size_t>(std::max(options.count, 0)));
  std::atomic<int> done{0};
  const int threads =
      options.threads > 0 ? options.threads : static_cast<int>(std::thread::hardware_concurrency());
  model::ParallelFor(options.count, threads, [&](int i) {
    out.runs[i] = RunScene(options, i);
    const int d = ++done;
    if (options.progress) options.progress("eval", d, options.count);
  });

  std::vector<SceneEvaluation> evaluations;
  std::vector<std::vector<std::string>> kinds;
  std::vector<double> seconds;
  for (const SceneRun& r : out.runs) {
    evaluations.push_back(r.evaluation);
    kinds.push_back(r.kinds);
    seconds.push_back(r.seconds);
  }
  out.summary = Summarize(evaluations);
  out.kinds = SummarizeKinds(evaluations, kinds);
  out.seconds = ComputeQuantiles(seconds);
  return out;
}

}  // namespace pipeline
