// A hand folder as `--hand DIR` reads it (hand::HandModel::Load): the input is hand.urdf, a line
// "----- grasp.yaml -----", then grasp.yaml.
#include <stdexcept>

#include "fuzz/fuzz_input.h"
#include "hand/hand_model.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto parts = fuzz::SplitInput(data, size, "\n----- grasp.yaml -----\n", 2);
  fuzz::WriteScratch("hand.urdf", parts[0]);
  fuzz::WriteScratch("grasp.yaml", parts[1]);
  try {
    hand::HandModel::Load(fuzz::ScratchDir().string());
  } catch (const std::exception&) {
  }
  return 0;
}
