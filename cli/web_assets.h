// The web viewer's own files (web/index.html, app.js, style.css), compiled into the program by
// cli/CMakeLists.txt, so `export-web` works wherever the binary is, without the source tree.
#pragma once

#include <string_view>

namespace cli {

struct WebAsset {
  const char* name;
  std::string_view text;
};
extern const WebAsset kWebAssets[];
extern const int kWebAssetCount;

}  // namespace cli
