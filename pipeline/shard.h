// Shards: `augscope batch FOLDER --shard I/N` augments a deterministic subset of a folder's
// recordings, so N machines (e.g. a Slurm array job) can share one dataset, and `augscope merge`
// puts the N outputs back together. The recordings (*.json) are sorted by file name and shard I
// (1-based) takes every N-th one starting at the I-th; every augmentation's seed derives from (run
// seed, example name, index, attempt) only (augment/seeds.h), so the merged folders equal a
// single-machine batch byte for byte (apart from "timing").
//
// `augscope render BATCH_DIR --out GALLERY_DIR --shard I/N` and `augscope evaluate RUN... --shard
// I/N` shard the same way over their sorted run lists; merge puts their galleries and scores back
// together too.
//
// Each shard output also holds DIR/shard.json (format `augscope.shard`, version 1), which merge
// uses to check that the shards belong together:
//   {"format": "augscope.shard", "version": 1, "kind": "batch", "shard": I, "of": N,
//    "run": {"folder", "files": [every recording of the folder], "seed", "method", "count",
//            "attempts", "trace", "scene_override"},
//    "examples": [the example names this shard wrote],
//    "scenes": {scene file: fnv1a64 of its bytes (hex)}}
// (a manifest without "kind" is a batch's). The render and evaluate shards' manifests are the same
// with "kind": "render" or "evaluate", "run" holding the settings that change their outputs and
// "files" (every run of the list), and what the shard wrote under "examples" (render: the example
// names, one PNG each) or "runs" (evaluate: the run files it scored).
#pragma once

#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "pipeline/augment_pipeline.h"

namespace pipeline {

inline constexpr const char* kShardFormat = "augscope.shard";
inline constexpr const char* kShardManifestName = "shard.json";

struct Shard {
  int index = 1;  // 1..count
  int count = 1;
  bool enabled = false;  // false: no --shard given (the whole folder, no manifest)
};

// "I/N" with 1 ≤ I ≤ N; "" gives a disabled shard. Throws core::InputError otherwise.
Shard parseShard(const std::string& text);

// The files of shard `shard` out of `sorted_files` (every N-th, starting at the I-th).
std::vector<std::filesystem::path> shardFiles(
    const std::vector<std::filesystem::path>& sorted_files, const Shard& shard);

// The manifest of one shard (see above). `scene_files` are the scenes its examples used.
nlohmann::json shardManifest(const Shard& shard, const std::filesystem::path& folder,
                             const std::vector<std::filesystem::path>& all_files,
                             const AugmentOptions& options,
                             const std::vector<std::string>& example_names,
                             const std::vector<std::filesystem::path>& scene_files);

// The manifest of a render or evaluate shard (see above); `run` must hold "files".
nlohmann::json shardManifest(const std::string& kind, const Shard& shard, nlohmann::json run,
                             const std::vector<std::string>& items,
                             const std::vector<std::filesystem::path>& scene_files);
// The key of a manifest's list of what the shard wrote: "runs" for evaluate, else "examples".
const char* shardItemsKey(const std::string& kind);

// Writes DIR/shard.json (creating DIR), through a temporary file and a rename.
void writeShardManifest(const std::filesystem::path& dir, const nlohmann::json& manifest);

// fnv1a64 of a file's bytes as 16 hex digits (core::InputError naming the file if unreadable).
std::string fileFingerprint(const std::filesystem::path& file);

}  // namespace pipeline
