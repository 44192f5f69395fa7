// Resuming a killed `augscope batch` (--resume): which examples are already finished. Outputs are
// written per example as soon as its augmentations are done, augmentations.json last and through
// a rename, so its presence under the final name marks the example's folder as complete. A
// finished example is skipped only when its augmentations.json was made with the same settings
// this run would record (format, source, example, scene, seed, settings, moved points,
// objectives); a file from other settings is an error rather than a silent mix of two runs.
#pragma once

#include <filesystem>
#include <optional>

#include "augment/augmentation_io.h"

namespace pipeline {

struct FinishedExample {
  int accepted = 0;  // from the file's summary, for the batch's summary line
};

// The finished example in `dir` (DIR/<example>), or nullopt when it must be (re)computed: no
// augmentations.json, an unreadable one, fewer augmentations than asked, or a missing
// aug_NNN.json of an accepted one. Throws core::InputError naming the file and the first differing
// key when it was made with other settings than `header` (the run record without augmentations).
std::optional<FinishedExample> finishedExample(const augment::AugmentationRun& header, int count,
                                               const std::filesystem::path& dir);

// Removes the temporary files (".NAME.tmp-XXXXXX") a killed writer left in `dir`; returns how
// many. Final names are never touched.
int removeTemporaries(const std::filesystem::path& dir);

}  // namespace pipeline
