// Raw recording: a recording (example.h) whose states hold a depth camera's cloud of the rope
// instead of its ordered points, `"rope": {"cloud": "state_000.pcd"}` (a PCD path relative to the
// file; any number of points, fields x y z), with the grippers, joints, actions and label of a
// standard recording. `augscope fit-rope` turns it into a standard one (recording_fit.h).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "augment/example.h"

namespace augment {

struct RawRecording {
  std::filesystem::path file;
  Example example;  // every state's rope is `expected_points` zeros until fitted
  std::vector<Points> clouds;
  std::vector<std::string> cloud_names;  // as written in the file
};

// Throws core::InputError naming the file and the state (states[k].rope.cloud) for a missing, empty
// or malformed PCD file and a non-finite coordinate, and everything exampleFromJson rejects.
RawRecording loadRawRecording(const std::filesystem::path& path, int expected_points);

}  // namespace augment
