// `augscope render RUN [--layout step|objectives|progress|sheet|compare] [--aug N] [--step S]
//  [--steps A,B,C] [--max N] [--with RUN2 ...] [view options] --out FILE.png
//  [--depth FILE.tiff|FILE.png] [--mask FILE.png] [--camera-json FILE.json]`: draws a figure of an
// augmentation run
// (figures.h) offscreen and writes it as a PNG with its provenance in text chunks; for the step
// layout also the metric depth, the object-id mask and the camera, so renders can serve as ground
// truth. Everything is validated before anything is drawn; every file goes through a temporary
// name and a rename.
//
// `augscope render BATCH_DIR --out GALLERY_DIR [--shard I/N] [the same options]` (any --out that
// is not a .png, nor another image type) draws a gallery: each run's figure, the very bytes the
// one-run command gives for it, as GALLERY_DIR/<example>.png, with one GL context and renderer for
// all and each scene loaded once. --shard I/N draws every N-th run of the sorted list starting at
// the I-th and adds GALLERY_DIR/shard.json (kind "render", shard.h); `augscope merge` of
// shards 1..N gives the unsharded gallery (which has no shard.json). --depth, --mask and
// --camera-json are for one run only.
//
// `--layout compare --with RUN2 [--with RUN3 ...]` puts runs of the same example made with the same
// seed side by side (e.g. `augscope augment EX --solver paper` and `--solver contact`): their
// augmentation i is the same draw, so each column compares the methods on one target.
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <map>
#include <memory>
#include <optional>
#include <set>

#include "cli/commands.h"
#include "cli/view_cli.h"
#include "core/input_error.h"
#include "pipeline/progress.h"
#include "pipeline/shard.h"
#include "render/image_io.h"
#include "render/renderer.h"
#include "viz/figure_settings.h"
#include "viz/figures.h"
#include "viz/offscreen_session.h"

