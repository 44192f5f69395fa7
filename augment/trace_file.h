// The compact trace of a run: trace.bin beside augmentations.json (format augscope.trace,
// version 1). It stores only what cannot be recomputed: per step its phase, indices, transform X
// (R and t, every bit) and step size; per augmentation its target X_target (every bit) and its
// number of steps. Costs, gradients and per-point contributions are deterministic functions of X
// and are recomputed on reading (trace_replay.h).
//
// Layout (all numbers little-endian):
//   bytes 0..7    "AUGTRACE"
//   bytes 8..11   u32 H, the length of the header
//   next H bytes  the header, JSON: {"format": "augscope.trace", "version": 1, "augmentations": A,
//                 "steps": N, "columns": [{"name", "dtype" (numpy's, e.g. "<f8"), "shape"}, ...]}
//   the rest      one zlib stream: the columns in header order, each byte-shuffled (the first byte
//                 of every value, then every second byte, ...), so that zlib finds the sign and
//                 exponent bytes that slowly changing doubles share.
// Columns, in order:
//   per augmentation (A rows, in augmentations.json order):
//     steps <u4 [A]; target_R <f8 [A,3,3] (row-major); target_t <f8 [A,3]
//   per step (N rows, augmentation after augmentation; a step's iteration is its row within its
//   augmentation):
//     outer <u2 [N]; inner <u2 [N]; phase |u1 [N] (0 target, 1 descent, 2 ik, 3 check);
//     R <f8 [N,3,3] (row-major); t <f8 [N,3]; step_size <f8 [N]
// augment/README.md has a numpy reader; python/augscope/trace_file.py is one.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "augment/se3.h"
#include "augment/trace.h"

namespace augment {

inline constexpr const char* kTraceFileFormat = "augscope.trace";
inline constexpr int kTraceFileVersion = 1;
inline constexpr const char* kTraceFileName = "trace.bin";

// One augmentation's part of the file, as read back.
struct TraceRecord {
  RigidTransform target;
  Trace trace;  // X, phase, indices and step size of each step (the rest unset)
};

// One augmentation's part, as written: read in place, the steps' other fields ignored.
struct TraceSource {
  const RigidTransform* target = nullptr;
  const Trace* trace = nullptr;
};

// The file's bytes. Throws std::logic_error for a step whose iteration is not its position or
// whose indices do not fit u16.
std::string encodeTraceFile(const std::vector<TraceSource>& sources);
// Throws core::InputError naming `file` and the problem for anything malformed: a wrong magic,
// header, column list or length, a stream that does not inflate to exactly the columns, a phase
// out of range, a non-finite number or an R that is not a rotation.
std::vector<TraceRecord> decodeTraceFile(const std::string& bytes,
                                         const std::filesystem::path& file);

}  // namespace augment
