#pragma once
// What `fit` and `plan CLOUD` share: the perception options a user can set.

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "perception/scene_fit.h"

namespace app {

struct CloudSettings {
  std::string units = "auto";  ///< m, mm or auto.
  double max_range = 2.0;      ///< m from the sensor.
  double voxel_size = 0.003;   ///< m.
  std::vector<double> up;      ///< Rough up direction in the cloud's frame; empty: from the data.
  std::vector<double> sensor;  ///< The sensor's position in the cloud's frame; empty: the file's.
};

/// Adds --units, --max-range, --voxel-size, --up, --sensor to `sub`.
void AddCloudSettings(CLI::App* sub, CloudSettings* settings);

/// The perception options for `settings` and `seed`; throws std::invalid_argument naming the
/// option when they are invalid.
perception::SceneFitOptions MakeFitOptions(const CloudSettings& settings, unsigned seed);

/// Whether `path` names a cloud file (.pcd or .ply, any case) rather than a model.
bool IsCloudPath(const std::string& path);

}  // namespace app
