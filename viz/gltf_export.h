// glTF 2.0 export (binary .glb, written by viz/glb_builder.h) of what the figures show, for
// publication renders in Blender and other glTF readers.
//
// - Environment: the scene's meshes as loaded (world frame, shared vertices, no normals, so
//   readers shade them flat), one node and one material per mesh in its scene colour.
// - Everything else FrameScene draws for a step (frame_scene.h), except the environment layers
//   and the SDF slice (a texture; not exported): robot links (link meshes under their link
//   pose), the rope tube, grippers, the translucent ghosts, arrows, contact marks, the workspace
//   box (line primitives). Each layer is a node named after the layer, with one mesh. Its
//   triangles are split by colour into one primitive and one material each: base colour and the
//   layer's alpha (alpha < 1 blends), metallic 0, roughness 0.8. Triangles whose vertices differ in
//   colour keep them as COLOR_0 on a white material. Within a primitive, vertices whose written
//   attributes have the same bits are one vertex.
// - Axes: augscope's world is z-up and glTF's is y-up, so the root node maps (x, y, z) to
//   (x, z, −y); readers that convert back (Blender) see augscope's world coordinates. Metres.
// - Several steps: a layer gets one node per span of steps over which it does not change
//   (geometry, pose, alpha). The node is shown during its span by a scale animation (1 inside,
//   0 outside): glTF has no visibility. The samplers are LINEAR, each switch a 1 ms ramp, not STEP:
//   some readers (assimp 5.2's importer) read every sampler's keys as linear. Steps are
//   seconds_per_step apart; arrows share one scale over all the steps.
#pragma once

#include <filesystem>
#include <vector>

#include "pipeline/run_data.h"
#include "viz/frame_scene.h"

namespace viz {

struct GltfSummary {
  int nodes = 0, meshes = 0, materials = 0, triangles = 0, animated_nodes = 0;
};

// Writes `out` through a temporary file and rename; throws core::InputError when it cannot be
// written.
GltfSummary exportGltf(const pipeline::RunData& data, const augment::AugmentationResult& aug,
                       const std::vector<int>& steps, const ViewOptions& view,
                       double seconds_per_step, const std::filesystem::path& out);

}  // namespace viz
