#pragma once
/// @file
/// The perception options a user of a cloud plan or a fit can set, and the fit's options made from
/// them.

#include <string>
#include <vector>

#include "perception/scene_fit.h"

namespace pipeline {

struct CloudOptions {
  std::string units = "auto";  ///< m, mm or auto.
  double max_range = 2.0;      ///< m from the sensor.
  double voxel_size = 0.003;   ///< m.
  std::vector<double> up;      ///< Rough up direction in the sensor frame; empty: (0, -1, 0).
};

/// The perception options for `options` and `seed`; throws std::invalid_argument naming the
/// command-line option (--max-range, --voxel-size, --up) when they are invalid.
perception::SceneFitOptions MakeFitOptions(const CloudOptions& options, unsigned seed);

/// Whether `path` names a cloud file (.pcd or .ply, any case) rather than a model.
bool IsCloudPath(const std::string& path);

}  // namespace pipeline
