#include "pipeline/shard.h"

#include <cstdio>
#include <fstream>
#include <regex>
#include <sstream>

#include "augment/json_reader.h"
#include "augment/seeds.h"
#include "core/input_error.h"

namespace pipeline {

Shard parseShard(const std::string& text) {
  Shard shard;
  if (text.empty()) return shard;
  static const std::regex kPattern(R"(([0-9]{1,9})/([0-9]{1,9}))");
  std::smatch m;
  if (!std::regex_match(text, m, kPattern)) {
    throw core::InputError("--shard is '" + text + "', expected I/N (e.g. 2/8)");
  }
  shard.index = std::stoi(m[1]);
  shard.count = std::stoi(m[2]);
  if (shard.count < 1 || shard.index < 1 || shard.index > shard.count) {
    throw core::InputError("--shard is '" + text + "', expected I/N with 1 ≤ I ≤ N");
  }
  shard.enabled = true;
  return shard;
}

std::vector<std::filesystem::path> shardFiles(
    const std::vector<std::filesystem::path>& sorted_files, const Shard& shard) {
  std::vector<std::filesystem::path> mine;
  for (size_t i = static_cast<size_t>(shard.index - 1); i < sorted_files.size();
       i += static_cast<size_t>(shard.count)) {
    mine.push_back(sorted_files[i]);
  }
  return mine;
}

std::string fileFingerprint(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw core::InputError(file, "cannot be read");
  std::stringstream bytes;
  bytes << in.rdbuf();
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx",
                static_cast<unsigned long long>(augment::fnv1a64(bytes.str())));
  return hex;
}

nlohmann::json shardManifest(const Shard& shard, const std::filesystem::path& folder,
                             const std::vector<std::filesystem::path>& all_files,
                             const AugmentOptions& options,
                             const std::vector<std::string>& example_names,
                             const std::vector<std::filesystem::path>& scene_files) {
  nlohmann::json files = nlohmann::json::array();
  for (const std::filesystem::path& f : all_files) files.push_back(f.filename().string());
  nlohmann::json run = {
      {"folder", folder.string()},
      {"files", files},
      {"seed", options.seed},
      {"method", options.method},
      {"count", options.count},
      {"attempts", options.attempts},
      {"trace", !options.no_trace},
      {"scene_override", options.scene},
      // The learned validity model changes every result: shards must agree on its bytes.
      {"valid_model", options.valid_model.empty()
                          ? nlohmann::json(nullptr)
                          : nlohmann::json{{"file", options.valid_model},
                                           {"fingerprint", fileFingerprint(options.valid_model)}}}};
  return shardManifest("batch", shard, std::move(run), example_names, scene_files);
}

nlohmann::json shardManifest(const std::string& kind, const Shard& shard, nlohmann::json run,
                             const std::vector<std::string>& items,
                             const std::vector<std::filesystem::path>& scene_files) {
  nlohmann::json scenes = nlohmann::json::object();
  for (const std::filesystem::path& s : scene_files) scenes[s.string()] = fileFingerprint(s);
  return {{"format", kShardFormat},     {"version", 1},      {"kind", kind},
          {"shard", shard.index},       {"of", shard.count}, {"run", std::move(run)},
          {shardItemsKey(kind), items}, {"scenes", scenes}};
}

const char* shardItemsKey(const std::string& kind) {
  return kind == "evaluate" ? "runs" : "examples";
}

void writeShardManifest(const std::filesystem::path& dir, const nlohmann::json& manifest) {
  std::filesystem::create_directories(dir);
  augment::writeFileAtomically(dir / kShardManifestName, manifest.dump(2) + "\n");
}

}  // namespace pipeline
