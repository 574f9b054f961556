#pragma once
// What `fit` and `plan CLOUD` share: the command-line options of the perception settings.

#include <CLI/CLI.hpp>

#include "pipeline/cloud_options.h"

namespace app {

/// Adds --units, --max-range, --voxel-size, --up, --sensor, --frame to `sub`.
void AddCloudSettings(CLI::App* sub, pipeline::CloudOptions* settings);

}  // namespace app
