// JsonReader: strict, path-aware access to a parsed JSON document. Every error names the file, the
// key path (e.g. `robot.grippers[1].link`) and what was expected, as one line:
//   engine_bay.json: workspace.min has 2 values, expected 3
// Objects are checked for unknown keys with `allowOnly`, so typos never pass silently.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <filesystem>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace augment {

// Parses a JSON file; throws core::InputError naming the file for missing/unreadable/malformed
// files.
nlohmann::json readJsonFile(const std::filesystem::path& path);

class JsonReader {
 public:
  JsonReader(const nlohmann::json& node, const std::filesystem::path& file, std::string path = "")
      : node_(&node), file_(&file), path_(std::move(path)) {}

  const nlohmann::json& raw() const { return *node_; }
  const std::string& path() const { return path_; }
  const std::filesystem::path& file() const { return *file_; }
  [[noreturn]] void fail(const std::string& problem) const;

  // Object access.
  bool has(const std::string& key) const;
  JsonReader at(const std::string& key) const;  // required key
  void allowOnly(std::initializer_list<const char*> keys) const;
  void allowOnly(const std::vector<std::string>& keys) const;
  // Array access.
  size_t size() const;  // requires an array
  JsonReader operator[](size_t i) const;

  // Leaf values (all numbers must be finite).
  double number() const;
  double positive() const;  // > 0
  int integer() const;
  bool boolean() const;
  std::string string() const;
  Eigen::Vector3d vec3() const;
  Eigen::Vector3f color() const;  // [r,g,b] in [0,1] or "#rrggbb"
  std::vector<double> numbers() const;
  Eigen::Isometry3d pose() const;  // {"xyz":[..], "rpy":[..]} (rpy: fixed-axis roll-pitch-yaw)

  // Optional keys: keep `value` when the key is absent.
  void read(const std::string& key, double& value) const;
  void read(const std::string& key, int& value) const;
  void read(const std::string& key, bool& value) const;
  void read(const std::string& key, std::string& value) const;
  void read(const std::string& key, Eigen::Vector3d& value) const;
  void read(const std::string& key, Eigen::Vector3f& color) const;

 private:
  const char* typeName() const;
  const nlohmann::json* node_;
  const std::filesystem::path* file_;
  std::string path_;
};

// Writes text to `path` through a temporary file in the same folder and a rename, so no reader ever
// sees a half-written file. Throws core::InputError naming the file on failure (e.g. a full disk).
void writeFileAtomically(const std::filesystem::path& path, const std::string& contents);

}  // namespace augment
