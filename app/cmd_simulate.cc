// `primgrasp simulate GRASPS.json --model MODEL.yaml`: tries planned grasps in physics (MuJoCo)
// under gravity, lifting and shaking the object, and says which hold.

#include <cstdint>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <vector>

#include "app/commands.h"
#include "app/hand_options.h"
#include "model/atomic_file.h"
#include "pipeline/simulate.h"

namespace app {
namespace {

struct SimulateArgs {
  std::string grasps_path;
  std::string model_path;
  std::string xml_dir;
  pipeline::SimulateOptions options;
  bool json = false;
};

int RunSimulate(SimulateArgs args) {
  args.options.keep_xml = !args.xml_dir.empty();
  const pipeline::GraspsSimulation simulation =
      pipeline::SimulateGraspsFile(args.grasps_path, args.model_path, args.options);
  if (!args.xml_dir.empty()) {
    std::filesystem::create_directories(args.xml_dir);
    size_t i = 0;
    for (const auto& o : simulation.file.objects) {
      for (const auto& g : o.grasps) {
        const std::string& xml = simulation.models[i++];
        const std::string path = (std::filesystem::path(args.xml_dir) /
                                  (o.name + "_rank" + std::to_string(g.rank) + ".xml"))
                                     .string();
        model::WriteFileAtomically(path, [&](std::ostream& out) { out << xml; });
      }
    }
  }
  if (args.json) {
    std::cout << pipeline::SimulationJson(simulation).dump() << "\n";
    return 0;
  }
  std::cout << "grasps of " << args.grasps_path << " simulated in " << args.model_path << "\n";
  size_t i = 0;
  for (const auto& o : simulation.file.objects) {
    int held = 0;
    std::cout << "\n" << o.name << ":\n";
    std::cout << std::setw(6) << "rank"
              << "  " << std::left << std::setw(16) << "object" << std::setw(6) << "held"
              << std::right << std::setw(10) << "slip mm" << std::setw(10) << "slip deg"
              << std::setw(10) << "lost at"
              << "  "
              << "phase\n";
    for (const auto& g : o.grasps) {
      const physics::SimulationResult& r = simulation.results[i++];
      held += r.held ? 1 : 0;
      std::cout << std::setw(6) << g.rank << "  " << std::left << std::setw(16)
                << r.object.value_or("-") << std::setw(6) << (r.held ? "yes" : "no") << std::right
                << std::fixed << std::setprecision(1) << std::setw(10) << r.slip * 1000
                << std::setw(10) << r.slip_deg << std::setw(10)
                << (r.lost_at ? std::to_string(*r.lost_at).substr(0, 5) : std::string("-")) << "  "
                << (r.held ? "-" : r.phase) << (r.unstable ? " (unstable)" : "") << "\n";
    }
    std::cout << "  " << held << " of " << o.grasps.size() << " grasps held\n";
  }
  return 0;
}

}  // namespace

void AddSimulateCommand(CLI::App& app, Runner* runner) {
  auto args = std::make_shared<SimulateArgs>();
  auto* sub = app.add_subcommand(
      "simulate",
      "Try every grasp of a grasps.json in physics (MuJoCo, gravity on): from its start pose and "
      "preshape the hand approaches, closes, lifts the object 10 cm and shakes it along three "
      "axes; report whether the object stayed in the hand (docs/physics.md).");
  sub->add_option("grasps", args->grasps_path, "grasps.json written by `primgrasp plan`")
      ->required();
  sub->add_option("--model", args->model_path,
                  "Scene to simulate them in (YAML, docs/model_format.md), in the grasps' frame")
      ->required();
  AddHandOption(sub, &args->options.hand_dir);
  AddHandMaterialOption(sub, &args->options.hand_material);
  sub->add_option("--threads", args->options.threads, "Worker threads (default: all cores)")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--top", args->options.top, "Only each object's first K grasps (default: all)")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--density", args->options.physics.density,
                  "Density of the objects' primitives, kg/m^3 (default 500)")
      ->check(CLI::PositiveNumber);
  sub->add_option("--gear-hold", args->options.physics.gear_hold_torque,
                  "N*m a closing finger joint's gear resists being opened (default 10: the "
                  "Barrett hand's worm gears do not back-drive); 0: back-drivable")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--jaw-force", args->options.physics.jaw_force,
                  "N each finger of a parallel jaw pushes with (default: its joint's URDF effort "
                  "limit: 20 for franka, 235 for robotiq_2f85)")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--hand-box-split", args->options.physics.hand_box_split,
                  "Cut each hand box into N x N boxes across its two longest sides for the "
                  "contacts with curved objects (default 3; 1: the URDF's boxes)")
      ->check(CLI::Range(1, 8));
  sub->add_flag(
      "--close-freely", [args](std::int64_t) { args->options.close_to_plan = false; },
      "Close every finger at one rate from the preshape until blocked, instead of together to "
      "the grasp's planned DOF values before the squeeze");
  sub->add_option("--write-xml", args->xml_dir,
                  "Write each grasp's MuJoCo model to DIR/<object>_rank<K>.xml (keyframe 'start')");
  sub->add_flag("--json", args->json,
                "Print {\"objects\": [{\"name\", \"grasps\": [{\"rank\", \"object\", \"held\", "
                "\"slip\", \"slip_deg\", \"lost_at\", \"phase\", \"contacts\", \"stopped_by\", "
                "\"unstable\"}]}]}");
  sub->callback([args, runner] { *runner = [args] { return RunSimulate(*args); }; });
}

}  // namespace app
