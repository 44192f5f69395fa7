#include "viz/figures.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>

#include "augscope_version.h"
#include "core/input_error.h"
#include "render/overlay.h"
#include "viz/arrow_scale_legend.h"
#include "viz/group_legend.h"

namespace viz {
namespace {

using augment::AugmentationResult;
using augment::TraceStep;

// Overlay sizes follow the panel: 720 rows is scale 1 (text stays readable on small panels).
render::OverlayStyle panelStyle(int panel_height) {
  render::OverlayStyle s;
  s.scale = std::max(0.6, panel_height / 720.0);
  return s;
}

cv::Mat blankCanvas(cv::Size size, const pipeline::RunData& data, bool transparent) {
  const Eigen::Vector3f& bg = data.resources->scene.colors.background;
  cv::Scalar fill = render::toScalar(bg);
  fill[3] = transparent ? 0 : 255;
  return cv::Mat(size, CV_8UC4, fill);
}

// A weighted cost as text; L_robot is "not run" before the IK step.
std::string costText(const TraceStep& step, ArrowGroup g) {
  const double v = groupCost(step, g);
  return std::isfinite(v) ? render::formatNumber(v) : "not run yet";
}

std::string augmentationTitle(const pipeline::RunData& data, const AugmentationResult& r) {
  return data.run.example_name + "  aug " + std::to_string(r.index) + " (" +
         std::string(augment::statusName(r.status)) + ")";
}

// The weighted cost of every objective over the steps, for the inset plot.
std::vector<render::PlotSeries> costSeries(const AugmentationResult& r,
                                           const std::vector<ArrowGroup>& groups) {
  std::vector<render::PlotSeries> series;
  for (ArrowGroup g : groups) {
    render::PlotSeries s{std::string(arrowGroupLabel(g)), arrowGroupColor(g), {}};
    for (const TraceStep& step : r.trace.steps) {
      const double v = groupCost(step, g);
      s.y.push_back(std::isfinite(v) ? v : 0.0);
    }
    series.push_back(std::move(s));
  }
  return series;
}

// The legend entries of a frame's marks (contacts by support, the original's, penetrations),
// appended to `entries` unless already there.
void addMarkEntries(const FrameMarks& marks, std::vector<render::LegendEntry>& entries) {
  const auto add = [&](const std::string& label, const Eigen::Vector3f& color) {
    for (const render::LegendEntry& e : entries) {
      if (e.label == label) return;
    }
    entries.push_back({label, color});
  };
  for (int k = 0; k < kSupportCount; ++k) {
    const Support support = static_cast<Support>(k);
    for (const ContactMark& m : marks.contacts) {
      if (m.support == support && !m.gained) {
        add(std::string(supportLabel(support)), supportColor(support));
        break;
      }
    }
  }
  for (const ContactMark& m : marks.contacts) {
    if (m.gained) {
      add("contact gained", kGainedContactColor);
      break;
    }
  }
  if (!marks.lost.empty()) add("contact lost", kLostContactColor);
  if (!marks.original_contacts.empty()) add("original contact (ring)", kOriginalContactColor);
  if (!marks.penetrations.empty()) add("tube penetration", kCollisionColor);
  if (marks.cloud_points > 0) add("depth cloud", kCloudColor);
  if (marks.occluded) add("occluded, bridged by the fit", kOccludedColor);
}

void drawSdfColorbar(cv::Mat& image, const render::Colormap& cmap,
                     const render::OverlayStyle& style) {
  const int w = render::stylePixels(style, 18), h = image.rows / 3;
  const int x = image.cols - w - render::stylePixels(style, 70);
  render::drawColorbar(image, cv::Rect(x, render::stylePixels(style, 50), w, h), cmap, "SDF (m)",
                       style);
}

void markRejected(cv::Mat& image, const render::OverlayStyle& style) {
  cv::rectangle(image, cv::Rect(0, 0, image.cols, image.rows), cv::Scalar(40, 40, 214, 255),
                std::max(2, render::stylePixels(style, 6)));
}

// Pastes tiles into a grid (row-major) below an optional header band with the figure's title.
cv::Mat composeGrid(const pipeline::RunData& data, const std::vector<cv::Mat>& tiles, int cols,
                    const std::string& title, bool transparent) {
  const cv::Size tile = tiles.front().size();
  const render::OverlayStyle style = panelStyle(tile.height);
  const int gap = std::max(2, render::stylePixels(style, 4));
  const int rows = (static_cast<int>(tiles.size()) + cols - 1) / cols;
  const int header = title.empty() ? 0 : render::stylePixels(style, 52);
  cv::Mat canvas = blankCanvas(cv::Size(cols * tile.width + (cols - 1) * gap,
                                        header + rows * tile.height + (rows - 1) * gap),
                               data, transparent);
  for (size_t i = 0; i < tiles.size(); ++i) {
    const int r = static_cast<int>(i) / cols, c = static_cast<int>(i) % cols;
    tiles[i].copyTo(canvas(cv::Rect(c * (tile.width + gap), header + r * (tile.height + gap),
                                    tile.width, tile.height)));
  }
  if (!title.empty()) render::drawTitle(canvas, title, style);
  return canvas;
}

struct PanelSpec {
  const AugmentationResult* aug = nullptr;
  int step = -1;
  std::optional<augment::RigidTransform> X;
  ViewOptions view;
  std::string title;
  bool values = true;  // the cost table
  bool legend = true;  // arrow colours
  bool plot = true;    // inset cost plot
  bool inset = false;  // the orthographic inset, when the view asks for one (inset_view.h)
  std::vector<ArrowGroup> plot_groups;
};

// The orthographic inset at the panel's bottom left: the same layers from the inset camera, drawn
// at the panel's size and reduced (area averaging), framed and labelled.
void drawOrthographicInset(cv::Mat& image, const FrameScene& scene, render::Renderer& renderer,
                           const render::Camera& camera, InsetView view,
                           const render::OverlayStyle& style) {
  const InsetCamera inset = scene.insetCamera(view, camera, camera.width(), camera.height());
  const cv::Mat full = renderer.render(inset.camera, scene.layers()).color;
  const int w = image.cols * 3 / 10, h = image.rows * 3 / 10, m = render::stylePixels(style, 10);
  const cv::Rect box(m, image.rows - h - m, w, h);
  cv::Mat small;
  cv::resize(full, small, box.size(), 0, 0, cv::INTER_AREA);
  small.copyTo(image(box));
  cv::rectangle(image, box, style.text, std::max(1, render::stylePixels(style, 1)));
  render::OverlayStyle label = style;
  label.scale = style.scale * 0.6;
  cv::Mat inside = image(box);
  render::drawTitle(inside, inset.label, label);
}

cv::Mat renderPanel(FrameScene& scene, render::Renderer& renderer, const render::Camera& camera,
                    const PanelSpec& p, unsigned parts, render::Frame* frame_out) {
  scene.show({p.aug, p.step, p.X}, p.view);
  render::Frame frame = renderer.render(camera, scene.layers(), parts | render::kColor);
  cv::Mat image = frame.color.clone();
  const render::OverlayStyle style = panelStyle(camera.height());
  const cv::Rect title = render::drawTitle(image, p.title, style);
  int y = title.y + title.height + render::stylePixels(style, 8);
  if (p.aug && p.step >= 0 && p.values) {
    const TraceStep& step = p.aug->trace.steps[p.step];
    std::vector<std::pair<std::string, std::string>> rows;
    for (ArrowGroup g : p.view.groups) {
      rows.emplace_back(std::string(arrowGroupLabel(g)), costText(step, g));
    }
    const cv::Rect box =
        render::drawLabelledValues(image, {render::stylePixels(style, 10), y}, rows, style);
    y = box.y + box.height + render::stylePixels(style, 8);
  }
  if (p.legend) {
    // Only the groups this frame has arrows for (occupancy: only the kinds present).
    std::vector<render::LegendEntry> entries;
    for (const render::LegendEntry& e : groupLegend(p.view.groups)) {
      for (const Arrow& a : scene.arrows()) {
        if (a.color == e.color) {
          entries.push_back(e);
          break;
        }
      }
    }
    addMarkEntries(scene.marks(), entries);
    const cv::Rect box =
        render::drawLegend(image, {render::stylePixels(style, 10), y}, entries, style);
    if (!entries.empty()) y = box.y + box.height + render::stylePixels(style, 6);
    render::drawScaleBars(
        image, {render::stylePixels(style, 10), y},
        arrowScaleBars(scene.arrows(), scene.arrowScales(), camera, p.view.arrow_length), style);
  }
  if (const auto cmap = scene.sdfColormap()) drawSdfColorbar(image, *cmap, style);
  if (p.inset && p.view.inset != InsetView::kOff) {
    drawOrthographicInset(image, scene, renderer, camera, p.view.inset, style);
  }
  if (p.plot && p.aug && p.step >= 0 && !p.plot_groups.empty()) {
    const int w = image.cols * 3 / 10, h = image.rows / 4;
    render::PlotOptions options;
    options.title = "weighted cost per step";
    options.marker_x = p.step;
    render::drawInsetPlot(image,
                          {image.cols - w - render::stylePixels(style, 10),
                           image.rows - h - render::stylePixels(style, 10), w, h},
                          costSeries(*p.aug, p.plot_groups), options, style);
  }
  if (frame_out) *frame_out = std::move(frame);
  return image;
}

std::string stepTitle(const AugmentationResult& r, int step) {
  return "step " + std::to_string(step) + "/" + std::to_string(r.trace.steps.size() - 1) + "  " +
         phaseText(r.trace.steps[step]);
}

// The groups of the plot: every objective, the robot term and the total.
std::vector<ArrowGroup> allGroups() {
  std::vector<ArrowGroup> g;
  for (int i = 0; i < kArrowGroupCount; ++i) g.push_back(static_cast<ArrowGroup>(i));
  return g;
}

// "solver contact", "solver paper" or "gaussian": what made a run.
std::string runMethodLabel(const pipeline::RunData& data) {
  const augment::RunSettings& s = data.run.settings;
  if (s.augment.method == augment::Method::kGaussian) return "gaussian";
  return "solver " + std::string(augment::solverKindName(s.solver.kind));
}

// A sheet's tile of an augmentation's final result: status, first reason, re-simulation error;
// rejected ones framed red. Collects the marks' legend entries.
cv::Mat sheetTile(FrameScene& scene, render::Renderer& renderer, const FigureRequest& request,
                  const AugmentationResult& r, const std::string& prefix,
                  std::vector<render::LegendEntry>& legend) {
  PanelSpec p;
  p.view = request.view;
  p.view.groups.clear();
  p.view.sdf.mode = SdfSlice::Mode::kOff;
  p.view.target_ghost = false;
  p.view.robot_alpha = 0.35f;  // the sheet is about where the rope went
  p.legend = false;
  p.aug = &r;
  p.title =
      prefix + "aug " + std::to_string(r.index) + "  " + std::string(augment::statusName(r.status));
  if (!r.accepted() && !r.reasons.empty()) {
    p.title += ": " + r.reasons.front().substr(0, r.reasons.front().find(':'));
  }
  if (r.check.resim_ran) {
    char resim[32];
    std::snprintf(resim, sizeof resim, "  resim %.1f mm", r.check.resim_error * 1e3);
    p.title += resim;
  }
  cv::Mat tile = renderPanel(scene, renderer, request.camera, p, render::kColor, nullptr);
  addMarkEntries(scene.marks(), legend);
  if (!r.accepted()) markRejected(tile, panelStyle(request.camera.height()));
  return tile;
}

// A sheet's tile of the original example.
cv::Mat originalTile(FrameScene& scene, render::Renderer& renderer, const FigureRequest& request,
                     const std::string& title, std::vector<render::LegendEntry>& legend) {
  PanelSpec p;
  p.view = request.view;
  p.view.groups.clear();
  p.view.sdf.mode = SdfSlice::Mode::kOff;
  p.legend = false;
  p.title = title;
  cv::Mat tile = renderPanel(scene, renderer, request.camera, p, render::kColor, nullptr);
  addMarkEntries(scene.marks(), legend);
  return tile;
}

// The figure-wide legend of the marks, on the first tile under its title.
void drawSheetLegend(cv::Mat& tile, const std::vector<render::LegendEntry>& legend) {
  if (legend.empty()) return;
  const render::OverlayStyle style = panelStyle(tile.rows);
  render::drawLegend(tile, {render::stylePixels(style, 10), render::stylePixels(style, 44)}, legend,
                     style);
}

}  // namespace

std::string phaseText(const augment::TraceStep& s) {
  std::string t(augment::tracePhaseName(s.phase));
  if (s.phase == augment::TracePhase::kDescent) {
    t += " (outer " + std::to_string(s.outer) + ", inner " + std::to_string(s.inner) + ")";
  } else if (s.phase == augment::TracePhase::kTarget) {
    t += " (outer " + std::to_string(s.outer) + ")";
  }
  return t;
}

Layout layoutFromName(const std::string& name) {
  if (name == "step") return Layout::kStep;
  if (name == "objectives") return Layout::kObjectives;
  if (name == "progress") return Layout::kProgress;
  if (name == "sheet") return Layout::kSheet;
  if (name == "compare") return Layout::kCompare;
  throw core::InputError("--layout is '" + name +
                         "', expected step, objectives, progress, sheet or compare");
}

namespace {

// What every layout shares: the run, its scene and renderer, the request and the title's suffix.
struct FigureContext {
  const pipeline::RunData& data;
  FrameScene& scene;
  render::Renderer& renderer;
  const FigureRequest& request;
  bool transparent;
  std::string suffix;  // "  " + the request's subtitle, or empty
};

// Sheet: the original and every augmentation's final result, on a square grid.
cv::Mat sheetFigure(const FigureContext& f) {
  const pipeline::RunData& data = f.data;
  std::vector<render::LegendEntry> legend;
  std::vector<cv::Mat> tiles;
  tiles.push_back(
      originalTile(f.scene, f.renderer, f.request, data.run.example_name + "  original", legend));
  int shown = 0;
  for (const AugmentationResult& r : data.run.augmentations) {
    if (f.request.sheet_max > 0 && shown == f.request.sheet_max) break;
    ++shown;
    tiles.push_back(sheetTile(f.scene, f.renderer, f.request, r, "", legend));
  }
  drawSheetLegend(tiles.front(), legend);
  const int n = static_cast<int>(tiles.size());
  const int cols = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(n))));
  const int accepted = data.run.accepted();
  return composeGrid(data, tiles, cols,
                     data.run.example_name + ": original and " + std::to_string(shown) +
                         " augmentations (" + std::to_string(accepted) + "/" +
                         std::to_string(data.run.augmentations.size()) +
                         " accepted, rejected framed red), seed " +
                         std::to_string(data.run.settings.augment.seed) + f.suffix,
                     f.transparent);
}

