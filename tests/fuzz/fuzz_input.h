// FuzzInput: hands a libFuzzer input to a loader that reads files. The bytes are written to a file
// with the name (and so the format extension) the loader expects, in a per-process folder under
// the temp dir that holds `assets` and `scenes` links to the source tree, so relative paths in a
// fuzzed scene or recording resolve to the bundled meshes, URDF and recordings.
//
// The oracle of every target: the loader returns or throws core::InputError (bad input, one
// line). Any other exception escapes to libFuzzer and is reported as a crash, like a segfault,
// a sanitizer report or a hang (-timeout).
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#ifndef AUGSCOPE_SOURCE_DIR
#error "AUGSCOPE_SOURCE_DIR must name the source tree"
#endif

namespace fuzz {

// The per-process folder: <tmp>/augscope_fuzz_<pid>/{assets,scenes} -> source tree, removed
// when the process exits.
inline const std::filesystem::path& workDir() {
  static const std::filesystem::path dir = [] {
    const std::filesystem::path d =
        std::filesystem::temp_directory_path() / ("augscope_fuzz_" + std::to_string(::getpid()));
    std::filesystem::create_directories(d / "scenes");
    std::error_code ec;
    std::filesystem::create_directory_symlink(std::filesystem::path(AUGSCOPE_SOURCE_DIR) / "assets",
                                              d / "assets", ec);
    return d;
  }();
  // Registered after `dir` is made, so it runs before `dir` is destroyed. remove_all removes the
  // link, not the tree it points to.
  static const bool removed_at_exit = [] {
    return std::atexit([] {
             std::error_code ignored;
             std::filesystem::remove_all(dir, ignored);
           }) == 0;
  }();
  (void)removed_at_exit;
  return dir;
}

// Writes the input to workDir()/relative and returns that path.
inline std::filesystem::path writeInput(const uint8_t* data, size_t size,
                                        const std::string& relative) {
  const std::filesystem::path p = workDir() / relative;
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return p;
}

}  // namespace fuzz
