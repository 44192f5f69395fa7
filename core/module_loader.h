// Modules: the heavy optional dependencies (FFmpeg for MP4, PCL's I/O for PCD files, its filters
// and segmentation for rope clouds, OpenCV's HighGUI for the window and its image codecs for TIFF
// and JPEG) sit in small shared libraries that a process loads on first use. Linked directly, they
// are about 220 of the binary's 300 shared libraries, which every process would map and relocate
// at start (docs/benchmarks.md).
//
// A module is lib<name>.so in AUGSCOPE_MODULE_DIR: the environment variable if set, else the
// build's modules/ folder. It exports its entry points with C linkage; their C++ signatures are
// declared once, in the header that both the module and its caller include.
#pragma once

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <map>
#include <mutex>
#include <stdexcept>
#include <string>

namespace core {

inline std::filesystem::path moduleDirectory() {
  if (const char* dir = std::getenv("AUGSCOPE_MODULE_DIR"); dir && *dir) return dir;
  return AUGSCOPE_MODULE_DIR;
}

// The module's handle, loaded once per process and never unloaded (its code may still be on a
// stack or in an exception in flight). Throws std::runtime_error naming the file.
inline void* moduleHandle(const std::string& name) {
  static std::mutex mutex;
  static std::map<std::string, void*> loaded;
  const std::lock_guard<std::mutex> lock(mutex);
  if (const auto it = loaded.find(name); it != loaded.end()) return it->second;
  const std::filesystem::path file = moduleDirectory() / ("lib" + name + ".so");
  void* handle = dlopen(file.c_str(), RTLD_NOW | RTLD_LOCAL | RTLD_NODELETE);
  if (!handle) {
    const char* why = dlerror();
    throw std::runtime_error("cannot load augscope's module " + file.string() + ": " +
                             (why ? why : "unknown error") +
                             " (set AUGSCOPE_MODULE_DIR to the build's modules/ folder)");
  }
  loaded.emplace(name, handle);
  return handle;
}

// The entry point `symbol` of module `name`, as a function of type F.
template <class F>
F* moduleFunction(const std::string& name, const char* symbol) {
  void* handle = moduleHandle(name);
  void* address = dlsym(handle, symbol);
  if (!address) {
    throw std::runtime_error("augscope's module lib" + name + ".so has no entry point " + symbol);
  }
  return reinterpret_cast<F*>(address);
}

}  // namespace core