// Compare: one row per run, the same augmentation index in one column, wrapped into bands of at
// most kCompareColumns, the bands equally full.
cv::Mat compareFigure(const FigureContext& f) {
  const pipeline::RunData& data = f.data;
  if (f.request.compare.empty()) throw core::InputError("compare: no runs to compare with");
  std::vector<const pipeline::RunData*> runs{&data};
  for (const pipeline::RunData* other : f.request.compare) runs.push_back(other);
  int count = static_cast<int>(data.run.augmentations.size());
  for (const pipeline::RunData* run : runs) {
    count = std::min(count, static_cast<int>(run->run.augmentations.size()));
  }
  if (f.request.sheet_max > 0) count = std::min(count, f.request.sheet_max);
  const int columns_total = count + 1;  // the original first
  const int runs_n = static_cast<int>(runs.size());
  constexpr int kCompareColumns = 8;
  const int bands = (columns_total + kCompareColumns - 1) / kCompareColumns;
  const int cols = (columns_total + bands - 1) / bands;
  std::vector<std::vector<cv::Mat>> rows(runs_n);  // per run, its tiles in column order
  std::vector<render::LegendEntry> legend;
  std::string counts;
  for (int k = 0; k < runs_n; ++k) {
    const pipeline::RunData& run = *runs[k];
    std::optional<FrameScene> own;  // the caller's scene is the first run's
    if (k > 0) own.emplace(run);
    FrameScene& frame_scene = k == 0 ? f.scene : *own;
    const std::string label = runMethodLabel(run);
    int accepted = 0;
    for (int i = 0; i < count; ++i) accepted += run.run.augmentations[i].accepted();
    const std::string summary =
        label + ": " + std::to_string(accepted) + "/" + std::to_string(count) + " accepted";
    counts += (counts.empty() ? "" : ", ") + summary;
    rows[k].push_back(originalTile(frame_scene, f.renderer, f.request, summary, legend));
    for (int i = 0; i < count; ++i) {
      rows[k].push_back(sheetTile(frame_scene, f.renderer, f.request, run.run.augmentations[i],
                                  label + "  ", legend));
    }
  }
  drawSheetLegend(rows.front().front(), legend);
  const cv::Mat blank = blankCanvas(rows.front().front().size(), data, f.transparent);
  std::vector<cv::Mat> tiles;
  for (int b = 0; b < bands; ++b) {
    for (int k = 0; k < runs_n; ++k) {
      for (int j = b * cols; j < (b + 1) * cols; ++j) {
        tiles.push_back(j < columns_total ? rows[k][j] : blank);
      }
    }
  }
  return composeGrid(data, tiles, cols,
                     data.run.example_name + ": the same " + std::to_string(count) +
                         " draws (seed " + std::to_string(data.run.settings.augment.seed) +
                         ") by " + counts + f.suffix,
                     f.transparent);
}

