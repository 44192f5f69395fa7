// The command-line options `augscope augment` and `augscope batch` share
// (pipeline/augment_pipeline.h holds what they set and how it is validated).
#pragma once

#include "pipeline/augment_pipeline.h"

namespace CLI {
class App;
}

namespace cli {

void addAugmentOptions(CLI::App& sub, pipeline::AugmentOptions& o);

}  // namespace cli
