// StagedDirectory: a folder written under a temporary name beside its final place and renamed
// into place when complete, so a reader never sees a half-written output folder (the folder
// counterpart of augment::writeFileAtomically). The stage is `.NAME.tmp-XXXXXX` in the final
// folder's parent; it is removed when the object dies uncommitted (an error, or a scene that
// failed). commit() replaces an earlier folder at the final place only if it is empty or holds
// `marker` (e.g. scene.json: an earlier output of the same command), never unrelated files.
#pragma once

#include <filesystem>
#include <string>

namespace pipeline {

class StagedDirectory {
 public:
  // Checks that `final_dir` may be written (core::InputError otherwise), creates its parent and the
  // stage.
  StagedDirectory(std::filesystem::path final_dir, std::string marker);
  ~StagedDirectory();
  StagedDirectory(const StagedDirectory&) = delete;
  StagedDirectory& operator=(const StagedDirectory&) = delete;

  const std::filesystem::path& path() const { return stage_; }
  const std::filesystem::path& finalPath() const { return final_; }
  // Renames the stage into place (an earlier folder there is moved aside, then removed).
  void commit();

  // Throws core::InputError when `final_dir` is a file or a non-empty folder without `marker`.
  static void checkReplaceable(const std::filesystem::path& final_dir, const std::string& marker);

 private:
  std::filesystem::path final_, stage_;
  std::string marker_;
  bool committed_ = false;
};

}  // namespace pipeline
