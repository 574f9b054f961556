// A batch manifest as `primgrasp batch MANIFEST` reads it (pipeline::ReadBatchManifest). Its
// folder holds a.pcd, b.ply and m.yaml, so names and patterns can match.
#include "fuzz/fuzz_input.h"
#include "pipeline/batch_manifest.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const bool files = [] {
    for (const char* name : {"a.pcd", "b.ply", "m.yaml"}) fuzz::WriteScratch(name, "");
    return true;
  }();
  (void)files;
  return fuzz::LoadScratch("manifest.txt", data, size,
                           [](const std::string& path) { pipeline::ReadBatchManifest(path); });
}
