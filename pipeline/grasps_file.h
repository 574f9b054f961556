#pragma once
/// @file
/// The parts of grasps.json ("primgrasp-grasps-1", docs/grasps_format.md) that re-executing a
/// grasp needs: per object, each listed grasp's rank and its candidate (preshape, primitive, rule,
/// start pose H in the file's frame) and the planned DOF values.

#include <optional>
#include <string>
#include <vector>

#include "planning/grasp_generation.h"

namespace pipeline {

struct ListedGrasp {
  int rank = 0;
  planning::GraspCandidate candidate;
  /// The hand's DOF values at the planned grasp (`dofs`, rad or m), when the file gives them.
  std::optional<Eigen::VectorXd> dofs;
};

struct ListedObject {
  std::string name;
  std::vector<ListedGrasp> grasps;
};

struct GraspsFile {
  std::string frame;
  std::string hand;
  std::vector<ListedObject> objects;
};

/// Reads the grasps.json at `path`. Other fields are ignored: later versions may add some. Throws
/// std::runtime_error naming the file and the field ("grasps.json: objects[0].grasps[3].rank:
/// expected a whole number >= 1; got 0") when it cannot be read or is not such a file.
GraspsFile ReadGraspsFile(const std::string& path);

}  // namespace pipeline
