// `augscope video RUN [--aug N | --all] [--fps 30] [--frames-per-step 1] [--hold 2]
//  [--length SECONDS] [--orbit DEGREES] [view options] --out FILE.mp4`: the optimization of one
// augmentation (or of every augmentation of the run, in sequence) as an MP4, one or more frames per
// trace step in the step layout (figures.h), holding on the final result. In-between frames of a
// step move the rope along the geodesic from the previous step's transform (se3.h interpolate),
// with the step's arrows. H.264 where FFmpeg has it, else MPEG-4 Part 2 (render/video_writer.h).
// The file appears only when complete.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numeric>

#include "cli/commands.h"
#include "cli/view_cli.h"
#include "core/input_error.h"
#include "render/image_io.h"
#include "render/renderer.h"
#include "render/video_queue.h"
#include "viz/figures.h"
#include "viz/offscreen_session.h"

namespace cli {
namespace {

struct VideoCommand {
  viz::ViewSettings view;
  std::string augmentation = "0";
  bool all = false;
  double fps = 30;
  int frames_per_step = 1;
  double hold = 2;
  double length = 0;
  double orbit_deg = 0;
  std::string out;
};

// A terminal progress bar on stderr (redrawn in place on a terminal, every 10% otherwise).
class ProgressBar {
 public:
  explicit ProgressBar(int total) : total_(total), tty_(isatty(2)) {}
  void update(int done) {
    const int percent = total_ > 0 ? 100 * done / total_ : 100;
    if (!tty_ && percent / 10 == last_ / 10 && done != total_) return;
    last_ = percent;
    constexpr int kWidth = 30;
    const int filled = total_ > 0 ? kWidth * done / total_ : kWidth;
    std::fprintf(stderr, "%svideo [%s%s] %d/%d frames%s", tty_ ? "\r" : "",
                 std::string(filled, '#').c_str(), std::string(kWidth - filled, '.').c_str(), done,
                 total_, tty_ && done != total_ ? "" : "\n");
    std::fflush(stderr);
  }

