// scores.json, written by `augscope evaluate --shard I/N`: every scored example of the shard's
// runs, lossless, so that `augscope merge` can summarize the union of the shards exactly as one
// `evaluate` over all runs would (evaluation_report.h). Format `augscope.scores`, version 1:
//   {"format": "augscope.scores", "version": 1,
//    "runs": [{"position": P (0-based, in the full run list), "file": that list's entry (the run
//              file or folder, as shard.json's run.files has it),
//              "transform_bounds": {"translation_min": [3], "translation_max", "rotation_min",
//                                   "rotation_max"},
//              "original": score | null, "augmentations": [score, ...]}, ...]}
//   score = {"method", "run", "example", "index", "accepted", "used", "tangent": [6],
//            "resim": {"mean", "max", "settled"},
//            "relevance": {"contact_kept", "original_contacts", "delta_min_distance",
//                          "in_workspace"},
//            "ropes": [[[x, y, z], ...] per state]}
// Doubles are written as nlohmann dumps them (shortest form that reads back to the same bits);
// non-finite ones (contact_kept is NaN without original contacts) as "nan", "inf" or "-inf".
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "augment/evaluation.h"
#include "augment/scene.h"

namespace pipeline {

inline constexpr const char* kScoresFormat = "augscope.scores";
inline constexpr const char* kScoresFileName = "scores.json";

struct ScoredRun {
  int position = 0;  // in the full run list
  std::string file;  // the run list's entry
  augment::TransformBounds bounds;
  // The original's score; absent when an earlier run of the same example scored it (evaluate
  // scores each example's original once, with its first run).
  std::optional<augment::ScoredExample> original;
  std::vector<augment::ScoredExample> augmentations;
};

nlohmann::json scoresJson(const std::vector<ScoredRun>& runs);
// Throws core::InputError naming the file and the key path.
std::vector<ScoredRun> readScores(const std::filesystem::path& file);

}  // namespace pipeline
