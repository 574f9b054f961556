#include "app/cloud_common.h"

#include <algorithm>
#include <filesystem>
#include <stdexcept>

namespace app {

void AddCloudSettings(CLI::App* sub, CloudSettings* s) {
  sub->add_option("--units", s->units, "Length unit of the cloud file: m, mm or auto (detected)")
      ->check(CLI::IsMember({"m", "mm", "auto"}))
      ->capture_default_str();
  sub->add_option("--max-range", s->max_range, "Drop points farther than this from the sensor (m)")
      ->capture_default_str();
  sub->add_option("--voxel-size", s->voxel_size, "Voxel-grid downsampling edge (m); 0: none")
      ->capture_default_str();
  sub->add_option("--up", s->up,
                  "Rough up direction in the cloud's frame, 3 numbers, a hint that may be off by "
                  "up to 30 degrees (default: from the data)")
      ->expected(3);
  sub->add_option("--sensor", s->sensor,
                  "Where the sensor was in the cloud's frame, x y z in metres (default: the PCD "
                  "VIEWPOINT, else the origin, or estimated above the table when that is below it)")
      ->expected(3);
}

perception::SceneFitOptions MakeFitOptions(const CloudSettings& s, unsigned seed) {
  perception::SceneFitOptions o;
  o.load.units = s.units;
  o.clean.max_range = s.max_range;
  o.clean.voxel_size = s.voxel_size;
  if (!s.up.empty()) {
    const Eigen::Vector3d up(s.up[0], s.up[1], s.up[2]);
    if (!up.allFinite() || up.norm() < 1e-12) {
      throw std::invalid_argument("--up: must be finite and non-zero; got [" +
                                  std::to_string(up.x()) + ", " + std::to_string(up.y()) + ", " +
                                  std::to_string(up.z()) + "]");
    }
    o.up_C = up;
  }
  if (!s.sensor.empty()) {
    const Eigen::Vector3d sensor(s.sensor[0], s.sensor[1], s.sensor[2]);
    if (!sensor.allFinite()) throw std::invalid_argument("--sensor: must be finite");
    o.sensor_C = sensor;
  }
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

}  // namespace app
