// A model or world file as `primgrasp plan MODEL.yaml` and `evaluate --model` read it
// (model::LoadScene). A relative `mesh:` resolves in the scratch folder, where mesh.ply is a
// small valid mesh.
#include "fuzz/fuzz_input.h"
#include "model/scene.h"

namespace {
constexpr const char* kMesh =
    "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
    "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
    "0 0 0\n0.1 0 0\n0 0.1 0\n3 0 1 2\n";
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::string mesh = fuzz::WriteScratch("mesh.ply", kMesh);
  return fuzz::LoadScratch("scene.yaml", data, size,
                           [](const std::string& path) { model::LoadScene(path); });
}
