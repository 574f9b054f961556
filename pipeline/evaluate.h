#pragma once
/// @file
/// Planned grasps re-executed in another scene (e.g. the true shapes of a synthetic scene): each
/// grasp of a grasps.json closed from its start pose and preshape, and what it closed on
/// (`primgrasp evaluate`).

#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "hand/hand_model.h"
#include "model/scene.h"
#include "pipeline/grasps_file.h"

namespace pipeline {

/// What one listed grasp did in the scene.
struct Verdict {
  std::optional<std::string> closed_on;  ///< The object the hand closed on; none: nullopt.
  std::string outcome = "no_contact";    ///< The tester's outcome on that object (or the first).
  bool force_closure = false;
  double epsilon = 0;
  int contacts = 0;
};

/// Executes every grasp of `file` (in file order, objects then grasps) in `scene` with `hand`, on
/// `threads` threads (0: all cores). A grasp closes on the object whose run touches it with the
/// fewest back-offs (the others' runs back off from it as from an obstacle), then the most
/// contacts, then the first in the scene. The result does not depend on `threads`.
std::vector<Verdict> ExecuteGrasps(const GraspsFile& file, const model::Scene& scene,
                                   const hand::HandModel& hand, int threads);

struct EvaluateOptions {
  std::string hand_dir;       ///< Empty: the bundled Barrett hand.
  std::string hand_material;  ///< Empty: the hand file's materials.
  int threads = 0;            ///< 0: all cores.
};

/// The grasps of a file and what each did.
struct GraspsEvaluation {
  GraspsFile file;
  std::vector<Verdict> verdicts;  ///< One per listed grasp, in file order.
};

/// Checks that the grasps of `file` (read from `grasps_path`) can be executed in `scene` (read
/// from `model_path`) with `hand`: the same frame and hand, at least one object, every preshape the
/// hand's, and planned `dofs` (when given) as many as the hand's DOFs. Throws std::runtime_error
/// naming the file and field otherwise.
void CheckGraspsForScene(const GraspsFile& file, const std::string& grasps_path,
                         const model::Scene& scene, const std::string& model_path,
                         const hand::HandModel& hand);

/// Reads the grasps.json at `grasps_path` and the scene at `model_path` and executes the grasps
/// there (ExecuteGrasps). Throws std::runtime_error naming the file and field when either file is
/// bad, the frames or the hands differ, the scene has no object, or a grasp's preshape is not the
/// hand's.
GraspsEvaluation EvaluateGraspsFile(const std::string& grasps_path, const std::string& model_path,
                                    const EvaluateOptions& options);

/// {"objects": [{"name", "grasps": [{"rank", ...}]}]} over `file`'s grasps in file order:
/// `fields(i, &grasp)` adds the fields of the i-th listed grasp (counted over all objects) after
/// its rank. The shape of `evaluate --json` and `simulate --json`.
nlohmann::ordered_json PerGraspJson(
    const GraspsFile& file, const std::function<void(size_t, nlohmann::ordered_json*)>& fields);

/// The verdicts as `evaluate --json` prints them: {"objects": [{"name", "grasps": [{"rank",
/// "closed_on", "force_closure", "epsilon", "outcome", "contacts"}]}]}.
nlohmann::ordered_json VerdictsJson(const GraspsEvaluation& evaluation);

}  // namespace pipeline
