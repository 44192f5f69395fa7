// `augscope inspect RUN|BATCH_DIR [--only all|accepted|rejected] [--reason TEXT] [--sort KEY]
//  [--report DIR] [--max N] [view options]`: the failure-case table of one run (augmentations.json
// or its folder) or of a batch folder (one run per sub-folder): every augmentation with status,
// reasons and final weighted cost per objective, filtered and sorted. With --report it also writes,
// for each selected augmentation, the objectives figure at the final step and at the step where
// its worst objective peaked, the runs' web viewer (DIR/web, as export-web writes it) and an HTML
// index with thumbnails, the numbers, and a link per row to the web viewer at that peak step. This
// is how a user finds out why augmentations fail.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <memory>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <sstream>

#include "augment/json_reader.h"
#include "cli/commands.h"
#include "cli/view_cli.h"
#include "cli/web_viewer_folder.h"
#include "core/input_error.h"
#include "render/image_io.h"
#include "render/overlay.h"
#include "render/renderer.h"
#include "viz/figures.h"
#include "viz/offscreen_session.h"

namespace cli {
namespace {

namespace fs = std::filesystem;
using augment::AugmentationResult;

struct InspectCommand {
  viz::ViewSettings view;
  std::string only = "all";
  std::string reason;
  std::string sort = "index";
  std::string report;
  int max = 0;
  std::vector<int> augs;  // --aug: only these indices (empty: all)
};

double finalCost(const AugmentationResult& r, const std::string& key) {
  const augment::ObjectiveValues& c = r.final_costs;
  if (key == "robot") return r.robot_cost;
  if (key == "total") {
    double t = r.robot_cost;
    for (const auto& v : c) t += v.weighted;
    return t;
  }
  for (int id = 0; id < augment::kObjectiveCount; ++id) {
    if (augment::kObjectiveNames[id] == key) return c[id].weighted;
  }
  return 0;
}

struct Row {
  const pipeline::RunData* run;
  const AugmentationResult* aug;
};

// The descent objective with the highest final weighted cost, and the step where it peaked.
std::pair<std::string, int> worstPeak(const AugmentationResult& r) {
  int worst = augment::kBboxObjective;
  for (int id = 0; id < augment::kObjectiveCount; ++id) {
    if (augment::kObjectiveInDescent[id] &&
        r.final_costs[id].weighted > r.final_costs[worst].weighted) {
      worst = id;
    }
  }
  int peak = 0;
  for (size_t i = 0; i < r.trace.steps.size(); ++i) {
    if (r.trace.steps[i].objectives[worst].weighted >
        r.trace.steps[peak].objectives[worst].weighted) {
      peak = static_cast<int>(i);
    }
  }
  return {std::string(augment::kObjectiveNames[worst]), peak};
}

// For text and attribute values (quoted with either quote).
std::string htmlEscape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '<')
      out += "&lt;";
    else if (c == '>')
      out += "&gt;";
    else if (c == '&')
      out += "&amp;";
    else if (c == '"')
      out += "&quot;";
    else if (c == '\'')
      out += "&#39;";
    else
      out += c;
  }
  return out;
}

bool safeFileChar(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.';
}

// The report's file name stem of an augmentation. Example names are the user's (any text): other
// characters become '_' (plus the row number, so two such names cannot collide), so a name never
// makes a path outside DIR nor a link that needs URL encoding.
std::string figureStem(const std::string& example, int index, size_t row) {
  std::string stem = example;
  std::replace_if(
      stem.begin(), stem.end(), [](char c) { return !safeFileChar(c); }, '_');
  if (stem != example || stem.empty() || stem.front() == '.') {
    stem = "r" + std::to_string(row) + "_" + stem;
  }
  return stem + "_aug" + std::to_string(index);
}

std::string tableText(const std::vector<Row>& rows) {
  std::ostringstream out;
  char line[512];
  // One column per objective (its name, cut to the column), then robot.
  const auto column = [](std::string_view name) { return std::string(name.substr(0, 9)); };
  std::snprintf(line, sizeof line, "%-24s %4s %3s %-8s", "example", "aug", "try", "status");
  out << line;
  for (const std::string_view name : augment::kObjectiveNames) {
    std::snprintf(line, sizeof line, " %9s", column(name).c_str());
    out << line;
  }
  std::snprintf(line, sizeof line, " %9s %8s  %s\n", "robot", "resim_mm", "reasons");
  out << line;
  for (const Row& row : rows) {
    const AugmentationResult& r = *row.aug;
    std::string reasons;
    for (const std::string& s : r.reasons) reasons += (reasons.empty() ? "" : "; ") + s;
    // The re-simulation error where the check ran (it runs only on candidates that passed the
    // rest), else "-".
    char resim[16] = "-";
    if (r.check.resim_ran) std::snprintf(resim, sizeof resim, "%.1f", 1000 * r.check.resim_error);
    std::snprintf(line, sizeof line, "%-24s %4d %3d %-8s", row.run->run.example_name.c_str(),
                  r.index, r.attempt, std::string(augment::statusName(r.status)).c_str());
    out << line;
    for (const augment::ObjectiveValue& v : r.final_costs) {
      std::snprintf(line, sizeof line, " %9.2e", v.weighted);
      out << line;
    }
    std::snprintf(line, sizeof line, " %9.2e %8s  %s\n", r.robot_cost, resim, reasons.c_str());
    out << line;
  }
  return out.str();
}

