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
  if (!s.up.empty()) o.support.up_C = Eigen::Vector3d(s.up[0], s.up[1], s.up[2]);
  o.fit.seed = seed;
  std::string error;
  if (!o.IsValid(&error)) {
    // Name the option the user set rather than the struct field when we can.
    if (error.rfind("clean.max_range", 0) == 0) error = "--max-range: " + error;
    if (error.rfind("clean.voxel_size", 0) == 0) error = "--voxel-size: " + error;
    if (error.rfind("support.up_C", 0) == 0) error = "--up: " + error;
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
