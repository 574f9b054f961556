// A plan's grasps.json as `primgrasp evaluate` and `simulate` read it (pipeline::ReadGraspsFile).
#include "fuzz/fuzz_input.h"
#include "pipeline/grasps_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return fuzz::LoadScratch("grasps.json", data, size,
                           [](const std::string& path) { pipeline::ReadGraspsFile(path); });
}
