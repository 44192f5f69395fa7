// Fit figure: one state of `augscope fit-rope`, two panels side by side over the scene's
// environment. Left, the raw cloud as points; right, the rope points the filter kept (grey), the
// fitted rope as a tube (blue) with its occluded spans (no cloud point near, bridged by the fit)
// in orange, and the fitted points as dots. Both panels use one camera that frames the rope.
#pragma once

#include <filesystem>

#include "augment/recording_fit.h"
#include "augment/scene.h"

namespace viz {

// Renders offscreen (OSMesa) and writes the PNG through a temporary file and a rename.
void writeFitFigure(const augment::Scene& scene, const augment::Points& raw_cloud,
                    const augment::StateFit& fit, const std::filesystem::path& png);

}  // namespace viz
