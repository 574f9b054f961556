#pragma once
/// @file
/// The synthetic fit evaluation (`primgrasp eval`, docs/perception.md "Evaluation"): scenes with
/// known shapes generated (sim/), each fitted (perception/) and matched against its truth
/// (EvaluateFit), then summed per primitive type and per object kind.

#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "perception/scene_fit.h"
#include "pipeline/fit_eval.h"
#include "sim/scene_generator.h"

namespace pipeline {

struct SyntheticEvalOptions {
  int count = 20;     ///< Scenes; scene i is sim::GenerateScene(generator, seed + i).
  uint64_t seed = 1;  ///< Seed of the first scene.
  sim::GeneratorOptions generator;
  int threads = 0;  ///< Scenes fitted side by side; 0: all cores.
  /// Called after scene i is fitted, from its worker thread (e.g. to write its files); empty:
  /// nobody.
  std::function<void(int index, const sim::GeneratedScene& scene,
                     const perception::SceneFitResult& fit)>
      on_scene;
  /// Told (label "eval", scenes done, count) as scenes end, from any thread; empty: nobody.
  std::function<void(const std::string& label, int done, int total)> progress;
};

/// What one scene gave.
struct SceneRun {
  uint64_t seed = 0;
  std::vector<std::string> kinds;  ///< The kind of each true object.
  SceneEvaluation evaluation;
  double seconds = 0;  ///< The fit (stages 2-5), wall time.
  std::string fit_message;
};

/// The runs of every scene and their sums.
struct SyntheticEval {
  std::vector<SceneRun> runs;  ///< runs[i] is scene i's, whatever the threads.
  EvalSummary summary;
  std::vector<KindSummary> kinds;
  Quantiles seconds;  ///< Of the fits' times.
};

/// Generates, fits (the defaults of `primgrasp fit`, no meshes) and matches options.count scenes.
/// Throws std::invalid_argument for invalid generator options; a scene's exception is rethrown.
SyntheticEval RunSyntheticEval(const SyntheticEvalOptions& options);

/// summary.json: the options (seed, count, kinds: `kinds` as given, empty for every kind), the
/// summary per type, the objects' counts, the time per scene and each scene's primitives.
nlohmann::ordered_json SummaryJson(const SyntheticEvalOptions& options,
                                   const std::vector<std::string>& kinds,
                                   const SyntheticEval& eval);

}  // namespace pipeline
