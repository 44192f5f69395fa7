// Fuzzes the reader of trace.bin (augment::decodeTraceFile), which every command that draws a
// version 2 run uses: a header length, a JSON header, a zlib stream and its columns. Seeds:
// tests/fuzz/corpus/trace/ (the traces of small runs made by augment).
#include <string>

#include "augment/trace_file.h"
#include "core/input_error.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    augment::decodeTraceFile(std::string(reinterpret_cast<const char*>(data), size), "trace.bin");
  } catch (const core::InputError&) {
  }
  return 0;
}
