// An arm folder as a world's arm is read (arm::ArmModel::Load of a folder holding arm.yaml).
#include "arm/arm_model.h"
#include "fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return fuzz::LoadScratch("arm.yaml", data, size, [](const std::string&) {
    arm::ArmModel::Load(fuzz::ScratchDir().string());
  });
}
