// A PLY cloud as `primgrasp plan CLOUD.ply` reads it (perception::LoadCloud, units detected).
#include "fuzz/fuzz_input.h"
#include "perception/load_cloud.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return fuzz::LoadScratch("cloud.ply", data, size,
                           [](const std::string& path) { perception::LoadCloud(path); });
}
