#pragma once
/// @file
/// What a plan of a scene's objects is asked to do (the options `plan` shares between models and
/// clouds), the hand it plans for, and the planner's options made from them.

#include <functional>
#include <string>

#include "hand/hand_model.h"
#include "planning/planner.h"

namespace pipeline {

/// Progress of a long step: `done` of `total` items of the step named `label` (e.g. "planning
/// object_1"); called from any thread, done == total last.
using ProgressCallback = std::function<void(const std::string& label, int done, int total)>;

struct PlanOptions {
  std::string object = "all";  ///< "all" or one object's name.
  std::string density = "default";
  int parallel_planes = 0, divisions = 0, rotations = 0, flips = 0;  ///< 0: automatic.
  int threads = 0;                                                   ///< 0: all cores.
  unsigned seed = 0;
  bool volume = true;  ///< Compute the 6-D hull volume of every force-closure grasp.
  /// Use the support rules when the scene has a table (docs/planner.md, "Objects on a table").
  bool support = true;
  /// kg/m³: the objects' density, for their weight (PlannerOptions::object_density).
  double object_density = 500;
  /// Told each object's planning progress; empty: nobody.
  ProgressCallback progress;
};

/// The hand `dir` names (hand::ResolveHandDir: empty the bundled Barrett hand, a bundled name, or
/// a folder), its finger links made of `link_material`
/// when that is not empty.
hand::HandModel LoadHand(const std::string& dir, const std::string& link_material);

/// The planner's options from `options`; throws std::invalid_argument when they are invalid.
planning::PlannerOptions MakePlannerOptions(const PlanOptions& options);

}  // namespace pipeline
