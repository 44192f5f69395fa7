#include "viz/robot_visual_mesh.h"

namespace viz {

augment::TriangleMesh robotVisualMesh(const augment::VisualGeometry& visual,
                                      augment::MeshReads& reads) {
  if (visual.kind != augment::VisualGeometry::Kind::kMesh) return {};
  return reads.scaled(visual.mesh, visual.size);
}

}  // namespace viz
