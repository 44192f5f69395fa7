// `augscope view RUN [--aug N] [--step S] [view options] [--shots DIR] [--video-fps F]
// [--log-frames]`: an interactive window (OpenCV HighGUI) on an augmentation run: the step layout
// of figures.h, drawn offscreen as `render` does, with a status bar and a help line below it. Keys
// and mouse change a ViewerState (viewer_state.h); the figure is re-rendered only when the state
// changes or while playing, and the loop sleeps in cv::waitKeyEx in between. Screenshots (PNG with
// provenance) and videos (MP4) hold the figure without the viewer's bars, exactly what `render`
// would write.
//
// Without a display it fails with one line before any window is made: HighGUI's Qt and GTK
// backends abort the process when they cannot connect, so X is probed first (XOpenDisplay through
// dlopen, no link-time dependency on X11).
#include <dlfcn.h>

#include <CLI/CLI.hpp>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <memory>
#include <opencv2/highgui.hpp>  // the mouse events
#include <opencv2/imgproc.hpp>

#include "cli/commands.h"
#include "cli/view_cli.h"
#include "core/input_error.h"
#include "render/image_io.h"
#include "render/overlay.h"
#include "render/renderer.h"
#include "render/window.h"
#include "viz/figures.h"
#include "viz/offscreen_session.h"
#include "viz/viewer_state.h"

namespace cli {
namespace {

using Clock = std::chrono::steady_clock;

struct ViewCommand {
  viz::ViewSettings view;
  std::string augmentation = "0";
  std::string step = "last";
  std::string shots = ".";
  double video_fps = 10;
  bool log_frames = false;
};

// With --log-frames, one stdout line per window update once it is on screen: "frame F key K
// recorded R", where K counts the keys handled before it and R the recording's frames. A script
// (or a test) that sends its N-th key waits for a line with K >= N instead of sleeping.
class FrameLog {
 public:
  explicit FrameLog(bool on) : on_(on) {}
  void shown() { pending_ = true; }
  // After the event loop's wait, in which HighGUI paints what imshow queued.
  void painted(int keys_handled, int recorded) {
    if (!on_ || !pending_) return;
    pending_ = false;
    std::printf("frame %d key %d recorded %d\n", ++frames_, keys_handled, recorded);
    std::fflush(stdout);
  }

