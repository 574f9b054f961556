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
  std::vector<double> up;      ///< Rough up direction in the cloud's frame; empty: from the data.
  std::vector<double>
      sensor;  ///< The sensor's position in the cloud's frame (m); empty: the file's.
  std::string frame = "sensor";  ///< The name of the cloud's frame, for the poses written.
};

/// The perception options for `options` and `seed`; throws std::invalid_argument naming the
/// command-line option (--max-range, --voxel-size, --up, --sensor, --frame) when they are invalid.
perception::SceneFitOptions MakeFitOptions(const CloudOptions& options, unsigned seed);

/// Whether `path` names a cloud file (.pcd or .ply, any case) rather than a model.
bool IsCloudPath(const std::string& path);

}  // namespace pipeline
