#include "viz/figure_settings.h"

#include <sstream>

#include "core/input_error.h"

namespace viz {

Layout figureLayout(const FigureSettings& figure) {
  const Layout layout = layoutFromName(figure.layout);
  if (figure.max < 0) throw core::InputError("--max must be ≥ 0");
  return layout;
}

FigureRequest figureRequest(const pipeline::RunData& data, const FigureSettings& figure,
                            const ViewSettings& view_settings, const ViewOptions& view) {
  const Layout layout = figureLayout(figure);
  FigureRequest request;
  request.layout = layout;
  request.view = view;
  request.scale = view_settings.scale;
  request.sheet_max = figure.max;
  request.camera =
      viewCamera(view_settings, data.resources->scene, layout == Layout::kStep ? 1 : 2);
  if (layout == Layout::kSheet || layout == Layout::kCompare) return request;
  const augment::AugmentationResult& r = pipeline::augmentationNamed(data, figure.augmentation);
  request.augmentation = r.index;
  if (layout == Layout::kProgress) {
    std::stringstream in(figure.steps);
    std::string s;
    while (std::getline(in, s, ',')) request.steps.push_back(pipeline::resolveStep(r, s));
    if (request.steps.empty()) throw core::InputError("--steps is empty");
  } else {
    request.steps = {pipeline::resolveStep(r, figure.step)};
  }
  return request;
}

}  // namespace viz
