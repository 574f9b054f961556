// `primgrasp fit CLOUD [-o scene.yaml]`: a recorded cloud to a primitive scene
// (docs/perception.md).

#include <algorithm>
#include <iomanip>
#include <iostream>
#include <memory>
#include <thread>

#include "app/cloud_common.h"
#include "app/commands.h"
#include "model/scene.h"
#include "perception/scene_fit.h"

namespace app {
namespace {

struct FitArgs {
  std::string cloud_path;
  std::string out_path;
  unsigned seed = 0;
  int threads = 0;  ///< 0: all cores.
  pipeline::CloudOptions cloud;
};

int RunFit(const FitArgs& args) {
  perception::SceneFitOptions options = pipeline::MakeFitOptions(args.cloud, args.seed);
  options.build_meshes = false;
  options.threads = args.threads > 0
                        ? args.threads
                        : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const perception::SceneFitResult r = perception::FitSceneFile(args.cloud_path, options);
  // Without -o the YAML goes to stdout and the report to stderr, so the output can be piped.
  std::ostream& report = args.out_path.empty() ? std::cerr : std::cout;
  report << r.message << "\n";
  report << std::fixed << std::setprecision(3) << "time: load " << r.seconds_load << " s, clean "
         << r.seconds_clean << " s, support " << r.seconds_support << " s, clusters "
         << r.seconds_cluster << " s, primitives " << r.seconds_fit << " s\n";
  if (args.out_path.empty()) {
    std::cout << model::SceneToYaml(r.scene);
  } else {
    model::WriteScene(r.scene, args.out_path);
    std::cout << "wrote " << args.out_path << "\n";
  }
  return 0;
}

}  // namespace

void AddFitCommand(CLI::App& app, Runner* runner) {
  auto args = std::make_shared<FitArgs>();
  auto* sub = app.add_subcommand(
      "fit",
      "Fit shape primitives to the objects of a recorded cloud (PCD or PLY, in any frame): clean, "
      "find the table (if any), cluster, fit spheres, cylinders, cones and boxes. Writes the scene "
      "in the model format (in the cloud's frame, metres), or prints it.");
  sub->add_option("cloud", args->cloud_path, "Cloud file (.pcd or .ply)")->required();
  sub->add_option("-o,--out", args->out_path, "Scene file to write (default: print the YAML)");
  sub->add_option("--seed", args->seed, "Seed of the fitter's RANSAC")->capture_default_str();
  sub->add_option("--threads", args->threads,
                  "Worker threads (default: all cores); the scene is the same for any count")
      ->check(CLI::NonNegativeNumber);
  AddCloudSettings(sub, &args->cloud);
  sub->callback([args, runner] { *runner = [args] { return RunFit(*args); }; });
}

}  // namespace app
