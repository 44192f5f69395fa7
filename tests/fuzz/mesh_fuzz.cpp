// Fuzzes the mesh loader (augment::loadMesh, assimp) and the watertightness check run on what it
// returns. The first input byte picks the format extension assimp dispatches on; the rest is the
// file. Seeds: tests/fuzz/corpus/mesh/ (the bundled OBJ meshes, and STL/PLY/OFF conversions, each
// with its selector byte).
#include "augment/mesh.h"
#include "core/input_error.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  static const char* const kExtensions[] = {".obj", ".stl", ".ply", ".off", ".dae"};
  const char* ext = kExtensions[data[0] % 5];
  const auto path = fuzz::writeInput(data + 1, size - 1, std::string("fuzz_mesh") + ext);
  try {
    const augment::TriangleMesh mesh = augment::loadMesh(path);
    augment::checkWatertight(mesh);
  } catch (const core::InputError&) {
  }
  return 0;
}