 private:
  bool on_;
  bool pending_ = false;
  int frames_ = 0;
};

// Why no window can open ("" if one can, or if X cannot be probed and HighGUI has to try).
std::string noDisplayReason() {
  const char* display = std::getenv("DISPLAY");
  if (!display || !*display) return "DISPLAY is not set";
  void* x11 = dlopen("libX11.so.6", RTLD_LAZY | RTLD_LOCAL);
  if (!x11) return "";
  using OpenDisplay = void* (*)(const char*);
  using CloseDisplay = int (*)(void*);
  const auto open = reinterpret_cast<OpenDisplay>(dlsym(x11, "XOpenDisplay"));
  const auto close = reinterpret_cast<CloseDisplay>(dlsym(x11, "XCloseDisplay"));
  std::string reason;
  if (open && close) {
    if (void* d = open(display)) {
      close(d);
    } else {
      reason = "cannot open display '" + std::string(display) + "'";
    }
  }
  dlclose(x11);
  return reason;
}

// The mouse: left drag orbits, right or shift drag pans, the wheel zooms.
struct Mouse {
  viz::ViewerState* state = nullptr;
  const render::Window* window = nullptr;
  int x = 0, y = 0;
  bool dragging = false;
  bool moved = false;  // the camera changed since the last frame
};

void onMouse(int event, int x, int y, int flags, void* user) {
  Mouse& m = *static_cast<Mouse*>(user);
  viz::OrbitCamera& camera = m.state->camera;
  if (event == cv::EVENT_LBUTTONDOWN || event == cv::EVENT_RBUTTONDOWN ||
      event == cv::EVENT_MBUTTONDOWN) {
    m.dragging = true;
  } else if (event == cv::EVENT_LBUTTONUP || event == cv::EVENT_RBUTTONUP ||
             event == cv::EVENT_MBUTTONUP) {
    m.dragging = false;
  } else if (event == cv::EVENT_MOUSEMOVE && m.dragging) {
    const int dx = x - m.x, dy = y - m.y;
    if (dx != 0 || dy != 0) {
      const bool pan = (flags & (cv::EVENT_FLAG_RBUTTON | cv::EVENT_FLAG_MBUTTON)) ||
                       (flags & cv::EVENT_FLAG_SHIFTKEY);
      if (pan) {
        camera.pan(dx, dy);
      } else if (flags & cv::EVENT_FLAG_LBUTTON) {
        camera.rotate(dx, dy);
      }
      m.moved = m.state->camera_moved = true;
    }
  } else if (event == cv::EVENT_MOUSEWHEEL) {
    camera.zoom(m.window->wheelDelta(flags) / 120.0);
    m.moved = m.state->camera_moved = true;
  }
  m.x = x;
  m.y = y;
}

std::string numberText(double v) {
  return std::isfinite(v) ? render::formatNumber(v) : "n/a";
}

// The status bar, as groups of items (each group starts a line; items wrap): the augmentation
// with its status and reasons; step, phase and what is shown; the weighted cost of every group
// at this step (groups whose arrows are hidden in parentheses); the last action's note.
std::vector<std::vector<std::string>> statusItems(const viz::ViewerState& s, bool recording,
                                                  double recorded_s) {
  const augment::AugmentationResult& r = s.aug();
  const augment::TraceStep& step = r.trace.steps[s.step];
  std::vector<std::string> aug{
      "aug " + std::to_string(r.index) + " (" + std::to_string(s.aug_pos + 1) + "/" +
      std::to_string(s.traced.size()) + ")  " + std::string(augment::statusName(r.status))};
  if (!r.accepted()) {
    for (size_t i = 0; i < r.reasons.size(); ++i) {
      if (i == 0) {
        aug.back() += ": " + r.reasons[0];
      } else {
        aug.push_back(r.reasons[i]);
      }
    }
  }
  std::vector<std::string> shown{"step " + std::to_string(s.step) + "/" +
                                     std::to_string(s.lastStep()) + "  " + viz::phaseText(step),
                                 "robot: state " + std::to_string(s.robot_state) + "/" +
                                     std::to_string(s.states() - 1) +
                                     (s.view.robot ? "" : " (hidden)"),
                                 std::string(s.playing ? "playing " : "paused ") +
                                     render::formatNumber(s.stepsPerSecond()) + " steps/s"};
  if (s.sdf_mode == viz::SdfSlice::Mode::kAuto) shown.push_back("sdf auto");
  if (s.sdf_mode == viz::SdfSlice::Mode::kFixed) {
    shown.push_back("sdf " + std::string(1, char('x' + s.sdf_axis)) + "=" +
                    render::formatNumber(s.sdf_offset));
  }
  if (!s.view.original_ghost) shown.push_back("no original ghost");
  if (!s.view.target_ghost) shown.push_back("no target ghost");
  if (s.view.contacts) shown.push_back("contacts");
  shown.push_back("camera " + s.data->resources->scene.cameras[s.preset].name +
                  (s.camera_moved ? " (moved)" : ""));
  if (recording) shown.push_back("REC " + std::to_string(static_cast<int>(recorded_s)) + " s");
  std::vector<std::string> costs;
  for (int g = 0; g < viz::kArrowGroupCount; ++g) {
    const std::string label =
        std::to_string(g + 1) + " " + std::string(arrowGroupLabel(static_cast<viz::ArrowGroup>(g)));
    costs.push_back(std::string(g == 0 ? "costs: " : "") +
                    (s.groups[g] ? label : "(" + label + ")") + " " +
                    numberText(viz::groupCost(step, static_cast<viz::ArrowGroup>(g))));
  }
  std::vector<std::vector<std::string>> items{aug, shown, costs};
  if (!s.note.empty()) items.push_back({s.note});
  return items;
}

constexpr const char* kHelp[] = {"keys:",
                                 "left/right h/l step",
                                 "home/end first/last",
                                 "space play",
                                 "+/- speed",
                                 "n/p augmentation",
                                 "[/] robot state",
                                 "1-7 arrows",
                                 "o/t ghosts",
                                 "r robot",
                                 "s sdf, w/x move it",
                                 "c camera",
                                 "drag orbit",
                                 "right/shift-drag pan",
                                 "wheel/up/down zoom",
                                 "F12 (S) save png",
                                 "v video",
                                 "q quit"};

constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
constexpr double kFontScale = 0.45;
constexpr int kLineHeight = 18;

int textWidth(const std::string& text) {
  int baseline = 0;
  return cv::getTextSize(text, kFont, kFontScale, 1, &baseline).width;
}

// Cut to fit `width` pixels, marking the cut.
std::string fitText(std::string text, int width) {
  if (textWidth(text) <= width) return text;
  while (!text.empty() && textWidth(text + "...") > width) text.pop_back();
  return text + "...";
}

// Packs items into lines of at most `width` pixels (an item wider than a line is cut).
std::vector<std::string> wrapItems(const std::vector<std::string>& items, const std::string& sep,
                                   int width) {
  std::vector<std::string> lines{""};
  for (const std::string& item : items) {
    const std::string candidate = lines.back().empty() ? item : lines.back() + sep + item;
    if (textWidth(candidate) > width && !lines.back().empty()) {
      lines.push_back(fitText(item, width));
    } else {
      lines.back() = fitText(candidate, width);
    }
  }
  return lines;
}

// The figure with the status bar and the help (both wrapped to the width) in a band below it. The
// band has a fixed number of status lines for a given width, so the window keeps its size.
cv::Mat composeWindow(const cv::Mat& figure_bgra,
                      const std::vector<std::vector<std::string>>& status) {
  const int width = figure_bgra.cols, margin = 8, text_width = width - 2 * margin;
  std::vector<std::string> help(std::begin(kHelp), std::end(kHelp));
  const std::vector<std::string> help_lines = wrapItems(help, "   ", text_width);
  const size_t status_rows = width >= 1100 ? 4 : 7;
  std::vector<std::string> status_lines;
  for (const std::vector<std::string>& group : status) {
    for (const std::string& line : wrapItems(group, "  |  ", text_width)) {
      status_lines.push_back(line);
    }
  }
  if (status_lines.size() > status_rows) {
    status_lines.resize(status_rows);
    status_lines.back() = fitText(status_lines.back() + " ...", text_width);
  }
  const int rows = static_cast<int>(status_rows + help_lines.size());
  const int band = (rows * kLineHeight + margin + 1) / 2 * 2;  // even: videos need even sizes
  cv::Mat canvas(figure_bgra.rows + band, width, CV_8UC3, cv::Scalar(38, 38, 38));
  cv::cvtColor(figure_bgra, canvas(cv::Rect(0, 0, width, figure_bgra.rows)), cv::COLOR_BGRA2BGR);
  int y = figure_bgra.rows + kLineHeight - 4;
  for (const std::string& line : status_lines) {
    cv::putText(canvas, line, {margin, y}, kFont, kFontScale, cv::Scalar(235, 235, 235), 1,
                cv::LINE_AA);
    y += kLineHeight;
  }
  y = figure_bgra.rows + static_cast<int>(status_rows) * kLineHeight + kLineHeight - 4;
  for (const std::string& line : help_lines) {
    cv::putText(canvas, line, {margin, y}, kFont, kFontScale, cv::Scalar(150, 210, 255), 1,
                cv::LINE_AA);
    y += kLineHeight;
  }
  return canvas;
}

std::string safeName(std::string name) {
  for (char& ch : name) {
    if (!std::isalnum(static_cast<unsigned char>(ch)) && ch != '-' && ch != '_') ch = '_';
  }
  return name;
}

std::string timestamp() {
  const std::time_t t = std::time(nullptr);
  char text[32];
  std::strftime(text, sizeof text, "%Y%m%d-%H%M%S", std::localtime(&t));
  return text;
}

// The viewer's state at start: the options' augmentation, step, arrow groups, SDF slice, robot
// state and camera (the preset, orbited by the options).
viz::ViewerState initialState(const ViewCommand& c, const pipeline::RunData& data,
                              const viz::ViewOptions& view) {
  const augment::Scene& scene = data.resources->scene;
  const augment::AugmentationResult& first = pipeline::augmentationNamed(data, c.augmentation);
  viz::ViewerState s(data);
  s.view = view;
  s.selectAugmentation(first.index);
  s.step = pipeline::resolveStep(first, c.step);  // throws for a missing trace
  for (viz::ArrowGroup g : view.groups) s.groups[static_cast<int>(g)] = true;
  s.sdf_mode = view.sdf.mode;
  s.sdf_axis = view.sdf.axis;
  s.sdf_offset = view.sdf.offset;
  s.robot_state = std::clamp(
      view.robot_state < 0 ? s.states() + view.robot_state : view.robot_state, 0, s.states() - 1);
  const std::string preset_name = viz::cameraName(c.view, scene);
  for (size_t i = 0; i < scene.cameras.size(); ++i) {
    if (scene.cameras[i].name == preset_name) s.preset = static_cast<int>(i);
  }
  const augment::CameraPreset& preset = scene.cameras[s.preset];
  s.camera = viz::OrbitCamera::about(viz::viewCamera(c.view, scene), preset.target, preset.up,
                                     preset.fov_y_deg);
  s.camera_moved = c.view.azimuth_deg || c.view.elevation_deg || c.view.distance;
  return s;
}

// What the window shows: the step layout of the state's augmentation, step and camera.
viz::FigureRequest stateRequest(const viz::ViewerState& s, double scale) {
  viz::FigureRequest r;
  r.layout = viz::Layout::kStep;
  r.augmentation = s.aug().index;
  r.steps = {s.step};
  r.view = s.viewOptions();
  r.camera = s.camera.camera();
  r.scale = scale;
  return r;
}

// A screenshot's provenance: render's, plus where the viewer's camera and robot state were.
render::Provenance shotProvenance(const pipeline::RunData& data, const viz::ViewerState& s,
                                  const viz::FigureRequest& r, const std::string& preset_name) {
  render::Provenance p = viz::figureProvenance(data, r, preset_name);
  const augment::Scene& scene = data.resources->scene;
  p["camera"] = scene.cameras[s.preset].name + (s.camera_moved ? " (moved in the viewer)" : "");
  const Eigen::Vector3d eye = r.camera.eye();
  char text[160];
  std::snprintf(text, sizeof text, "%.4f %.4f %.4f", eye.x(), eye.y(), eye.z());
  p["camera_eye"] = text;
  std::snprintf(text, sizeof text, "%.4f %.4f %.4f", s.camera.target.x(), s.camera.target.y(),
                s.camera.target.z());
  p["camera_target"] = text;
  p["robot_state"] = std::to_string(s.robot_state);
  return p;
}

// The recording that key v starts and stops: wall-clock frames, so the video plays at the pace it
// was watched.
class ScreenRecording {
 public:
  explicit ScreenRecording(double fps) : fps_(fps) {}
  bool active() const { return video_ != nullptr; }
  int frames() const { return active() ? video_->frames() : 0; }
  double seconds() const {
    return active() ? std::chrono::duration<double>(Clock::now() - start_).count() : 0;
  }
  void start(const std::filesystem::path& path, cv::Size size) {
    path_ = path;
    video_ = std::make_unique<render::VideoWriter>(path, fps_, size);
    start_ = Clock::now();
  }
  // The frames due since the last call (at most two seconds of them), all of this figure.
  void writeDue(const cv::Mat& figure) {
    const int due = static_cast<int>(seconds() * fps_) + 1 - video_->frames();
    for (int i = 0; i < std::min(due, static_cast<int>(2 * fps_)); ++i) video_->write(figure);
  }
  // Closes the file; what the status line says about it.
  std::string stop() {
    video_->close();
    std::printf("wrote %s: %d frames at %.0f fps (%s)\n", path_.c_str(), video_->frames(), fps_,
                video_->codec().c_str());
    video_.reset();
    return "wrote " + path_.string();
  }
  const std::filesystem::path& path() const { return path_; }

