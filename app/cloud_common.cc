#include "app/cloud_common.h"

namespace app {

void AddCloudSettings(CLI::App* sub, pipeline::CloudOptions* s) {
  sub->add_option("--units", s->units, "Length unit of the cloud file: m, mm or auto (detected)")
      ->check(CLI::IsMember({"m", "mm", "auto"}))
      ->capture_default_str();
  sub->add_option("--max-range", s->max_range, "Drop points farther than this from the sensor (m)")
      ->capture_default_str();
  sub->add_option("--voxel-size", s->voxel_size, "Voxel-grid downsampling edge (m); 0: none")
      ->capture_default_str();
  sub->add_option("--up", s->up,
                  "Rough up direction in the sensor frame, 3 numbers (default 0 -1 0: the optical "
                  "frame's -y)")
      ->expected(3);
}

}  // namespace app
