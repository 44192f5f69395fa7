// Figures: the layouts of `augscope render` (and the frames of `augscope video`), composed from
// FrameScene renders and render/'s overlays. Glue: every number drawn comes from the run.
//   step        one step of one augmentation: all chosen contributions, costs, legend, SDF colour
//               bar, and an inset plot of the weighted cost per step (log) with the step marked;
//   objectives  one panel per chosen objective showing only its contribution, plus the total, and
//               a panel with the cost plot; same camera, one arrow scale and one SDF range for all;
//   progress    the same augmentation at several steps side by side (one arrow scale);
//   sheet       the original and many augmentations' final results, rejected ones marked;
//   compare     the same draws by several runs of one example (e.g. the paper and contact solvers
//               on one seed): one row per run, one column per augmentation index, wrapped into
//               bands; each row starts with the original and the run's acceptance count.
// The sheet and compare tiles show each augmentation's status, first reason and re-simulation
// error; contact marks and tube penetrations get one legend on the first tile.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "pipeline/run_data.h"
#include "render/camera.h"
#include "render/image_io.h"
#include "render/renderer.h"
#include "viz/frame_scene.h"

namespace viz {

enum class Layout { kStep, kObjectives, kProgress, kSheet, kCompare };
// Throws core::InputError for an unknown name.
Layout layoutFromName(const std::string& name);

struct FigureRequest {
  Layout layout = Layout::kStep;
  int augmentation = 0;
  std::vector<int> steps;  // resolved trace steps: step: one; progress: several; others: the first
                           // (objectives); sheet: unused (final results)
  std::optional<augment::RigidTransform> X;  // step layout: overrides the step's transform
  ViewOptions view;                          // view.groups: the objectives to show
  render::Camera camera;                     // one panel's camera (its size is the panel size)
  double scale = 1;                          // overlay scale (print resolution)
  int sheet_max = 0;  // sheet, compare: at most this many augmentations (0: all)
  std::vector<const pipeline::RunData*>
      compare;           // compare: the runs beside the main one (same example)
  std::string subtitle;  // appended to the title (video: frame info)
};

struct Figure {
  cv::Mat image;        // BGRA
  render::Frame frame;  // step layout: the render with depth and mask when asked for
};

// Renders a figure. parts: what the step layout's frame keeps besides colour (render::kDepth,
// render::kMask).
Figure renderFigure(const pipeline::RunData& data, FrameScene& scene, render::Renderer& renderer,
                    const FigureRequest& request, unsigned parts = render::kColor);

// "descent (outer 1, inner 4)", "target (outer 2)", "ik", "check".
std::string phaseText(const augment::TraceStep& step);

// The provenance recorded in every output (program version, scene, example, run, seed, ...).
render::Provenance figureProvenance(const pipeline::RunData& data, const FigureRequest& request,
                                    const std::string& camera_name);

}  // namespace viz
