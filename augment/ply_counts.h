// The counts a PLY file declares, checked against what the file can hold before assimp 5.2 reads
// it: assimp reserves each element's declared count and each face's declared list length before
// it reads them (regressions/mesh/ply_list_declares_600m_indices asked for 2.4 GB).
#pragma once

#include <filesystem>
#include <string>

namespace augment {

// `bytes` is the whole file. Throws core::InputError naming `path` when an element count or a list
// length exceeds what the rest of the file can hold (every ASCII value takes at least two bytes, a
// binary one its type's size), a list length exceeds its length type, or a header line is not
// one of PLY's.
void checkPlyCounts(const std::filesystem::path& path, const std::string& bytes);

}  // namespace augment
