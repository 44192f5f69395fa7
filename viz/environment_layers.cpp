#include "viz/environment_layers.h"

namespace viz {

std::vector<std::unique_ptr<render::MeshLayer>> environmentLayers(const augment::Scene& scene) {
  std::vector<std::unique_ptr<render::MeshLayer>> layers;
  for (const augment::EnvironmentMesh& m : scene.environment) {
    layers.push_back(
        std::make_unique<render::MeshLayer>(m.name, m.mesh.vertices, m.mesh.triangles, m.color));
  }
  return layers;
}

}  // namespace viz
