#include "viz/robot_visual_mesh.h"

namespace viz {

augment::TriangleMesh robotVisualMesh(const augment::VisualGeometry& visual,
                                      augment::MeshReads& reads) {
  augment::TriangleMesh mesh;
  if (visual.kind != augment::VisualGeometry::Kind::kMesh) return mesh;
  mesh = reads.read(visual.mesh);
  for (Eigen::Vector3d& p : mesh.vertices) p = p.cwiseProduct(visual.size);
  return mesh;
}

}  // namespace viz
