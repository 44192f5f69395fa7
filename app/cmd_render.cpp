// `augscope render RUN [--layout step|objectives|progress|sheet] [--aug N] [--step S]
//  [--steps A,B,C] [--max N] [view options] --out FILE.png [--depth FILE.tiff|FILE.png]
//  [--mask FILE.png] [--camera-json FILE.json]`: draws a figure of an augmentation run
// (figures.h) offscreen and writes it as a PNG with its provenance in text chunks; for the step
// layout also the metric depth, the object-id mask and the camera, so renders can serve as ground
// truth. Everything is validated before anything is drawn; every file goes through a temporary
// name and a rename.
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <memory>
#include <sstream>

#include "augment/input_error.h"
#include "commands.h"
#include "figures.h"
#include "render/gl_context.h"
#include "render/image_io.h"
#include "render/renderer.h"
#include "view_cli.h"

namespace app {
namespace {

struct RenderCommand {
  ViewCli view;
  std::string layout = "step";
  std::string augmentation = "0";
  std::string step = "last";
  std::string steps = "first,middle,last";
  int max = 0;
  std::string out, depth, mask, camera_json;
};

bool hasExtension(const std::string& path, const std::string& ext) {
  return std::filesystem::path(path).extension() == ext;
}

std::vector<int> resolveSteps(const augment::AugmentationResult& r, const std::string& list) {
  std::vector<int> steps;
  std::stringstream in(list);
  std::string s;
  while (std::getline(in, s, ',')) steps.push_back(resolveStep(r, s));
  if (steps.empty()) throw augment::InputError("--steps is empty");
  return steps;
}

int runRender(const RenderCommand& c) {
  // Parse and validate.
  const Layout layout = layoutFromName(c.layout);
  if (!hasExtension(c.out, ".png")) throw augment::InputError(c.out, "--out must be a .png file");
  if (layout != Layout::kStep && (!c.depth.empty() || !c.mask.empty())) {
    throw augment::InputError("--depth and --mask need --layout step (one view)");
  }
  if (!c.depth.empty() && !hasExtension(c.depth, ".tiff") && !hasExtension(c.depth, ".tif") &&
      !hasExtension(c.depth, ".png")) {
    throw augment::InputError(c.depth, "--depth must be a .tiff (float metres) or .png (mm)");
  }
  if (!c.mask.empty() && !hasExtension(c.mask, ".png")) {
    throw augment::InputError(c.mask, "--mask must be a .png file");
  }
  if (c.max < 0) throw augment::InputError("--max must be ≥ 0");
  const ViewOptions view = viewOptions(c.view, layout == Layout::kObjectives ? "auto" : "off");
  const RunData data = loadRunData(c.view.source);
  const augment::Scene& scene = data.resources->scene;
  FigureRequest request;
  request.layout = layout;
  request.view = view;
  request.scale = c.view.scale;
  request.sheet_max = c.max;
  request.camera = viewCamera(c.view, scene, layout == Layout::kStep ? 1 : 2);
  if (layout != Layout::kSheet) {
    const augment::AugmentationResult& r = augmentationNamed(data, c.augmentation);
    request.augmentation = r.index;
    request.steps = layout == Layout::kProgress ? resolveSteps(r, c.steps)
                                                : std::vector<int>{resolveStep(r, c.step)};
  }

  // Compute.
  const auto start = std::chrono::steady_clock::now();
  std::unique_ptr<render::GlContext> context = render::createOsmesaContext();
  render::RenderSettings settings;
  settings.background = scene.colors.background;
  settings.samples = c.view.samples;
  settings.transparent_background = c.view.transparent;
  render::Renderer renderer(*context, settings);
  FrameScene frame_scene(data);
  unsigned parts = render::kColor;
  if (!c.depth.empty()) parts |= render::kDepth;
  if (!c.mask.empty()) parts |= render::kMask;
  const Figure figure = renderFigure(data, frame_scene, renderer, request, parts);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  // Write.
  const render::Provenance provenance = figureProvenance(data, request, cameraName(c.view, scene));
  render::writePng(c.out, figure.image, provenance);
  if (!c.depth.empty()) {
    if (hasExtension(c.depth, ".png")) {
      render::writeDepthPngMillimetres(c.depth, figure.frame.depth, provenance);
    } else {
      render::writeDepthTiff(c.depth, figure.frame.depth);
      render::writeProvenanceSidecar(c.depth, provenance);
    }
  }
  if (!c.mask.empty()) render::writeMaskPng(c.mask, figure.frame.mask, provenance);
  if (!c.camera_json.empty()) render::writeCameraJson(c.camera_json, request.camera, provenance);
  std::printf("wrote %s (%dx%d, layout %s, %.0f ms)\n", c.out.c_str(), figure.image.cols,
              figure.image.rows, c.layout.c_str(), seconds * 1e3);
  return 0;
}

}  // namespace

Runner setupRender(CLI::App& sub) {
  auto c = std::make_shared<RenderCommand>();
  addViewOptions(sub, c->view);
  sub.add_option("--layout", c->layout, "step, objectives, progress or sheet (default step)");
  sub.add_option("--aug", c->augmentation,
                 "Augmentation: an index, or accepted / rejected (the first such; default 0)");
  sub.add_option(
      "--step", c->step,
      "Trace step: a number (negative from the end), first, middle, last or peak (highest "
      "weighted cost; default last)");
  sub.add_option("--steps", c->steps,
                 "progress: the steps, comma list (default first,middle,last)");
  sub.add_option("--max", c->max, "sheet: at most this many augmentations (default all)");
  sub.add_option("--out", c->out, "Output PNG")->required();
  sub.add_option("--depth", c->depth,
                 "step: also write metric depth (.tiff float metres or .png millimetres)");
  sub.add_option("--mask", c->mask, "step: also write object ids as a 16-bit PNG");
  sub.add_option("--camera-json", c->camera_json, "Also write the camera (intrinsics, extrinsics)");
  return [c] { return runRender(*c); };
}

}  // namespace app
