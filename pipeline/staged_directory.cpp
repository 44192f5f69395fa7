#include "pipeline/staged_directory.h"

#include <sys/stat.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <system_error>

#include "core/input_error.h"

namespace pipeline {
namespace {

namespace fs = std::filesystem;

// A new empty folder `.NAME.<tag>-XXXXXX` beside `dir`.
fs::path uniqueSibling(const fs::path& dir, const char* tag) {
  std::string name = ".";
  name += dir.filename().string();
  name += ".";
  name += tag;
  name += "-XXXXXX";
  std::string tmpl = (dir.parent_path() / name).string();
  if (::mkdtemp(tmpl.data()) == nullptr) {
    throw core::InputError(dir.string() +
                           ": cannot create a temporary folder beside it: " + std::strerror(errno));
  }
  return tmpl;
}

}  // namespace

void StagedDirectory::checkReplaceable(const fs::path& final_dir, const std::string& marker) {
  std::error_code ec;
  const fs::file_status status = fs::status(final_dir, ec);
  if (!fs::exists(status)) return;
  if (!fs::is_directory(status)) {
    throw core::InputError(final_dir.string() + ": exists and is not a folder");
  }
  if (!fs::is_empty(final_dir, ec) && !fs::exists(final_dir / marker, ec)) {
    throw core::InputError(final_dir.string() + ": is a folder with files but no " + marker +
                           "; not replacing it");
  }
}

StagedDirectory::StagedDirectory(fs::path final_dir, std::string marker)
    : final_(fs::absolute(final_dir).lexically_normal()), marker_(std::move(marker)) {
  if (final_.filename().empty()) final_ = final_.parent_path();  // "out/" names "out"
  std::error_code ec;
  fs::create_directories(final_.parent_path(), ec);
  if (ec) {
    throw core::InputError(final_dir.string() +
                           ": cannot create the output folder: " + ec.message());
  }
  checkReplaceable(final_, marker_);
  stage_ = uniqueSibling(final_, "tmp");
  // mkdtemp makes the folder private (0700); the output gets the usual permissions.
  const mode_t mask = ::umask(0);
  ::umask(mask);
  fs::permissions(stage_, static_cast<fs::perms>(0777 & ~mask), ec);
}

StagedDirectory::~StagedDirectory() {
  if (committed_) return;
  std::error_code ec;
  fs::remove_all(stage_, ec);
}

void StagedDirectory::commit() {
  checkReplaceable(final_, marker_);  // again: the folder may have changed while we worked
  std::error_code ec;
  fs::path old;
  if (fs::exists(final_, ec)) {
    old = uniqueSibling(final_, "old");
    fs::remove(old, ec);
    fs::rename(final_, old, ec);
    if (ec) {
      throw core::InputError(final_.string() +
                             ": cannot move the earlier folder aside: " + ec.message());
    }
  }
  fs::rename(stage_, final_, ec);
  if (ec) {
    const std::string why = ec.message();
    if (!old.empty()) fs::rename(old, final_, ec);  // put the earlier folder back
    throw core::InputError(final_.string() +
                           ": cannot rename the finished folder into place: " + why);
  }
  committed_ = true;
  if (!old.empty()) fs::remove_all(old, ec);
}

}  // namespace pipeline
