// `primgrasp eval [--count N] [--seed S] [--out DIR] [--kinds ...] [--threads N]`: generates
// synthetic scenes with known shapes (sim/), fits each one (perception/) and prints how well the
// fit matches the truth per primitive type (pipeline/synthetic_eval.h; docs/perception.md
// "Evaluation").

#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include "app/commands.h"
#include "app/progress.h"
#include "model/atomic_file.h"
#include "model/scene.h"
#include "perception/scene_fit.h"
#include "pipeline/synthetic_eval.h"
#include "sim/pcd_writer.h"
#include "sim/scene_generator.h"

namespace app {
namespace {

struct EvalArgs {
  int count = 20;
  uint64_t seed = 1;
  std::string out_dir;
  std::vector<std::string> kinds;   // empty: all
  std::vector<std::string> scenes;  // scene kinds; empty: tabletop only
  int threads = 0;                  // 0: all cores
};

std::string SceneDir(const std::string& out_dir, int index) {
  std::ostringstream name;
  name << "scene_" << std::setw(3) << std::setfill('0') << index;
  return (std::filesystem::path(out_dir) / name.str()).string();
}

// Object recall and precision, and the type accuracy over every primitive found, of one summary.
struct KindTotals {
  int true_objects = 0, found = 0, fitted = 0, matched = 0, primitives_found = 0, type_correct = 0;
};

KindTotals Totals(const pipeline::EvalSummary& s) {
  KindTotals t;
  t.true_objects = s.objects.true_count;
  t.found = s.objects.found;
  t.fitted = s.objects.fitted_count;
  t.matched = s.objects.fitted_matched;
  for (const auto& type : s.types) {
    t.primitives_found += type.found;
    t.type_correct += type.type_correct;
  }
  return t;
}

std::string Ratio(int a, int b) {
  std::ostringstream os;
  os << a << "/" << b;
  if (b > 0) os << " = " << std::fixed << std::setprecision(3) << static_cast<double>(a) / b;
  return os.str();
}

// `eval --scenes ...`: the same seeds for each scene kind, a table per kind and one line each.
int RunEvalPerScene(const EvalArgs& args, const sim::GeneratorOptions& generator) {
  std::vector<std::string> scenes = args.scenes;
  if (scenes.size() == 1 && scenes[0] == "all") scenes = sim::SceneKinds();
  std::vector<std::pair<std::string, KindTotals>> rows;
  for (const std::string& kind : scenes) {
    pipeline::SyntheticEvalOptions options;
    options.count = args.count;
    options.seed = args.seed;
    options.generator = generator;
    options.generator.scene = kind;
    std::string error;
    if (!options.generator.IsValid(&error)) throw std::invalid_argument("eval: --scenes: " + error);
    options.threads = args.threads;
    const std::string kind_dir =
        args.out_dir.empty() ? "" : (std::filesystem::path(args.out_dir) / kind).string();
    if (!kind_dir.empty()) {
      options.on_scene = [kind_dir](int index, const sim::GeneratedScene& scene,
                                    const perception::SceneFitResult& fit) {
        const std::string dir = SceneDir(kind_dir, index);
        std::filesystem::create_directories(dir);
        sim::WritePcd(scene.cloud, dir + "/cloud.pcd");
        model::WriteScene(scene.truth_C, dir + "/truth.yaml");
        model::WriteScene(fit.scene, dir + "/fitted.yaml");
      };
    }
    auto progress = std::make_shared<Progress>("eval " + kind);
    options.progress = [progress](const std::string& label, int done, int total) {
      progress->Draw(label, done, total);
    };
    const pipeline::SyntheticEval eval = pipeline::RunSyntheticEval(options);
    std::cout << "scene kind " << kind << ": seeds " << args.seed << ".."
              << args.seed + args.count - 1 << " (`primgrasp generate --scene " << kind
              << " --seed S+i`)\n"
              << pipeline::FormatSummary(eval.summary) << "by object kind (main primitive):\n"
              << pipeline::FormatKinds(eval.kinds) << "\n";
    rows.emplace_back(kind, Totals(eval.summary));
    if (!kind_dir.empty()) {
      const std::string path = (std::filesystem::path(kind_dir) / "summary.json").string();
      const std::string text = pipeline::SummaryJson(options, args.kinds, eval).dump(2) + "\n";
      model::WriteFileAtomically(path, [&](std::ostream& out) { out << text; });
    }
  }
  std::cout << "per scene kind (targets: recall, precision and type accuracy >= 0.95):\n"
            << std::left << std::setw(12) << "scene" << std::setw(20) << "object recall"
            << std::setw(20) << "object precision"
            << "type accuracy\n";
  for (const auto& [kind, t] : rows) {
    std::cout << std::left << std::setw(12) << kind << std::setw(20)
              << Ratio(t.found, t.true_objects) << std::setw(20) << Ratio(t.matched, t.fitted)
              << Ratio(t.type_correct, t.primitives_found) << "\n";
  }
  return 0;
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

  if (!args.scenes.empty()) return RunEvalPerScene(args, generator);
  pipeline::SyntheticEvalOptions options;
  options.count = args.count;
  options.seed = args.seed;
  options.generator = generator;
  options.threads = args.threads;
  if (!args.out_dir.empty()) {
    options.on_scene = [&args](int index, const sim::GeneratedScene& scene,
                               const perception::SceneFitResult& fit) {
      const std::string dir = SceneDir(args.out_dir, index);
      std::filesystem::create_directories(dir);
      sim::WritePcd(scene.cloud, dir + "/cloud.pcd");
      model::WriteScene(scene.truth_C, dir + "/truth.yaml");
      model::WriteScene(fit.scene, dir + "/fitted.yaml");
    };
  }
  auto progress = std::make_shared<Progress>("eval");
  options.progress = [progress](const std::string& label, int done, int total) {
    progress->Draw(label, done, total);
  };
  const pipeline::SyntheticEval eval = pipeline::RunSyntheticEval(options);
  const pipeline::Quantiles& time = eval.seconds;
  std::cout << "eval: seeds " << args.seed << ".." << args.seed + args.count - 1
            << " (scene i is `primgrasp generate --seed S+i`)\n"
            << pipeline::FormatSummary(eval.summary) << "by object kind (main primitive):\n"
            << pipeline::FormatKinds(eval.kinds);
  std::cout << std::fixed << std::setprecision(3) << "time per scene (fit): median " << time.median
            << " s, 90th percentile " << time.p90 << " s\n";
  if (!args.out_dir.empty()) {
    const std::string path = (std::filesystem::path(args.out_dir) / "summary.json").string();
    const std::string text = pipeline::SummaryJson(options, args.kinds, eval).dump(2) + "\n";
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
                  "Folder for each scene's cloud.pcd, truth.yaml, fitted.yaml and summary.json "
                  "(with --scenes, one subfolder per scene kind)");
  sub->add_option("--scenes", args->scenes,
                  "Scene kinds to evaluate one after another on the same seeds, each with its own "
                  "table, then one line per kind (all, or any of: tabletop near_far world_frame "
                  "no_table floor touching stacked laser wide)")
      ->delimiter(',');
  sub->add_option("--kinds", args->kinds,
                  "Object kinds to draw from (default all): sphere cylinder lying_cylinder cone "
                  "lying_cone box mug flask")
      ->delimiter(',');
  sub->add_option("--threads", args->threads, "Worker threads (default 0: all cores)")
      ->capture_default_str();
  sub->callback([args, runner] { *runner = [args] { return RunEval(*args); }; });
}

}  // namespace app
