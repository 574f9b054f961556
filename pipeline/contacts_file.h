#pragma once
// The contacts file of `primgrasp quality`: {"contacts": [{"position", "normal", "friction"}],
// "center"?, "torque_scale"?} (docs/quality.md).

#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

#include "planning/quality.h"

namespace pipeline {

/// One grasp given as contacts, with the optional centre and torque scale of its wrench space.
struct QualityInput {
  std::vector<planning::Contact> contacts;
  std::optional<Eigen::Vector3d> center;
  std::optional<double> torque_scale;
};

/// Reads a contacts file; throws std::runtime_error naming the file and the field (a missing or
/// unknown key, a non-finite number, a zero normal, a negative friction, a torque scale <= 0).
QualityInput ReadContactsFile(const std::string& path);

}  // namespace pipeline