int runInspect(const InspectCommand& c) {
  // Parse and validate.
  if (c.only != "all" && c.only != "accepted" && c.only != "rejected") {
    throw core::InputError("--only is '" + c.only + "', expected all, accepted or rejected");
  }
  const bool by_index = c.sort == "index", by_status = c.sort == "status";
  if (!by_index && !by_status && !viz::arrowGroupFromName(c.sort)) {
    throw core::InputError("--sort is '" + c.sort + "', expected index, status, " +
                           viz::arrowGroupNamesText(", ", " or "));
  }
  if (c.max < 0) throw core::InputError("--max must be ≥ 0");
  const viz::ViewOptions view = viz::viewOptions(c.view, "auto");
  std::vector<std::unique_ptr<pipeline::RunData>> runs;
  pipeline::SceneCache scenes;  // a batch folder's runs share their scene: loaded once
  for (const fs::path& file : pipeline::runFilesIn(c.view.source.run)) {
    pipeline::RunSource source = c.view.source;
    source.run = file.string();
    runs.push_back(std::make_unique<pipeline::RunData>(pipeline::loadRunData(source, scenes)));
  }

  // Select and sort.
  std::vector<Row> rows;
  for (const auto& run : runs) {
    for (const AugmentationResult& r : run->run.augmentations) {
      if (c.only != "all" && r.accepted() != (c.only == "accepted")) continue;
      if (!c.augs.empty() && std::find(c.augs.begin(), c.augs.end(), r.index) == c.augs.end())
        continue;
      if (!c.reason.empty()) {
        const bool has = std::any_of(r.reasons.begin(), r.reasons.end(), [&](const std::string& s) {
          return s.find(c.reason) != std::string::npos;
        });
        if (!has) continue;
      }
      rows.push_back({run.get(), &r});
    }
  }
  std::stable_sort(rows.begin(), rows.end(), [&](const Row& a, const Row& b) {
    if (by_index) return false;  // keep file order
    if (by_status) return a.aug->accepted() < b.aug->accepted();
    return finalCost(*a.aug, c.sort) > finalCost(*b.aug, c.sort);
  });
  if (c.max > 0 && static_cast<int>(rows.size()) > c.max) rows.resize(c.max);
  std::fputs(tableText(rows).c_str(), stdout);
  int total = 0;
  for (const auto& run : runs) total += static_cast<int>(run->run.augmentations.size());
  std::printf("%zu of %d augmentations selected from %zu run(s)\n", rows.size(), total,
              runs.size());
  if (c.report.empty()) return 0;

  // The report: figures, thumbnails, the web viewer of the runs (DIR/web), index.html (written
  // last, so a complete index means a complete report).
  const fs::path dir = c.report;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw core::InputError(dir, "cannot create the report folder: " + ec.message());
  checkWebViewerFolder(dir / "web");
  std::vector<const pipeline::RunData*> run_list;
  for (const auto& run : runs) run_list.push_back(run.get());
  std::optional<viz::OffscreenSession> session;
  std::ostringstream html;
  html
      << "<!doctype html>\n<html><head><meta charset=\"utf-8\"><title>augscope inspect</title>\n"
         "<style>body{font-family:sans-serif}td,th{padding:4px 8px;border-bottom:1px solid #ddd;"
         "vertical-align:top}.rejected{color:#b00}img{width:360px}</style></head><body>\n"
      << "<h1>augscope inspect: " << rows.size() << " of " << total << " augmentations</h1>\n"
      << "<p>Each row's <i>web viewer</i> link opens the run in the <a href=\"web/index.html\">web "
         "viewer</a> at the step where its worst objective peaked.</p>\n"
      << "<table><tr><th>example</th><th>aug</th><th>status, reasons</th><th>final weighted "
         "costs</th><th>final step</th><th>worst objective at its peak</th></tr>\n";
  for (size_t i = 0; i < rows.size(); ++i) {
    const pipeline::RunData& data = *rows[i].run;
    const AugmentationResult& r = *rows[i].aug;
    const std::string stem = figureStem(data.run.example_name, r.index, i);
    const int run_index = static_cast<int>(
        std::find(run_list.begin(), run_list.end(), rows[i].run) - run_list.begin());
    html << "<tr><td>" << htmlEscape(data.run.example_name) << "</td><td>" << r.index
         << "</td><td class=\"" << augment::statusName(r.status) << "\">"
         << augment::statusName(r.status);
    for (const std::string& s : r.reasons) html << "<br>" << htmlEscape(s);
    html << "</td><td>";
    for (const std::string_view key : viz::kArrowGroupNames) {
      html << key << " " << render::formatNumber(finalCost(r, std::string(key))) << "<br>";
    }
    html << "</td>";
    if (r.trace.steps.empty()) {
      html << "<td colspan=2>no trace (run without --no-trace, method optimize)</td></tr>\n";
      continue;
    }
    viz::FrameScene scene(data);
    if (session) {
      session->useScene(data.resources->scene);
    } else {
      session.emplace(data.resources->scene, c.view);  // only when a figure is drawn
    }
    const auto [worst, peak] = worstPeak(r);
    const int last = static_cast<int>(r.trace.steps.size()) - 1;
    // The page's aug is the position in the run's list of augmentations.
    const std::string web_link = "web/index.html#run=" + std::to_string(run_index) +
                                 "&aug=" + std::to_string(&r - data.run.augmentations.data()) +
                                 "&step=" + std::to_string(peak);
    for (const auto& [tag, step] : {std::pair<std::string, int>{"final", last}, {"peak", peak}}) {
      viz::FigureRequest request;
      request.layout = viz::Layout::kObjectives;
      request.augmentation = r.index;
      request.steps = {step};
      request.view = view;
      request.scale = c.view.scale;
      request.camera = viz::viewCamera(c.view, data.resources->scene, 2);
      const viz::Figure figure = viz::renderFigure(data, scene, session->renderer(), request);
      const std::string name = stem + "_" + tag + ".png";
      render::writePng(
          dir / name, figure.image,
          viz::figureProvenance(data, request, viz::cameraName(c.view, data.resources->scene)));
      cv::Mat thumb;
      const double s = 720.0 / figure.image.cols;
      cv::resize(figure.image, thumb, cv::Size(), s, s, cv::INTER_AREA);
      render::writePng(dir / (stem + "_" + tag + "_thumb.png"), thumb);
      html << "<td><a href=\"" << htmlEscape(name) << "\"><img src=\"" << htmlEscape(stem) << "_"
           << tag << "_thumb.png\"></a><br>step " << step
           << (tag == "peak" ? " (" + worst + " peaked)" : std::string(" (last)"));
      if (tag == "peak") {
        html << " <a class=\"web\" href=\"" << htmlEscape(web_link) << "\">web viewer</a>";
      }
      html << "</td>";
    }
    html << "</tr>\n";
    std::fprintf(stderr, "inspect: report %zu/%zu\n", i + 1, rows.size());
  }
  html << "</table></body></html>\n";
  writeWebViewerFolder(run_list, false, dir / "web");
  augment::writeFileAtomically(dir / "index.html", html.str());
  std::printf("wrote %s/index.html with %zu augmentations\n", dir.string().c_str(), rows.size());
  return 0;
}

}  // namespace

Runner setupInspect(CLI::App& sub) {
  auto c = std::make_shared<InspectCommand>();
  addViewOptions(sub, c->view);
  sub.add_option("--only", c->only, "all, accepted or rejected (default all)");
  sub.add_option("--reason", c->reason,
                 "Only augmentations with a reason containing this text (e.g. occupancy)");
  sub.add_option("--sort", c->sort,
                 "index (default), status, or a final weighted cost, highest first: " +
                     viz::arrowGroupNamesText(", ", ", "));
  sub.add_option("--aug", c->augs,
                 "Only these augmentation indices, comma-separated (e.g. a line of evaluate's "
                 "worst.txt)")
      ->delimiter(',');
  sub.add_option("--max", c->max, "At most this many rows (after sorting; default all)");
  sub.add_option("--report", c->report,
                 "Write a report folder: objectives figures at the final and peak steps, "
                 "thumbnails, the web viewer (DIR/web) and index.html linking each row to it at "
                 "its peak step");
  return [c] { return runInspect(*c); };
}

}  // namespace cli