// Step: one panel of one step, with the values, the legend and the cost plot.
cv::Mat stepFigure(const FigureContext& f, const AugmentationResult& r, unsigned parts,
                   render::Frame* frame) {
  PanelSpec p;
  p.aug = &r;
  p.step = f.request.steps.front();
  p.X = f.request.X;
  p.view = f.request.view;
  p.title = augmentationTitle(f.data, r) + "  " + stepTitle(r, p.step) + f.suffix;
  p.plot_groups = allGroups();
  p.inset = true;
  return renderPanel(f.scene, f.renderer, f.request.camera, p, parts, frame);
}

// Objectives: one panel per objective at one step (one arrow scale for all), then the total and
// a tile with the cost plot.
cv::Mat objectivesFigure(const FigureContext& f, const AugmentationResult& r) {
  const int step = f.request.steps.front();
  std::vector<ArrowGroup> groups;
  for (ArrowGroup g : f.request.view.groups) {
    if (g != ArrowGroup::kTotal) groups.push_back(g);
  }
  groups.push_back(ArrowGroup::kTotal);
  std::vector<ViewOptions> views;
  for (ArrowGroup g : groups) {
    ViewOptions v = f.request.view;
    v.groups = {g};
    v.target_ghost = f.request.view.target_ghost && g == ArrowGroup::kTarget;
    // The SDF slice belongs to the objectives defined by it.
    if (g != ArrowGroup::kOccupancy && g != ArrowGroup::kDeltaMinDistance) {
      v.sdf.mode = SdfSlice::Mode::kOff;
    }
    views.push_back(v);
  }
  const ArrowScales scales = sharedArrowScales(f.scene, r, {step}, views);
  std::vector<cv::Mat> tiles;
  for (size_t i = 0; i < groups.size(); ++i) {
    PanelSpec p;
    p.aug = &r;
    p.step = step;
    p.view = withArrowScales(views[i], scales);
    p.title =
        std::string(arrowGroupLabel(groups[i])) + "  " + costText(r.trace.steps[step], groups[i]);
    p.values = false;
    p.plot = false;
    p.inset = groups[i] == ArrowGroup::kTotal;  // one inset, on the panel of the sum
    tiles.push_back(renderPanel(f.scene, f.renderer, f.request.camera, p, render::kColor, nullptr));
  }
  // The last tile: the cost plot of all objectives with this step marked.
  const std::vector<ArrowGroup> plot_groups = allGroups();
  const render::OverlayStyle style = panelStyle(f.request.camera.height());
  cv::Mat plot = blankCanvas(tiles.front().size(), f.data, f.transparent);
  render::PlotOptions options;
  options.title = "weighted cost per step (log); marker: step " + std::to_string(step);
  options.marker_x = step;
  const int m = render::stylePixels(style, 12);
  render::drawInsetPlot(plot, {m, m, plot.cols - 2 * m, plot.rows * 3 / 5},
                        costSeries(r, plot_groups), options, style);
  render::drawLegend(plot, {m, plot.rows * 3 / 5 + 2 * m}, groupLegend(plot_groups), style);
  tiles.push_back(plot);
  const int cols = static_cast<int>(std::ceil(tiles.size() / 2.0));
  return composeGrid(f.data, tiles, cols,
                     augmentationTitle(f.data, r) + "  " + stepTitle(r, step) +
                         "  (one arrow scale for all panels)" + f.suffix,
                     f.transparent);
}

