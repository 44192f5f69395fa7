// The command-line options `render`, `video`, `inspect` and `view` share (viz/view_settings.h holds
// what they set and how it is validated).
#pragma once

#include "viz/view_settings.h"

namespace CLI {
class App;
}

namespace cli {

void addViewOptions(CLI::App& sub, viz::ViewSettings& o);

}  // namespace cli
