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
                  "Rough up direction in the cloud's frame, 3 numbers, a hint that may be off by "
                  "up to 30 degrees (default: from the data)")
      ->expected(3);
  sub->add_option("--sensor", s->sensor,
                  "Where the sensor was in the cloud's frame, x y z in metres (default: the PCD "
                  "VIEWPOINT, else the origin, or estimated above the table when that is below it)")
      ->expected(3);
  sub->add_option("--frame", s->frame,
                  "Name of the cloud's frame, written with every pose (e.g. base_link)")
      ->capture_default_str();
}

}  // namespace app
