// A batch's summary.jsonl as `primgrasp batch --resume` and `--merge` read it
// (pipeline::ReadBatchSummary, with and without repairing a cut last line).
#include "fuzz/fuzz_input.h"
#include "pipeline/batch_summary.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  for (const bool repair : {false, true}) {
    fuzz::LoadScratch("summary.jsonl", data, size,
                      [&](const std::string& path) { pipeline::ReadBatchSummary(path, repair); });
  }
  return 0;
}