 private:
  double fps_;
  std::unique_ptr<render::VideoWriter> video_;
  std::filesystem::path path_;
  Clock::time_point start_;
};

// F12: the figure as shown (re-rendered if a drag moved the camera after it was drawn) to a PNG
// in `shots`, with the view's provenance; returns the status-line note.
std::string saveScreenshot(const pipeline::RunData& data, viz::FrameScene& frame_scene,
                           viz::OffscreenSession& session, const viz::ViewerState& s,
                           const ViewCommand& c, const std::string& preset_name, bool moved,
                           cv::Mat& figure) {
  const viz::FigureRequest r = stateRequest(s, c.view.scale);
  if (moved) figure = viz::renderFigure(data, frame_scene, session.renderer(), r).image;
  const std::filesystem::path path =
      std::filesystem::path(c.shots) /
      ("view_" + safeName(data.run.example_name) + "_aug" + std::to_string(r.augmentation) +
       "_step" + std::to_string(s.step) + ".png");
  render::writePng(path, figure, shotProvenance(data, s, r, preset_name));
  std::printf("wrote %s\n", path.c_str());
  std::fflush(stdout);
  return "saved " + path.string();
}

// v: starts a recording of the window into `shots`, or stops the one running; returns the note.
std::string toggleRecording(ScreenRecording& recording, const pipeline::RunData& data,
                            const viz::ViewerState& s, const ViewCommand& c,
                            const cv::Mat& figure) {
  std::string note;
  if (recording.active()) {
    note = recording.stop();
  } else {
    recording.start(std::filesystem::path(c.shots) /
                        ("view_" + safeName(data.run.example_name) + "_aug" +
                         std::to_string(s.aug().index) + "_" + timestamp() + ".mp4"),
                    figure.size());
    note = "recording " + recording.path().string() + " (v stops)";
  }
  std::fflush(stdout);
  return note;
}

int runView(const ViewCommand& c) {
  // Parse and validate everything that needs no file, then the display, then the run.
  const viz::ViewOptions view = viz::viewOptions(c.view);
  if (!(c.video_fps >= 1 && c.video_fps <= 120)) {
    throw core::InputError("--video-fps must be in [1, 120]");
  }
  const std::filesystem::path shots = c.shots;
  if (!std::filesystem::is_directory(shots)) {
    throw core::InputError(shots, "--shots is not a folder");
  }
  if (const std::string reason = noDisplayReason(); !reason.empty()) {
    throw core::InputError("no display for 'view' (" + reason +
                           "); use 'augscope render' or 'augscope video' for offscreen output");
  }
  const pipeline::RunData data = pipeline::loadRunData(c.view.source);
  const std::string preset_name = viz::cameraName(c.view, data.resources->scene);
  viz::ViewerState s = initialState(c, data, view);

  // The window and what draws into it.
  viz::OffscreenSession session(data.resources->scene, c.view);
  viz::FrameScene frame_scene(data);
  Mouse mouse;  // outlives the window, which may call back while it closes
  mouse.state = &s;
  const std::unique_ptr<render::Window> window =
      render::openWindow("augscope view: " + data.run.example_name);
  mouse.window = window.get();
  window->onMouse(onMouse, &mouse);

  // The event loop: draw when the state changed, sleep in waitKeyEx, apply the key, step playback.
  cv::Mat figure;
  bool dirty = true;
  FrameLog frame_log(c.log_frames);
  int keys_handled = 0;
  Clock::time_point next_step = Clock::now();
  ScreenRecording recording(c.video_fps);
  int shown_second = -1;  // of the recording, in the status line
  while (true) {
    if (dirty || mouse.moved) {
      mouse.moved = false;
      dirty = false;
      figure =
          viz::renderFigure(data, frame_scene, session.renderer(), stateRequest(s, c.view.scale))
              .image;
      window->show(composeWindow(figure, statusItems(s, recording.active(), recording.seconds())));
      frame_log.shown();
    }
    if (recording.active()) recording.writeDue(figure);
    // Sleep until the next play step, briefly while dragging or recording, else 50 ms.
    int timeout = mouse.dragging ? 10 : 50;
    if (s.playing) {
      const auto remaining =
          std::chrono::duration_cast<std::chrono::milliseconds>(next_step - Clock::now()).count();
      timeout = static_cast<int>(std::clamp<long long>(remaining, 1, timeout));
    }
    if (recording.active()) timeout = std::min(timeout, static_cast<int>(1000 / c.video_fps));
    const int key = window->waitKey(timeout);
    frame_log.painted(keys_handled, recording.frames());
    if (key != -1) ++keys_handled;
    if (window->closed()) break;
    const bool was_playing = s.playing;
    const viz::ViewerAction action = viz::handleKey(s, key);
    if (action == viz::ViewerAction::kQuit) break;
    if (action == viz::ViewerAction::kRedraw) dirty = true;
    if (action == viz::ViewerAction::kScreenshot) {
      // A drag in the same wait as the key moved the camera after the last frame was drawn.
      s.note = saveScreenshot(data, frame_scene, session, s, c, preset_name, mouse.moved, figure);
      dirty = true;
    }
    if (action == viz::ViewerAction::kToggleRecording) {
      s.note = toggleRecording(recording, data, s, c, figure);
      dirty = true;
    }
    if (s.playing && !was_playing) next_step = Clock::now();
    if (s.playing && Clock::now() >= next_step) {
      if (s.advance()) dirty = true;
      next_step += std::chrono::microseconds(static_cast<long long>(1e6 / s.stepsPerSecond()));
      // Rendering slower than the speed: do not try to catch up.
      if (next_step < Clock::now()) next_step = Clock::now();
    }
    if (recording.active() && !dirty) {
      // Keep the REC time on screen current (once a second is enough).
      const int second = static_cast<int>(recording.seconds());
      if (second != shown_second) {
        shown_second = second;
        window->show(composeWindow(figure, statusItems(s, true, second)));
        frame_log.shown();
      }
    }
  }
  if (recording.active()) recording.stop();
  return 0;
}

}  // namespace

Runner setupView(CLI::App& sub) {
  auto c = std::make_shared<ViewCommand>();
  addViewOptions(sub, c->view);
  sub.add_option("--aug", c->augmentation,
                 "First augmentation shown: an index, or accepted / rejected (default 0)");
  sub.add_option("--step", c->step,
                 "First trace step shown: a number (negative from the end), first, middle, last "
                 "or peak (default last)");
  sub.add_option("--shots", c->shots,
                 "Folder for screenshots (S, F12) and videos (v) (default: the current folder)");
  sub.add_option("--video-fps", c->video_fps, "Frame rate of recorded videos (default 10)");
  sub.add_flag("--log-frames", c->log_frames,
               "Print 'frame F key K recorded R' once each window update is on screen (K: keys "
               "handled before it; R: frames recorded), for scripts that drive the window");
  return [c] { return runView(*c); };
}

}  // namespace cli
