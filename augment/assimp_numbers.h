// How assimp 5.2 reads a count from text (its strtoul10): the decimal digits from `at`, in 32-bit
// unsigned arithmetic that wraps around. The header checks of mesh_header_checks.cpp and
// ply_counts.cpp compare what assimp will allocate, so they read counts the same way.
#pragma once

#include <cstdint>
#include <string>

namespace augment {

// Reads the digits starting at `at` and moves `at` past them.
inline uint32_t assimpUnsigned(const std::string& text, size_t& at) {
  uint32_t value = 0;
  while (at < text.size() && text[at] >= '0' && text[at] <= '9') {
    value = value * 10u + static_cast<uint32_t>(text[at++] - '0');
  }
  return value;
}

}  // namespace augment
