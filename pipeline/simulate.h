#pragma once
/// @file
/// Planned grasps tried in physics (`primgrasp simulate`): each grasp of a grasps.json, from its
/// start pose and preshape, as a MuJoCo model of the scene (physics/mjcf_scene.h) that approaches,
/// closes, lifts and shakes under gravity (physics/grasp_simulation.h).

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "physics/grasp_simulation.h"
#include "physics/physics_options.h"
#include "pipeline/grasps_file.h"

namespace pipeline {

struct SimulateOptions {
  std::string hand_dir;       ///< Empty: the bundled Barrett hand.
  std::string hand_material;  ///< Empty: the hand file's materials.
  int threads = 0;            ///< 0: all cores.
  int top = 0;                ///< Only each object's first `top` listed grasps; 0: all.
  bool keep_xml = false;      ///< Keep each grasp's MJCF in GraspsSimulation::models.
  /// The fingers close together to each grasp's planned `dofs` (when the file gives them), then
  /// squeeze; false: they close freely at one rate from the preshape.
  bool close_to_plan = true;
  physics::PhysicsOptions physics;
};

/// The grasps of a file (after --top) and what each did in physics.
struct GraspsSimulation {
  GraspsFile file;
  std::vector<physics::SimulationResult> results;  ///< One per listed grasp, in file order.
  std::vector<std::string> models;  ///< Each grasp's MJCF, in file order (keep_xml only).
};

/// Reads the grasps.json at `grasps_path` and the scene at `model_path` and simulates every grasp
/// on `options.threads` threads; each judges the scene object of its listed object's name, when
/// the scene has one. The results do not depend on the thread count. Throws std::runtime_error
/// naming the file and field when either file is bad, the frames or hands differ, the scene has no
/// object or no gravity direction, or a grasp's preshape is not the hand's; std::invalid_argument
/// for invalid options.
GraspsSimulation SimulateGraspsFile(const std::string& grasps_path, const std::string& model_path,
                                    const SimulateOptions& options);

/// The results as `simulate --json` prints them: {"objects": [{"name", "grasps": [{"rank",
/// "object", "held", "slip", "slip_deg", "lost_at", "phase", "contacts", "stopped_by",
/// "unstable"}]}]}.
nlohmann::ordered_json SimulationJson(const GraspsSimulation& simulation);

}  // namespace pipeline
