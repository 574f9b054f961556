// A mesh PLY as a model's `mesh:` or a plan's object mesh is read (model::ReadPly).
#include "fuzz/fuzz_input.h"
#include "model/mesh.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return fuzz::LoadScratch("mesh.ply", data, size,
                           [](const std::string& path) { model::ReadPly(path); });
}
