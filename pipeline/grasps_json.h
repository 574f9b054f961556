#pragma once
/// @file
/// The grasps.json contract ("primgrasp-grasps-1", docs/file_formats.md): written by `plan`, read
/// by `evaluate`. Poses are the palm frame H in the scene frame; quaternions [x, y, z, w].

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "model/scene.h"
#include "planning/planner.h"

namespace pipeline {

struct GraspsFileInfo {
  std::string source;  ///< The model or cloud the plan came from, as the user named it.
  std::string hand;    ///< The hand's name.
  std::string frame;   ///< The frame every pose is in ("world", "sensor").
  unsigned seed = 0;
  bool reproducible = false;           ///< Write timings as 0 so that files are byte-identical.
  std::optional<model::ArmMount> arm;  ///< The arm the hand was on, if any.
};

nlohmann::ordered_json PoseJson(const Eigen::Isometry3d& X);
nlohmann::ordered_json GraspsJson(const GraspsFileInfo& info,
                                  const std::vector<planning::ObjectPlan>& plans,
                                  const hand::HandModel& hand);

/// The text of grasps.json as `plan` writes it: GraspsJson of `plans` of `scene` (its frame and
/// arm) planned from `source` with `seed`, one space of indent, a newline at the end.
std::string GraspsJsonText(const model::Scene& scene, const std::string& source, unsigned seed,
                           bool reproducible, const std::vector<planning::ObjectPlan>& plans,
                           const hand::HandModel& hand);

}  // namespace pipeline
