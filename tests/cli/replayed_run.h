// A run read as the commands read it: its compact trace replayed (pipeline/run_data.h), so that
// every step has its costs and contributions.
#pragma once

#include <filesystem>

#include "common/run_command.h"
#include "pipeline/run_data.h"

namespace testing_common {

inline augment::AugmentationRun replayedRun(const std::filesystem::path& run) {
  pipeline::RunSource source;
  source.run = run.string();
  source.cache = testCacheDir();
  return pipeline::loadRunData(source).run;
}

}  // namespace testing_common
