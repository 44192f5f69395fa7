// Fuzzes the guarded PCD reader (augment::readPcdPoints), which must stand between PCL and every
// file: Debian's PCL 1.13 itself segfaults on an empty PCD. Seeds: tests/fuzz/corpus/pcd/.
#include "augment/pcd_reader.h"
#include "core/input_error.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto path = fuzz::writeInput(data, size, "fuzz_rope.pcd");
  try {
    augment::readPcdPoints(path, -1);
  } catch (const core::InputError&) {
  }
  return 0;
}