// Progress: the same augmentation at several steps, in a row, one arrow scale.
cv::Mat progressFigure(const FigureContext& f, const AugmentationResult& r) {
  const ViewOptions view = withArrowScales(
      f.request.view, sharedArrowScales(f.scene, r, f.request.steps, {f.request.view}));
  std::vector<cv::Mat> tiles;
  for (size_t i = 0; i < f.request.steps.size(); ++i) {
    PanelSpec p;
    p.aug = &r;
    p.step = f.request.steps[i];
    p.view = view;
    p.title = stepTitle(r, p.step);
    p.legend = i == 0;
    p.plot_groups = allGroups();
    tiles.push_back(renderPanel(f.scene, f.renderer, f.request.camera, p, render::kColor, nullptr));
  }
  return composeGrid(f.data, tiles, static_cast<int>(tiles.size()),
                     augmentationTitle(f.data, r) + "  progress" + f.suffix, f.transparent);
}

}  // namespace

Figure renderFigure(const pipeline::RunData& data, FrameScene& scene, render::Renderer& renderer,
                    const FigureRequest& request, unsigned parts) {
  const FigureContext f{data,
                        scene,
                        renderer,
                        request,
                        renderer.settings().transparent_background,
                        request.subtitle.empty() ? "" : "  " + request.subtitle};
  Figure figure;
  if (request.view.inset != InsetView::kOff && request.layout != Layout::kStep &&
      request.layout != Layout::kObjectives) {
    throw core::InputError("--inset is for the step and objectives layouts");
  }
  if (request.layout == Layout::kSheet) {
    figure.image = sheetFigure(f);
    return figure;
  }
  if (request.layout == Layout::kCompare) {
    figure.image = compareFigure(f);
    return figure;
  }
  const AugmentationResult& r = pipeline::augmentationAt(data, request.augmentation);
  if (request.steps.empty()) throw core::InputError("no step given");
  switch (request.layout) {
    case Layout::kStep:
      figure.image = stepFigure(f, r, parts, &figure.frame);
      break;
    case Layout::kObjectives:
      figure.image = objectivesFigure(f, r);
      break;
    case Layout::kProgress:
      figure.image = progressFigure(f, r);
      break;
    case Layout::kSheet:
    case Layout::kCompare:
      break;  // drawn above: they need no augmentation
  }
  return figure;
}

