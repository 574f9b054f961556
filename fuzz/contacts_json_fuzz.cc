// The contacts file of `primgrasp quality` (pipeline::ReadContactsFile).
#include "fuzz/fuzz_input.h"
#include "pipeline/contacts_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return fuzz::LoadScratch("contacts.json", data, size,
                           [](const std::string& path) { pipeline::ReadContactsFile(path); });
}
