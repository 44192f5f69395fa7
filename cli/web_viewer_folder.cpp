#include "cli/web_viewer_folder.h"

#include <cstdlib>
#include <fstream>
#include <string_view>

#include "cli/web_assets.h"
#include "core/input_error.h"
#include "pipeline/staged_directory.h"
#include "viz/web_export.h"

namespace cli {
namespace {

namespace fs = std::filesystem;

fs::path threeDir() {
  if (const char* env = std::getenv("AUGSCOPE_THREE_DIR")) return env;
  return "/usr/share/javascript/three";
}
// The three.js files the page loads (classic scripts: a file:// page cannot load ES modules),
// as (source under threeDir(), name in the folder).
constexpr std::pair<const char*, const char*> kThreeFiles[] = {
    {"three.min.js", "three.min.js"},
    {"examples/js/controls/OrbitControls.js", "OrbitControls.js"},
};

void writeText(const fs::path& file, std::string_view text) {
  std::ofstream out(file, std::ios::binary);
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
  if (!out.good()) throw core::InputError(file.string() + ": cannot write");
}

}  // namespace

void checkWebViewerFolder(const fs::path& dir) {
  for (const auto& [source, name] : kThreeFiles) {
    if (!fs::is_regular_file(threeDir() / source)) {
      throw core::InputError((threeDir() / source).string() +
                             ": not found (three.js from Debian's libjs-three, which "
                             "scripts/install_deps.sh installs; or set AUGSCOPE_THREE_DIR)");
    }
  }
  pipeline::StagedDirectory::checkReplaceable(dir, "data.js");
}

WebViewerWritten writeWebViewerFolder(const std::vector<const pipeline::RunData*>& runs,
                                      bool side_by_side, const fs::path& dir) {
  viz::WebData web = viz::webData(runs);
  web.header["side_by_side"] = side_by_side;
  const std::string data = viz::webDataScript(web);
  const std::string deferred = viz::webDeferredScript(web);

  // Everything into the stage, then one rename.
  pipeline::StagedDirectory stage(dir, "data.js");
  for (int i = 0; i < kWebAssetCount; ++i)
    writeText(stage.path() / kWebAssets[i].name, kWebAssets[i].text);
  for (const auto& [source, name] : kThreeFiles) {
    std::error_code ec;
    fs::copy_file(threeDir() / source, stage.path() / name, ec);  // follows Debian's symlinks
    if (ec)
      throw core::InputError((threeDir() / source).string() + ": cannot copy: " + ec.message());
  }
  writeText(stage.path() / "data.js", data);
  writeText(stage.path() / "contacts.js", deferred);
  stage.commit();
  WebViewerWritten written{stage.finalPath(), 0, data.size(), deferred.size()};
  for (const auto& e : fs::directory_iterator(written.dir)) written.bytes += e.file_size();
  return written;
}

}  // namespace cli