namespace cli {
namespace {

struct RenderCommand {
  viz::ViewSettings view;
  viz::FigureSettings figure;
  std::string out, depth, mask, camera_json;
  std::string shard;              // "I/N": gallery shard (empty: all runs)
  std::vector<std::string> with;  // compare: the other runs
};

namespace fs = std::filesystem;

bool hasExtension(const std::string& path, const std::string& ext) {
  return std::filesystem::path(path).extension() == ext;
}

// One run's figure, validated: the run, what to draw and the camera's name.
struct RunFigure {
  std::unique_ptr<pipeline::RunData> data;
  viz::FigureRequest request;
  std::string camera_name;
};

RunFigure prepareFigure(const RenderCommand& c, const viz::ViewOptions& view,
                        const pipeline::RunSource& source, pipeline::SceneCache& scenes) {
  RunFigure f;
  f.data = std::make_unique<pipeline::RunData>(pipeline::loadRunData(source, scenes));
  f.request = viz::figureRequest(*f.data, c.figure, c.view, view);
  f.camera_name = viz::cameraName(c.view, f.data->resources->scene);
  return f;
}

// Runs side by side must show the same draws: one example, one scene, one run seed.
void checkComparable(const pipeline::RunData& a, const pipeline::RunData& b) {
  const auto fail = [&](const std::string& what) {
    throw core::InputError(b.file, what +
                                       " (--with needs a run of the same example, scene and "
                                       "seed as " +
                                       a.file.string() + ")");
  };
  if (b.run.example_name != a.run.example_name) {
    fail("is of example '" + b.run.example_name + "', not '" + a.run.example_name + "'");
  }
  if (b.resources != a.resources) fail("is on another scene");
  if (b.run.settings.augment.seed != a.run.settings.augment.seed) {
    fail("has seed " + std::to_string(b.run.settings.augment.seed) + ", not " +
         std::to_string(a.run.settings.augment.seed));
  }
}

// drawing_seconds (if given): the time of the drawing alone, after the scene's meshes were built.
viz::Figure drawFigure(const RunFigure& f, viz::OffscreenSession& session, unsigned parts,
                       double* drawing_seconds = nullptr) {
  session.useScene(f.data->resources->scene);
  viz::FrameScene frame_scene(*f.data);
  const auto start = std::chrono::steady_clock::now();
  viz::Figure figure =
      viz::renderFigure(*f.data, frame_scene, session.renderer(), f.request, parts);
  if (drawing_seconds) *drawing_seconds = pipeline::secondsSince(start);
  return figure;
}

// The options that change a gallery's pixels (a shard manifest's "run"; merge requires them equal).
nlohmann::json gallerySettings(const RenderCommand& c, const std::vector<fs::path>& runs) {
  nlohmann::json files = nlohmann::json::array();
  for (const fs::path& f : runs) files.push_back(f.filename().string());
  const viz::ViewSettings& v = c.view;
  return {{"folder", v.source.run},
          {"files", files},
          {"scene_override", v.source.scene},
          {"example_override", v.source.example},
          {"layout", c.figure.layout},
          {"aug", c.figure.augmentation},
          {"step", c.figure.step},
          {"steps", c.figure.steps},
          {"max", c.figure.max},
          {"view", viewSettingsJson(v)}};
}

int renderGallery(const RenderCommand& c, const viz::ViewOptions& view,
                  const pipeline::Shard& shard) {
  // Validate: every run of the shard loaded and its figure resolved before anything is drawn.
  if (!c.depth.empty() || !c.mask.empty() || !c.camera_json.empty()) {
    throw core::InputError(
        "--depth, --mask and --camera-json are for one run (--out FILE.png), not a gallery");
  }
  const fs::path dir = c.out;
  if (fs::exists(dir) && !fs::is_directory(dir)) {
    throw core::InputError(dir, "--out of a gallery must be a folder");
  }
  const std::vector<fs::path> all = pipeline::runFilesIn(c.view.source.run);
  std::vector<RunFigure> figures;
  std::map<std::string, fs::path> names;  // example name -> its run: one PNG per name
  pipeline::SceneCache scenes;
  for (const fs::path& file : pipeline::shardFiles(all, shard)) {
    pipeline::RunSource source = c.view.source;
    source.run = file.string();
    try {
      figures.push_back(prepareFigure(c, view, source, scenes));
    } catch (const core::InputError& e) {
      throw core::InputError(file.string() + ": " + e.what());  // which run of the gallery
    }
    const std::string& name = figures.back().data->run.example_name;
    const auto [seen, inserted] = names.emplace(name, file);
    if (!inserted) {
      throw core::InputError(file.string() + ": example '" + name + "' is also the run " +
                             seen->second.string() + " (a gallery has one figure per example)");
    }
  }

  // Draw and write, one run at a time.
  const auto start = std::chrono::steady_clock::now();
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw core::InputError(dir, "cannot create the gallery folder: " + ec.message());
  std::optional<viz::OffscreenSession> session;
  if (!figures.empty()) session.emplace(figures.front().data->resources->scene, c.view);
  std::vector<std::string> written;
  std::set<fs::path> scene_files;
  for (const RunFigure& f : figures) {
    const auto run_start = std::chrono::steady_clock::now();
    const viz::Figure figure = drawFigure(f, *session, render::kColor);
    const fs::path png = dir / (f.data->run.example_name + ".png");
    render::writePng(png, figure.image, viz::figureProvenance(*f.data, f.request, f.camera_name));
    written.push_back(f.data->run.example_name);
    scene_files.insert(fs::absolute(f.data->resources->scene.file).lexically_normal());
    std::printf("wrote %s (%dx%d, layout %s, %.0f ms)\n", png.string().c_str(), figure.image.cols,
                figure.image.rows, c.figure.layout.c_str(),
                pipeline::secondsSince(run_start) * 1e3);
  }
  if (shard.enabled) {  // last: a complete shard.json means a complete shard
    pipeline::writeShardManifest(
        dir, pipeline::shardManifest("render", shard, gallerySettings(c, all), written,
                                     {scene_files.begin(), scene_files.end()}));
  }
  std::printf("render: %zu figures of %zu runs%s -> %s (%zu scene(s) loaded, %.1f s)\n",
              figures.size(), all.size(), shard.enabled ? (" (shard " + c.shard + ")").c_str() : "",
              dir.string().c_str(), scenes.size(), pipeline::secondsSince(start));
  return 0;
}

int runRender(const RenderCommand& c) {
  // Parse and validate.
  const viz::Layout layout = viz::figureLayout(c.figure);
  const pipeline::Shard shard = pipeline::parseShard(c.shard);
  const viz::ViewOptions view =
      viz::viewOptions(c.view, layout == viz::Layout::kObjectives ? "auto" : "off");
  for (const char* image : {".jpg", ".jpeg", ".tif", ".tiff", ".bmp", ".webp", ".exr"}) {
    if (hasExtension(c.out, image)) {  // surely meant as an image, not a gallery folder
      throw core::InputError(c.out, "--out must be a .png file or a gallery folder");
    }
  }
  if (!hasExtension(c.out, ".png")) {
    if (layout == viz::Layout::kCompare || !c.with.empty()) {
      throw core::InputError(c.out, "--layout compare draws one figure: --out must be a .png");
    }
    return renderGallery(c, view, shard);
  }
  if (shard.enabled) {
    throw core::InputError(c.out, "--shard draws a gallery: --out must be a folder, not a .png");
  }
  pipeline::RunSource source = c.view.source;
  if (!fs::is_regular_file(source.run) &&
      !fs::exists(fs::path(source.run) / "augmentations.json")) {
    const std::vector<fs::path> runs = pipeline::runFilesIn(source.run);  // a batch folder
    if (runs.size() > 1) {
      throw core::InputError(source.run + " holds " + std::to_string(runs.size()) +
                             " runs; --out FILE.png draws one (give a folder for a gallery)");
    }
    source.run = runs.front().string();
  }
  if (layout != viz::Layout::kStep && (!c.depth.empty() || !c.mask.empty())) {
    throw core::InputError("--depth and --mask need --layout step (one view)");
  }
  if (!c.depth.empty() && !hasExtension(c.depth, ".tiff") && !hasExtension(c.depth, ".tif") &&
      !hasExtension(c.depth, ".png")) {
    throw core::InputError(c.depth, "--depth must be a .tiff (float metres) or .png (mm)");
  }
  if (!c.mask.empty() && !hasExtension(c.mask, ".png")) {
    throw core::InputError(c.mask, "--mask must be a .png file");
  }
  if ((layout == viz::Layout::kCompare) != !c.with.empty()) {
    throw core::InputError(layout == viz::Layout::kCompare
                               ? "--layout compare needs the runs to compare: --with RUN"
                               : "--with is for --layout compare");
  }
  pipeline::SceneCache scenes;
  RunFigure f = prepareFigure(c, view, source, scenes);
  std::vector<std::unique_ptr<pipeline::RunData>> others;
  for (const std::string& with : c.with) {
    pipeline::RunSource other = c.view.source;
    other.run = with;
    others.push_back(std::make_unique<pipeline::RunData>(pipeline::loadRunData(other, scenes)));
    checkComparable(*f.data, *others.back());
    f.request.compare.push_back(others.back().get());
  }

  // Compute.
  const auto start = std::chrono::steady_clock::now();
  viz::OffscreenSession session(f.data->resources->scene, c.view);
  unsigned parts = render::kColor;
  if (!c.depth.empty()) parts |= render::kDepth;
  if (!c.mask.empty()) parts |= render::kMask;
  double drawing = 0;
  const viz::Figure figure = drawFigure(f, session, parts, &drawing);
  const double seconds = pipeline::secondsSince(start);

  // Write.
  const render::Provenance provenance = viz::figureProvenance(*f.data, f.request, f.camera_name);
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
  if (!c.camera_json.empty()) render::writeCameraJson(c.camera_json, f.request.camera, provenance);
  std::printf("wrote %s (%dx%d, layout %s, %.0f ms, of which drawing %.0f ms)\n", c.out.c_str(),
              figure.image.cols, figure.image.rows, c.figure.layout.c_str(), seconds * 1e3,
              drawing * 1e3);
  return 0;
}

}  // namespace

Runner setupRender(CLI::App& sub) {
  auto c = std::make_shared<RenderCommand>();
  addViewOptions(sub, c->view);
  sub.add_option("--layout", c->figure.layout,
                 "step, objectives, progress, sheet or compare (default step)");
  sub.add_option("--aug", c->figure.augmentation,
                 "Augmentation: an index, or accepted / rejected (the first such; default 0)");
  sub.add_option(
      "--step", c->figure.step,
      "Trace step: a number (negative from the end), first, middle, last or peak (highest "
      "weighted cost; default last)");
  sub.add_option("--steps", c->figure.steps,
                 "progress: the steps, comma list (default first,middle,last)");
  sub.add_option("--max", c->figure.max,
                 "sheet, compare: at most this many augmentations (default all)");
  sub.add_option("--with", c->with,
                 "compare: another run of the same example and seed (repeat for more rows)");
  sub.add_option("--out", c->out,
                 "Output PNG, or a gallery folder (one <example>.png per run of a batch folder)")
      ->required();
  sub.add_option("--shard", c->shard,
                 "Gallery: I/N draws every N-th run starting at the I-th and writes shard.json "
                 "(combine with augscope merge)");
  sub.add_option("--depth", c->depth,
                 "step: also write metric depth (.tiff float metres or .png millimetres)");
  sub.add_option("--mask", c->mask, "step: also write object ids as a 16-bit PNG");
  sub.add_option("--camera-json", c->camera_json, "Also write the camera (intrinsics, extrinsics)");
  return [c] { return runRender(*c); };
}

}  // namespace cli
