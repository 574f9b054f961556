#pragma once
// What `plan` shares between models and clouds: its options, the run over a scene's objects, the
// summary table, grasps.json and the pictures.

#include <CLI/CLI.hpp>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "hand/hand_model.h"
#include "model/scene.h"
#include "planning/planner.h"

namespace app {

struct PlanSettings {
  std::string object = "all";  ///< "all" or one object's name.
  std::string hand_dir;        ///< Empty: the bundled Barrett hand.
  std::string density = "default";
  int parallel_planes = 0, divisions = 0, rotations = 0, flips = 0;  ///< 0: automatic.
  std::string hand_material;  ///< Empty: the hand file's materials.
  int threads = 0;            ///< 0: all cores.
  unsigned seed = 0;
  int top = 5;  ///< Grasps listed on the console and drawn in <object>_best.png.
  std::string out_dir;
  bool reproducible = false;
  bool pictures = true;
  bool volume = true;  ///< Compute the 6-D hull volume of every force-closure grasp.
  /// Use the support rules when the scene has a table (docs/planner.md, "Objects on a table").
  bool support = true;
};

void AddPlanSettings(CLI::App* sub, PlanSettings* settings);

/// The hand in `dir` (empty: the bundled Barrett hand), its finger links made of `link_material`
/// when that is not empty.
hand::HandModel LoadHand(const std::string& dir, const std::string& link_material);

/// Meshes by file path (SceneObject::mesh_path), so that a mesh in memory is not read again:
/// plan CLOUD puts the meshes it writes in it.
using MeshCache = std::map<std::string, model::TriangleMesh>;

/// The geometry grasps are tested on: the object's true mesh if it has one (from `cache` when it
/// holds its path, else read from the file), else its primitives.
model::TriangleMesh ObjectMesh(const model::SceneObject& object, const MeshCache* cache = nullptr);

/// What a grasp of `target` must touch (its mesh, material, centre of mass and torque scale) and
/// must not pass through (every other object and obstacle of `scene`). Meshes come from `cache`
/// where it holds them (ObjectMesh).
planning::GraspScene MakeGraspScene(const model::Scene& scene, const model::SceneObject& target,
                                    const MeshCache* cache = nullptr);

/// The table the objects of `scene` stand on: the top face of its obstacle named "table" when that
/// is one box (the face of the box's thinnest axis that faces the objects' centres); none
/// otherwise.
std::optional<planning::SupportPlane> SupportOf(const model::Scene& scene);

/// The planner's options from the settings; throws std::invalid_argument when they are invalid.
planning::PlannerOptions MakePlannerOptions(const PlanSettings& settings);

/// Indices of the objects `object` selects ("all" or a name); throws naming `source` and the
/// known objects when there is none.
std::vector<int> SelectTargets(const model::Scene& scene, const std::string& source,
                               const std::string& object);

/// Plans one object, with a progress bar on a terminal.
planning::ObjectPlan PlanOne(const model::SceneObject& object, const planning::GraspScene& scene,
                             const hand::HandModel& hand, const planning::PlannerOptions& options);

/// The Table I summary and the best grasps of each plan, on stdout.
void PrintPlans(const std::vector<planning::ObjectPlan>& plans, int top);

/// Writes settings.out_dir/grasps.json atomically; returns its path.
std::string WriteGraspsFile(const model::Scene& scene, const std::string& source,
                            const PlanSettings& settings,
                            const std::vector<planning::ObjectPlan>& plans,
                            const hand::HandModel& hand);

/// Plans every selected object of `scene` and writes the outputs. Returns the exit code.
int PlanScene(const model::Scene& scene, const std::string& source, const PlanSettings& settings);

}  // namespace app
