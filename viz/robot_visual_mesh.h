// The mesh a robot visual draws, in its link frame: the visual's mesh with its scale applied to
// the vertices, or an empty mesh for a primitive (the bundled robot has none; an empty mesh keeps
// the indices of RobotModel::visuals() and of what is drawn aligned). Files come through `reads`,
// so that the two arms' shared meshes are read once.
#pragma once

#include "augment/mesh.h"
#include "augment/robot.h"

namespace viz {

augment::TriangleMesh robotVisualMesh(const augment::VisualGeometry& visual,
                                      augment::MeshReads& reads);

}  // namespace viz
