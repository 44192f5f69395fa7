// Fuzzes the recording loader (augment::loadExample): JSON, states, actions, joints, inline ropes
// and PCD ropes named relative to the file. Seeds: assets/examples/.
#include "augment/example.h"
#include "core/input_error.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto path = fuzz::writeInput(data, size, "scenes/fuzz_recording.json");
  try {
    augment::loadExample(path);
  } catch (const core::InputError&) {
  }
  return 0;
}
