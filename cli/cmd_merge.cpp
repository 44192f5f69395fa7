// `augscope merge SHARD_DIR... --out DIR`: puts the outputs of `augscope batch --shard I/N`,
// `augscope render BATCH_DIR --out GALLERY_DIR --shard I/N` or `augscope evaluate RUN... --shard
// I/N` back together, equal to what one machine would have written:
//   batch     one batch folder (each example folder copied under a temporary name, then renamed);
//   render    one gallery folder of <example>.png (each copied the same way);
//   evaluate  the evaluation outputs, summarized from the union of the shards' scores in the
//             unsharded order (evaluate_runs.h), so every file has the unsharded bytes.
// Every shard must carry its shard.json (shard.h) and all must be of one kind and come from the
// same run: the same run list and settings (batch: seed, method, count, attempts, trace, scene
// override; render: layout, augmentation, steps and view options; evaluate: seed, bootstrap,
// worst, include_rejected) and scene files, with shards 1..N each given once. Anything else is bad
// input: one line, exit 2, nothing written. Neither the merged folder nor an unsharded one holds a
// shard.json.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <map>
#include <memory>
#include <set>

#include "augment/json_reader.h"
#include "cli/commands.h"
#include "core/input_error.h"
#include "pipeline/evaluation_scores.h"
#include "pipeline/shard.h"
#include "viz/evaluate_runs.h"

