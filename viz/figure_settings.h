// Which figure of a run `render` and Python's render() draw, as the user names it: the layout,
// the augmentation and the steps. figureRequest resolves them against a run (core::InputError for a
// name that is not there), with the view's camera and options.
#pragma once

#include <string>

#include "pipeline/run_data.h"
#include "viz/figures.h"
#include "viz/view_settings.h"

namespace viz {

struct FigureSettings {
  std::string layout = "step";              // layoutFromName
  std::string augmentation = "0";           // pipeline::augmentationNamed
  std::string step = "last";                // step layout: pipeline::resolveStep
  std::string steps = "first,middle,last";  // progress layout: a comma list of steps
  int max = 0;                              // sheet, compare: the first max augmentations (0: all)
};

// The layout, checked with max (core::InputError for max < 0).
Layout figureLayout(const FigureSettings& figure);

// The request for one run's figure. view: viewOptions(view_settings) for the layout.
FigureRequest figureRequest(const pipeline::RunData& data, const FigureSettings& figure,
                            const ViewSettings& view_settings, const ViewOptions& view);

}  // namespace viz
