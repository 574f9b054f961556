#include "pipeline/cloud_options.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <stdexcept>

namespace pipeline {

perception::SceneFitOptions MakeFitOptions(const CloudOptions& s, unsigned seed) {
  perception::SceneFitOptions o;
  o.load.units = s.units;
  o.clean.max_range = s.max_range;
  o.clean.voxel_size = s.voxel_size;
  if (!s.up.empty()) {
    const Eigen::Vector3d up(s.up[0], s.up[1], s.up[2]);
    if (s.up.size() != 3 || !up.allFinite() || up.norm() < 1e-12) {
      throw std::invalid_argument("--up: must be 3 finite numbers, not all zero; got [" +
                                  std::to_string(up.x()) + ", " + std::to_string(up.y()) + ", " +
                                  std::to_string(up.z()) + "]");
    }
    o.up_C = up;
  }
  if (!s.sensor.empty()) {
    const Eigen::Vector3d sensor(s.sensor[0], s.sensor[1], s.sensor[2]);
    if (s.sensor.size() != 3 || !sensor.allFinite()) {
      throw std::invalid_argument("--sensor: must be 3 finite numbers (m)");
    }
    o.sensor_C = sensor;
  }
  if (s.frame.empty() || s.frame.find_first_of(" \t\n\"'") != std::string::npos) {
    throw std::invalid_argument(
        "--frame: must be a non-empty name without spaces or quotes; got '" + s.frame + "'");
  }
  o.frame = s.frame;
  o.fit.seed = seed;
  std::string error;
  if (!o.IsValid(&error)) {
    // Name the option the user set rather than the struct field when we can.
    if (error.rfind("clean.max_range", 0) == 0) error = "--max-range: " + error;
    if (error.rfind("clean.voxel_size", 0) == 0) error = "--voxel-size: " + error;
    throw std::invalid_argument(error);
  }
  return o;
}

bool IsCloudPath(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  return ext == ".pcd" || ext == ".ply";
}

}  // namespace pipeline
