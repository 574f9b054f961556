// A plan's obstacles.bt as `primgrasp view` reads it (perception::LoadObstacleVoxels).
#include "fuzz/fuzz_input.h"
#include "perception/obstacle_map.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return fuzz::LoadScratch("obstacles.bt", data, size,
                           [](const std::string& path) { perception::LoadObstacleVoxels(path); });
}
