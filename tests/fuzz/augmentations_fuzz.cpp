// Fuzzes the reader of augmentations.json (augment::loadAugmentations), which render, video,
// view and inspect use. Seeds: tests/fuzz/corpus/augmentations/ (small runs made by augment).
#include "augment/augmentation_io.h"
#include "core/input_error.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto path = fuzz::writeInput(data, size, "augmentations.json");
  try {
    augment::loadAugmentations(path);
  } catch (const core::InputError&) {
  }
  return 0;
}