render::Provenance figureProvenance(const pipeline::RunData& data, const FigureRequest& request,
                                    const std::string& camera_name) {
  static constexpr const char* kLayoutNames[] = {"step", "objectives", "progress", "sheet",
                                                 "compare"};
  render::Provenance p{
      {"Software", std::string("augscope ") + AUGSCOPE_VERSION},
      {"scene", data.resources->scene.file.string()},
      {"example", data.run.example_name},
      {"run", data.file.string()},
      {"seed", std::to_string(data.run.settings.augment.seed)},
      {"layout", kLayoutNames[static_cast<int>(request.layout)]},
      {"camera", camera_name},
  };
  if (request.layout == Layout::kCompare) {
    std::string runs;
    for (const pipeline::RunData* other : request.compare) {
      runs += (runs.empty() ? "" : ",") + other->file.string();
    }
    p["compare"] = runs;
  }
  if (request.layout != Layout::kSheet && request.layout != Layout::kCompare) {
    const AugmentationResult& r = pipeline::augmentationAt(data, request.augmentation);
    p["augmentation"] = std::to_string(r.index);
    p["augmentation_seed"] = std::to_string(r.seed);
    std::string steps;
    for (int s : request.steps) {
      if (!steps.empty()) steps += ',';  // not "…" + string&&: GCC 12 -Wrestrict false positive
      steps += std::to_string(s);
    }
    p["step"] = steps;
  }
  return p;
}

}  // namespace viz
