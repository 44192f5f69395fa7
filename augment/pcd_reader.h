// Guarded PCD reading. PCL's loaders crash on empty or garbage files and read non-numeric ASCII
// values silently as 0, so the header is read and checked first (fields x, y, z present; the point
// count as expected; the body as long as the header says), ASCII bodies are validated token by
// token, and every coordinate must be finite. Errors are core::InputError naming the file.
#pragma once

#include <filesystem>

#include "augment/example.h"

namespace augment {

// Reads the x, y, z fields of a PCD file. expected_points < 0 accepts any non-zero count.
Points readPcdPoints(const std::filesystem::path& path, int expected_points);

}  // namespace augment
