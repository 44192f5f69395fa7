#include "augment/raw_recording.h"

#include "augment/json_reader.h"
#include "augment/pcd_reader.h"
#include "core/input_error.h"

namespace augment {

RawRecording loadRawRecording(const std::filesystem::path& path, int expected_points) {
  nlohmann::json doc = readJsonFile(path);
  RawRecording raw;
  raw.file = path;
  {
    const JsonReader root(doc, path);
    const JsonReader states = root.at("states");
    for (size_t s = 0; s < states.size(); ++s) {
      const JsonReader rope = states[s].at("rope");
      if (!rope.raw().is_object())
        rope.fail(std::string("is ") + rope.raw().type_name() +
                  ", expected {\"cloud\": \"FILE.pcd\"} (a raw recording)");
      rope.allowOnly({"cloud"});
      const std::string name = rope.at("cloud").string();
      const std::filesystem::path rel(name);
      const std::filesystem::path pcd = rel.is_absolute() ? rel : path.parent_path() / rel;
      try {
        raw.clouds.push_back(readPcdPoints(pcd, -1));
      } catch (const core::InputError& e) {
        rope.at("cloud").fail(std::string("(") + name + "): " + e.what());
      }
      raw.cloud_names.push_back(name);
    }
  }
  // The rest is a standard recording: check it as one, with placeholder ropes.
  const nlohmann::json zeros = nlohmann::json::array({0.0, 0.0, 0.0});
  for (nlohmann::json& state : doc["states"]) state["rope"] = nlohmann::json::array();
  for (nlohmann::json& state : doc["states"])
    for (int i = 0; i < expected_points; ++i) state["rope"].push_back(zeros);
  raw.example = exampleFromJson(doc, path, expected_points);
  return raw;
}

}  // namespace augment
