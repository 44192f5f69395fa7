#include "pipeline/batch_resume.h"

#include <cstdio>
#include <nlohmann/json.hpp>
#include <regex>
#include <string>

#include "augment/json_reader.h"
#include "core/input_error.h"

namespace pipeline {
namespace {

// The keys of augmentations.json that say how it was made (everything but results and timing).
constexpr const char* kSettingKeys[] = {"format", "version",  "source",       "example",   "scene",
                                        "seed",   "settings", "moved_points", "objectives"};

nlohmann::json settingsPart(const nlohmann::json& doc) {
  nlohmann::json part = nlohmann::json::object();
  for (const char* key : kSettingKeys) {
    if (doc.contains(key)) part[key] = doc[key];
  }
  return part;
}

}  // namespace

std::optional<FinishedExample> finishedExample(const augment::AugmentationRun& header, int count,
                                               const std::filesystem::path& dir) {
  const std::filesystem::path file = dir / "augmentations.json";
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) return std::nullopt;
  nlohmann::json doc;
  try {
    doc = augment::readJsonFile(file);
  } catch (const core::InputError& e) {
    // Cannot come from our writer (rename is atomic); recompute it rather than trust it.
    std::fprintf(stderr, "batch --resume: %s; recomputing\n", e.what());
    return std::nullopt;
  }
  // Round-trip what this run would write, so both sides have the parsed number types.
  const nlohmann::json expected =
      settingsPart(nlohmann::json::parse(augment::augmentationsToJson(header, dir).dump()));
  const nlohmann::json found = settingsPart(doc);
  if (found != expected) {
    const nlohmann::json patch = nlohmann::json::diff(found, expected);
    const nlohmann::json& first = patch.at(0);
    std::string key = first.at("path").get<std::string>();  // JSON pointer, e.g. /settings/count
    std::string was = "absent";
    try {
      was = found.at(nlohmann::json::json_pointer(key)).dump();
    } catch (const nlohmann::json::exception&) {
    }
    const std::string now = first.contains("value") ? first.at("value").dump() : "absent";
    throw core::InputError(
        file.string() + ": made with different settings (" + key + " is " + was + ", this run " +
        now + "); --resume continues only the same run: drop --resume or use another --out");
  }
  const auto& augmentations = doc.find("augmentations");
  if (augmentations == doc.end() || !augmentations->is_array() ||
      static_cast<int>(augmentations->size()) != count) {
    return std::nullopt;
  }
  FinishedExample finished;
  for (const nlohmann::json& a : *augmentations) {
    if (!a.is_object() || a.value("status", "") != "accepted") continue;
    ++finished.accepted;
    const nlohmann::json recording = a.value("recording", nlohmann::json());
    if (!recording.is_string() ||
        !std::filesystem::is_regular_file(dir / recording.get<std::string>(), ec)) {
      return std::nullopt;
    }
  }
  return finished;
}

int removeTemporaries(const std::filesystem::path& dir) {
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) return 0;
  // The temporary names of augment::writeFileAtomically and render::writeFileAtomic.
  static const std::regex temporary(R"(\..+\.tmp(-[A-Za-z0-9]{6}|[0-9]+\..+))");
  int removed = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (entry.is_regular_file(ec) && std::regex_match(name, temporary)) {
      removed += std::filesystem::remove(entry.path(), ec) ? 1 : 0;
    }
  }
  return removed;
}

}  // namespace pipeline
