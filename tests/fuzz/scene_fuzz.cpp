// Fuzzes the scene loader (augment::loadScene): JSON, key checks, mesh loading of the paths it
// names (they resolve to the bundled meshes through fuzz_input.h's links). Seeds: scenes/.
#include "augment/scene.h"
#include "core/input_error.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto path = fuzz::writeInput(data, size, "scenes/fuzz_scene.json");
  try {
    augment::loadScene(path);
  } catch (const core::InputError&) {
  }
  return 0;
}