namespace cli {
namespace {

namespace fs = std::filesystem;

struct MergeCommand {
  std::vector<std::string> shards;
  std::string out;
};

struct ShardOutput {
  fs::path dir;
  fs::path manifest_file;
  std::string kind;  // batch, render or evaluate
  int index = 0, count = 0;
  nlohmann::json run;  // without "folder" (the same data may sit at different paths)
  std::map<std::string, std::string> scenes;
  std::vector<std::string> items;  // what it wrote: examples (batch, render) or runs (evaluate)
};

// What one item of a shard is on disk, for the messages and the presence check.
fs::path itemPath(const ShardOutput& s, const std::string& item) {
  if (s.kind == "render") return s.dir / (item + ".png");
  if (s.kind == "evaluate") return s.dir / pipeline::kScoresFileName;
  return s.dir / item / "augmentations.json";
}

ShardOutput readShard(const fs::path& dir) {
  ShardOutput s;
  s.dir = dir;
  s.manifest_file = dir / pipeline::kShardManifestName;
  if (!fs::is_regular_file(s.manifest_file)) {
    throw core::InputError(dir.string() + ": has no " + pipeline::kShardManifestName +
                           " (not an output of augscope batch, render or evaluate --shard)");
  }
  const nlohmann::json doc = augment::readJsonFile(s.manifest_file);
  const augment::JsonReader root(doc, s.manifest_file);
  if (root.at("format").string() != pipeline::kShardFormat) {
    root.at("format").fail(std::string("is not ") + pipeline::kShardFormat);
  }
  if (root.at("version").integer() != 1) root.at("version").fail("is not 1");
  s.kind = root.has("kind") ? root.at("kind").string() : "batch";  // older batch shards
  if (s.kind != "batch" && s.kind != "render" && s.kind != "evaluate") {
    root.at("kind").fail("is '" + s.kind + "', expected batch, render or evaluate");
  }
  s.index = root.at("shard").integer();
  s.count = root.at("of").integer();
  if (s.count < 1 || s.index < 1 || s.index > s.count) root.at("shard").fail("is out of range");
  s.run = root.at("run").raw();
  if (!s.run.is_object()) root.at("run").fail("is not an object");
  s.run.erase("folder");
  const augment::JsonReader items = root.at(pipeline::shardItemsKey(s.kind));
  for (size_t i = 0; i < items.size(); ++i) s.items.push_back(items[i].string());
  for (const auto& [file, fingerprint] : root.at("scenes").raw().items()) {
    s.scenes[file] = fingerprint.is_string() ? fingerprint.get<std::string>() : "";
  }
  return s;
}

// The first key of `run` where two shards differ (their runs are known to differ).
std::string firstDifference(const nlohmann::json& a, const nlohmann::json& b) {
  for (const auto& [key, value] : a.items()) {
    if (!b.contains(key) || b.at(key) != value) return key;
  }
  for (const auto& [key, value] : b.items()) {
    if (!a.contains(key)) return key;
  }
  return "?";
}

int runMerge(const MergeCommand& c) {
  // Parse and validate every shard before writing anything.
  if (c.shards.empty()) throw core::InputError("merge needs at least one shard folder");
  std::vector<ShardOutput> shards;
  for (const std::string& dir : c.shards) shards.push_back(readShard(dir));
  const fs::path out = c.out;
  const ShardOutput& first = shards.front();
  std::map<int, const ShardOutput*> by_index;
  std::map<std::string, std::pair<std::string, const ShardOutput*>> scenes;  // file -> first seen
  std::set<std::string> items;
  for (const ShardOutput& s : shards) {
    if (fs::exists(out) && fs::equivalent(out, s.dir)) {
      throw core::InputError("--out " + out.string() + " is one of the shards");
    }
    if (s.kind != first.kind) {
      throw core::InputError(s.manifest_file.string() + ": is a shard of augscope " + s.kind +
                             ", but " + first.manifest_file.string() + " is of augscope " +
                             first.kind + " (shards of different kinds)");
    }
    if (s.count != first.count) {
      throw core::InputError(s.manifest_file.string() + ": shard " + std::to_string(s.index) + "/" +
                             std::to_string(s.count) + ", but " + first.manifest_file.string() +
                             " is one of " + std::to_string(first.count));
    }
    if (s.run != first.run) {
      const std::string key = firstDifference(first.run, s.run);
      throw core::InputError(s.manifest_file.string() + ": run." + key + " is " +
                             (s.run.contains(key) ? s.run.at(key).dump() : "missing") + ", but " +
                             first.manifest_file.string() + " has " +
                             (first.run.contains(key) ? first.run.at(key).dump() : "none") +
                             " (shards of different runs)");
    }
    for (const auto& [scene, fingerprint] : s.scenes) {
      const auto [seen, inserted] = scenes.emplace(scene, std::make_pair(fingerprint, &s));
      if (!inserted && seen->second.first != fingerprint) {
        throw core::InputError(
            s.manifest_file.string() + ": scene " + scene + " differs from the one " +
            seen->second.second->manifest_file.string() + " used (shards of different scenes)");
      }
    }
    if (!by_index.emplace(s.index, &s).second) {
      throw core::InputError(s.dir.string() + ": shard " + std::to_string(s.index) + "/" +
                             std::to_string(s.count) + " is given twice (also " +
                             by_index.at(s.index)->dir.string() + ")");
    }
    const char* what = s.kind == "evaluate" ? "run" : "example";
    for (const std::string& name : s.items) {
      if (!items.insert(name).second) {
        throw core::InputError(s.dir.string() + ": " + what + " '" + name +
                               "' is also in another shard");
      }
      const fs::path file = itemPath(s, name);
      if (!fs::is_regular_file(file)) {
        throw core::InputError(s.dir.string() + ": " + fs::relative(file, s.dir).string() +
                               " is missing");
      }
    }
  }
  std::string missing;
  for (int i = 1; i <= first.count; ++i) {
    if (!by_index.count(i)) missing += (missing.empty() ? "" : ", ") + std::to_string(i);
  }
  if (!missing.empty()) {
    throw core::InputError("merge: shard(s) " + missing + " of " + std::to_string(first.count) +
                           " are missing");
  }
  const size_t expected = first.run.contains("files") ? first.run.at("files").size() : 0;
  if (items.size() != expected) {
    const char* had = first.kind == "batch" ? " recordings" : " runs";
    throw core::InputError("merge: the shards hold " + std::to_string(items.size()) +
                           (first.kind == "evaluate" ? " runs" : " examples") +
                           ", but the list had " + std::to_string(expected) + had);
  }

  if (first.kind == "evaluate") {
    // One scene (evaluate checked each shard's runs; here across shards), unchanged since.
    if (scenes.size() != 1) {
      throw core::InputError("merge: the evaluate shards' runs are of " +
                             std::to_string(scenes.size()) +
                             " scenes; evaluate compares runs of one scene");
    }
    const auto& [scene_file, seen] = *scenes.begin();
    if (pipeline::fileFingerprint(scene_file) != seen.first) {
      throw core::InputError(scene_file, "changed since the shards were scored");
    }
    std::vector<fs::path> score_files;
    for (const auto& [index, s] : by_index)
      score_files.push_back(s->dir / pipeline::kScoresFileName);
    std::fputs(viz::mergeEvaluation(score_files, first.run, scene_file, out.string()).c_str(),
               stdout);
    std::printf("merge: %d evaluate shards, %zu runs -> %s\n", first.count, items.size(),
                out.string().c_str());
    return 0;
  }

  // Write: one example folder (batch) or figure (render) at a time, copied under a temporary name
  // and renamed into place.
  fs::create_directories(out);
  for (const auto& [index, s] : by_index) {
    for (const std::string& name : s->items) {
      if (s->kind == "render") {
        const fs::path tmp = out / ("." + name + ".png.merge-tmp");
        fs::copy_file(itemPath(*s, name), tmp, fs::copy_options::overwrite_existing);
        fs::rename(tmp, out / (name + ".png"));
        continue;
      }
      const fs::path tmp = out / ("." + name + ".merge-tmp");
      fs::remove_all(tmp);
      fs::copy(s->dir / name, tmp, fs::copy_options::recursive);
      fs::remove_all(out / name);
      fs::rename(tmp, out / name);
    }
  }
  std::printf("merge: %d %s shards, %zu examples -> %s\n", first.count, first.kind.c_str(),
              items.size(), out.string().c_str());
  return 0;
}

}  // namespace

Runner setupMerge(CLI::App& sub) {
  auto c = std::make_shared<MergeCommand>();
  sub.add_option("shards", c->shards,
                 "Output folders of augscope batch, render or evaluate --shard I/N (one kind)")
      ->required();
  sub.add_option("--out", c->out, "Merged batch folder, gallery folder or evaluation folder")
      ->required();
  return [c] { return runMerge(*c); };
}

}  // namespace cli
