// The web viewer's folder (what `export-web` writes and `inspect --report` links to): index.html,
// boot.js, app.js and style.css (web/, compiled in), three.min.js and OrbitControls.js copied from
// Debian's libjs-three ($AUGSCOPE_THREE_DIR overrides where), data.js with the runs' data and
// contacts.js with the steps' contact marks, which the page loads after its first frame
// (viz/web_export.h). Written under a temporary name and renamed into place when complete; an
// earlier viewer folder at `dir` (one with data.js) is replaced, anything else is refused.
#pragma once

#include <cstdint>
#include <filesystem>
#include <vector>

#include "pipeline/run_data.h"

namespace cli {

// Throws core::InputError, before anything is written, when three.js is missing or `dir` is
// something else than an earlier viewer folder.
void checkWebViewerFolder(const std::filesystem::path& dir);

struct WebViewerWritten {
  std::filesystem::path dir;
  std::uintmax_t bytes = 0, data_bytes = 0, deferred_bytes = 0;  // folder, data.js, contacts.js
};

// side_by_side: the page opens the two runs in two synchronized panes.
WebViewerWritten writeWebViewerFolder(const std::vector<const pipeline::RunData*>& runs,
                                      bool side_by_side, const std::filesystem::path& dir);

}  // namespace cli