 private:
  int total_, last_ = -100;
  bool tty_;
};

int runVideo(const VideoCommand& c) {
  // Parse and validate.
  if (std::filesystem::path(c.out).extension() != ".mp4") {
    throw core::InputError(c.out, "--out must be an .mp4 file");
  }
  if (!(c.fps >= 1 && c.fps <= 240)) throw core::InputError("--fps must be in [1, 240]");
  if (c.frames_per_step < 1 || c.frames_per_step > 100) {
    throw core::InputError("--frames-per-step must be in [1, 100]");
  }
  if (!(c.hold >= 0 && c.hold <= 60)) throw core::InputError("--hold must be in [0, 60] s");
  if (!(c.length >= 0 && c.length <= 3600)) {
    throw core::InputError("--length must be in [0, 3600] s");
  }
  if (!std::isfinite(c.orbit_deg)) throw core::InputError("--orbit must be a number");
  const viz::ViewOptions base_view = viz::viewOptions(c.view);
  viz::ViewOptions view = base_view;  // per augmentation: base_view with its arrow scales
  const pipeline::RunData data = pipeline::loadRunData(c.view.source);
  const augment::Scene& scene = data.resources->scene;
  std::vector<const augment::AugmentationResult*> augs;
  if (c.all) {
    for (const augment::AugmentationResult& r : data.run.augmentations) augs.push_back(&r);
  } else {
    augs.push_back(&pipeline::augmentationNamed(data, c.augmentation));
  }
  int steps = 0;
  for (const augment::AugmentationResult* r : augs) {
    pipeline::resolveStep(*r, "last");  // throws for a missing trace
    steps += static_cast<int>(r->trace.steps.size());
  }
  const int hold_frames = static_cast<int>(std::lround(c.hold * c.fps));
  int per_step = c.frames_per_step;
  if (c.length > 0) {
    const int budget =
        static_cast<int>(std::lround(c.length * c.fps)) - hold_frames * int(augs.size());
    if (budget < steps) {
      throw core::InputError("--length " + std::to_string(c.length) + " s at " +
                             std::to_string(c.fps) + " fps leaves fewer frames than the " +
                             std::to_string(steps) + " steps (shorten --hold or raise --fps)");
    }
    per_step = budget / steps;
  }
  const int total = steps * per_step + hold_frames * static_cast<int>(augs.size());
  const render::Camera first_camera = viz::viewCamera(c.view, scene);

  // Compute and write, frame by frame.
  const auto start = std::chrono::steady_clock::now();
  viz::OffscreenSession session(scene, c.view);
  render::Renderer& renderer = session.renderer();
  viz::FrameScene frame_scene(data);
  render::VideoWriter writer(c.out, c.fps, cv::Size(first_camera.width(), first_camera.height()));
  render::VideoQueue encoder(writer);  // encodes on its own thread while the next frame renders
  ProgressBar bar(total);
  int frame = 0;
  double render_seconds = 0;
  int rendered = 0;
  auto emit = [&](const augment::AugmentationResult& r, int step,
                  std::optional<augment::RigidTransform> X, const std::string& note) {
    viz::FigureRequest request;
    request.layout = viz::Layout::kStep;
    request.augmentation = r.index;
    request.steps = {step};
    request.X = X;
    request.view = view;
    request.scale = c.view.scale;
    const double azimuth = total > 1 ? c.orbit_deg * M_PI / 180 * frame / (total - 1) : 0;
    request.camera = viz::viewCamera(c.view, scene, 1, azimuth);
    request.subtitle = note;
    const auto t0 = std::chrono::steady_clock::now();
    const viz::Figure figure = viz::renderFigure(data, frame_scene, renderer, request);
    render_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ++rendered;
    encoder.push(figure.image);
    bar.update(++frame);
    return figure.image;
  };
  for (const augment::AugmentationResult* r : augs) {
    // One arrow scale per augmentation (its longest arrow over all steps), so arrow lengths
    // compare across frames instead of every frame being normalized to its own longest arrow.
    std::vector<int> all_steps(r->trace.steps.size());
    std::iota(all_steps.begin(), all_steps.end(), 0);
    view = viz::withArrowScales(base_view,
                                viz::sharedArrowScales(frame_scene, *r, all_steps, {base_view}));
    augment::RigidTransform previous;
    const int n = static_cast<int>(r->trace.steps.size());
    for (int s = 0; s < n; ++s) {
      const augment::RigidTransform& X = r->trace.steps[s].X;
      for (int f = 0; f < per_step; ++f) {
        const double t = double(f + 1) / per_step;
        emit(*r, s,
             f + 1 == per_step ? std::nullopt : std::optional(augment::interpolate(previous, X, t)),
             "");
      }
      previous = X;
    }
    // Hold on the result: re-rendered only when the camera moves.
    cv::Mat last;
    for (int h = 0; h < hold_frames; ++h) {
      if (last.empty() || c.orbit_deg != 0) {
        last = emit(*r, n - 1, std::nullopt, "(final)");
      } else {
        encoder.push(last);
        bar.update(++frame);
      }
    }
  }
  encoder.close();
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf(
      "wrote %s: %d frames %dx%d at %.0f fps (%s), %d steps; %.2f s (rendering %.2f s, encoding "
      "%.2f s beside it, %.1f ms per rendered frame)\n",
      c.out.c_str(), writer.frames(), first_camera.width(), first_camera.height(), c.fps,
      writer.codec().c_str(), steps, seconds, render_seconds, encoder.encodeSeconds(),
      1e3 * render_seconds / std::max(1, rendered));
  return 0;
}

}  // namespace

Runner setupVideo(CLI::App& sub) {
  auto c = std::make_shared<VideoCommand>();
  addViewOptions(sub, c->view);
  sub.add_option("--aug", c->augmentation,
                 "Augmentation: an index, or accepted / rejected (the first such; default 0)");
  sub.add_flag("--all", c->all, "Every augmentation of the run, in sequence");
  sub.add_option("--fps", c->fps, "Frames per second (default 30)");
  sub.add_option("--frames-per-step", c->frames_per_step,
                 "Frames per trace step (in-betweens interpolate the transform; default 1)");
  sub.add_option("--hold", c->hold, "Seconds to hold on each final result (default 2)");
  sub.add_option("--length", c->length,
                 "Target length in seconds: sets the frames per step (overrides "
                 "--frames-per-step)");
  sub.add_option("--orbit", c->orbit_deg,
                 "Orbit the camera by this many degrees of azimuth over the video");
  sub.add_option("--out", c->out, "Output MP4")->required();
  return [c] { return runVideo(*c); };
}

}  // namespace cli
