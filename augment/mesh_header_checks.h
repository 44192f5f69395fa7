// Checks on a mesh file's header that run before assimp reads it: the malformed headers that
// assimp 5.2 (Debian 12) does not survive. Each was found by tests/fuzz (regressions/mesh/).
#pragma once

#include <filesystem>

namespace augment {

// Throws core::InputError naming `path` when its header would hang assimp or make it allocate more
// than the file can describe. A file assimp cannot open is left for assimp to report.
void checkMeshHeader(const std::filesystem::path& path);

}  // namespace augment
