// The scene's environment as layers: one mesh layer per environment mesh, in scene order, with its
// name and colour. Callers set what their figure needs (alpha, ids, caching).
#pragma once

#include <memory>
#include <vector>

#include "augment/scene.h"
#include "render/layers.h"

namespace viz {

std::vector<std::unique_ptr<render::MeshLayer>> environmentLayers(const augment::Scene& scene);

}  // namespace viz
