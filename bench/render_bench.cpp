// Renderer timings at 1280x720 at the default settings (one sample, FXAA) and with 4x MSAA: a frame
// of the bundled engine bay (environment meshes, rope tubes, robot visuals, arrows, workspace box,
// SDF heatmap) and the floor (clear + resolve + readback only). Each benchmark reports median_ms
// over its iterations; the frame benchmark also reports the floor's median and the ratio frame /
// floor. BM_RenderCostPerLayer prints what each layer costs; BM_VideoEncodeFrame times the MP4
// writer on rendered frames.
#include <benchmark/benchmark.h>

#include <unistd.h>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <memory>
#include <string>

#include "augment/mesh.h"
#include "augment/robot.h"
#include "augment/scene.h"
#include "bench/wall_timing.h"
#include "render/colormap.h"
#include "render/image_compare.h"
#include "render/layers.h"
#include "render/renderer.h"
#include "render/video_writer.h"

namespace {

struct BenchScene {
  std::unique_ptr<render::GlContext> context;
  std::unique_ptr<render::Renderer> renderer;
  std::vector<std::unique_ptr<render::Layer>> layers;
  std::vector<render::Layer*> list;
  render::Camera camera;
  int triangles = 0;
  int static_layers = 0;  // the first ones: environment and robot
};

render::Points rope(int n, double y, double z_lift) {
  render::Points out;
  for (int i = 0; i < n; ++i) {
    const double x = -0.36 + 0.72 * i / (n - 1);
    const double over = std::max(0.0, std::abs(x) - 0.17);
    out.emplace_back(x, y, 0.41 + z_lift - 1.3 * over * over - 0.25 * over);
  }
  return out;
}

BenchScene& scene() {
  static BenchScene s = [] {
    BenchScene b;
    const augment::Scene sc =
        augment::loadScene(std::string(AUGSCOPE_SOURCE_DIR) + "/scenes/engine_bay.json");
    b.context = render::createOsmesaContext();
    b.renderer = std::make_unique<render::Renderer>(*b.context);
    // "side" shows the bay, rope, arrows and the robot; "front" looks through the robot torso.
    const augment::CameraPreset* p = sc.camera("side");
    b.camera = render::Camera::lookAt(p->eye, p->target, p->up, p->fov_y_deg, 1280, 720);
    for (const augment::EnvironmentMesh& m : sc.environment) {
      b.layers.push_back(
          std::make_unique<render::MeshLayer>(m.name, m.mesh.vertices, m.mesh.triangles, m.color));
    }
    const augment::RobotModel robot = augment::RobotModel::load(sc.robot);
    for (const auto& [visual, X_WG] : robot.visuals(robot.homeJoints())) {
      if (visual.kind != augment::VisualGeometry::Kind::kMesh) continue;
      const augment::TriangleMesh mesh = augment::loadMesh(visual.mesh);
      render::Points v;
      for (const Eigen::Vector3d& q : mesh.vertices) v.push_back(q.cwiseProduct(visual.size));
      auto layer =
          std::make_unique<render::MeshLayer>(visual.link, v, mesh.triangles, sc.colors.robot);
      layer->X_WL = X_WG;
      b.layers.push_back(std::move(layer));
    }
    b.static_layers = static_cast<int>(b.layers.size());
    const render::Points r0 = rope(sc.rope.points, 0.72, 0.0),
                         r1 = rope(sc.rope.points, 0.62, 0.06);
    b.layers.push_back(std::make_unique<render::TubeLayer>(
        "rope", std::vector<render::Points>{r0, r1}, sc.rope.radius,
        render::Colors{sc.colors.rope_first, sc.colors.rope_last}));
    b.layers.push_back(
        std::make_unique<render::PointsLayer>("grippers", render::Points{r0.front(), r0.back()},
                                              0.022, render::Colors{sc.colors.gripper}));
    render::Points origins, vectors;
    render::Colors colors;
    for (const Eigen::Vector3d& q : r1) {
      origins.push_back(q);
      vectors.push_back(Eigen::Vector3d(0, -0.05, 0.05));
      colors.push_back(render::hexColor("#d62728"));
    }
    b.layers.push_back(std::make_unique<render::ArrowsLayer>("arrows", origins, vectors, colors));
    b.layers.push_back(std::make_unique<render::BoxWireframeLayer>(
        "workspace", sc.workspace.min, sc.workspace.max, Eigen::Vector3f(0.3f, 0.3f, 0.3f)));
    std::vector<double> values;
    for (int row = 0; row < 46; ++row) {
      for (int col = 0; col < 46; ++col)
        values.push_back(0.1 * std::sin(0.3 * row) * std::cos(0.2 * col));
    }
    auto heat = std::make_unique<render::HeatmapPlaneLayer>(
        "sdf", 2, 0.25, Eigen::Vector2d(-0.45, 0.3), Eigen::Vector2d(0.45, 1.2), 46, 46, values,
        render::Colormap{render::ColormapKind::kDiverging, -0.1, 0.1});
    heat->alpha = 0.55f;
    b.layers.push_back(std::move(heat));
    for (const auto& l : b.layers) {
      b.list.push_back(l.get());
      b.triangles += l->triangleCount();
    }
    return b;
  }();
  return s;
}

// The scene's rope tube, which the moving-rope benchmarks reshape.
render::TubeLayer* ropeTube(BenchScene& s) {
  for (auto& l : s.layers) {
    if (l->name() == "rope") return dynamic_cast<render::TubeLayer*>(l.get());
  }
  return nullptr;
}

using bench::medianMs;
using bench::timeMs;
using render::Frame;

std::vector<double> floorMs(BenchScene& s) {
  std::vector<double> ms;
  for (int i = 0; i < 15; ++i) ms.push_back(timeMs([&] { s.renderer->clearOnly(s.camera); }));
  return ms;
}

// f() with the renderer at `samples`, then back at the default.
template <typename F>
auto withSamples(BenchScene& s, int samples, F&& f) {
  const int before = s.renderer->settings().samples;
  s.renderer->settings().samples = samples;
  auto result = f();
  s.renderer->settings().samples = before;
  return result;
}

void BM_RenderFloor(benchmark::State& state) {
  BenchScene& s = scene();
  std::vector<double> ms;
  for (auto _ : state) {
    ms.push_back(timeMs([&] { benchmark::DoNotOptimize(s.renderer->clearOnly(s.camera)); }));
  }
  state.counters["median_ms"] = medianMs(ms);
}
BENCHMARK(BM_RenderFloor)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(1.0);

// The frame at the default settings (one sample, FXAA), against the floor at the same settings and
// the 4x multisample floor; its SSIM against the 4x multisample frame (the print quality) says what
// the speed costs in quality.
void BM_RenderFrame(benchmark::State& state) {
  BenchScene& s = scene();
  const Frame msaa = withSamples(s, 4, [&] { return s.renderer->render(s.camera, s.list); });
  const std::vector<double> floor_msaa = withSamples(s, 4, [&] { return floorMs(s); });
  s.renderer->render(s.camera, s.list);  // build GPU buffers outside the timing
  std::vector<double> ms;
  for (auto _ : state) {
    ms.push_back(timeMs([&] { benchmark::DoNotOptimize(s.renderer->render(s.camera, s.list)); }));
  }
  const std::vector<double> floor = floorMs(s);
  const Frame frame = s.renderer->render(s.camera, s.list);
  state.counters["median_ms"] = medianMs(ms);
  state.counters["floor_ms"] = medianMs(floor);
  state.counters["ratio"] = medianMs(ms) / medianMs(floor);
  state.counters["msaa_floor_ms"] = medianMs(floor_msaa);
  state.counters["ratio_to_msaa_floor"] = medianMs(ms) / medianMs(floor_msaa);
  state.counters["ssim_to_msaa"] = render::meanSsim(frame.color, msaa.color);
  state.counters["triangles"] = s.triangles;
}
BENCHMARK(BM_RenderFrame)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);

// The print quality: 4x multisampling.
void BM_RenderFrameMsaa4(benchmark::State& state) {
  BenchScene& s = scene();
  withSamples(s, 4, [&] {
    s.renderer->render(s.camera, s.list);
    std::vector<double> ms;
    for (auto _ : state) {
      ms.push_back(timeMs([&] { benchmark::DoNotOptimize(s.renderer->render(s.camera, s.list)); }));
    }
    state.counters["median_ms"] = medianMs(ms);
    return 0;
  });
}
BENCHMARK(BM_RenderFrameMsaa4)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(1.0);

// As FrameScene draws it: the environment and the robot cached as the background (render/layer.h).
void BM_RenderFrameCachedBackground(benchmark::State& state) {
  BenchScene& s = scene();
  for (int i = 0; i < s.static_layers; ++i) s.layers[i]->cacheable = true;
  s.renderer->render(s.camera, s.list);
  std::vector<double> ms;
  for (auto _ : state) {
    ms.push_back(timeMs([&] { benchmark::DoNotOptimize(s.renderer->render(s.camera, s.list)); }));
  }
  for (int i = 0; i < s.static_layers; ++i) s.layers[i]->cacheable = false;
  state.counters["median_ms"] = medianMs(ms);
  state.counters["ratio"] = medianMs(ms) / medianMs(floorMs(s));
}
BENCHMARK(BM_RenderFrameCachedBackground)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(1.0);

void BM_RenderFrameWithDepthAndMask(benchmark::State& state) {
  BenchScene& s = scene();
  std::vector<double> ms;
  for (auto _ : state) {
    ms.push_back(timeMs([&] {
      benchmark::DoNotOptimize(
          s.renderer->render(s.camera, s.list, render::kColor | render::kDepth | render::kMask));
    }));
  }
  state.counters["median_ms"] = medianMs(ms);
}
BENCHMARK(BM_RenderFrameWithDepthAndMask)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(1.0);

// The rope changes every video frame: rebuild its tube (CPU geometry + upload) and render.
void BM_RenderFrameRebuildingRope(benchmark::State& state) {
  BenchScene& s = scene();
  render::TubeLayer* tube = ropeTube(s);
  std::vector<double> ms;
  int frame = 0;
  for (auto _ : state) {
    ms.push_back(timeMs([&] {
      tube->setPolylines({rope(25, 0.72, 0.001 * (frame % 10)), rope(25, 0.62, 0.06)});
      benchmark::DoNotOptimize(s.renderer->render(s.camera, s.list));
    }));
    ++frame;
  }
  state.counters["median_ms"] = medianMs(ms);
}
BENCHMARK(BM_RenderFrameRebuildingRope)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(1.0);

}  // namespace

namespace {

// Process CPU milliseconds of f (with LP_NUM_THREADS=0 llvmpipe rasterizes on the calling
// thread, so this is the frame's whole cost even on a loaded machine).
template <typename F>
double cpuMs(F&& f) {
  const std::clock_t c0 = std::clock();
  f();
  return 1000.0 * static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
}

}  // namespace

namespace {

// The same frame without FXAA (to see what the smoothing pass costs).
void BM_RenderFrameNoFxaa(benchmark::State& state) {
  BenchScene& s = scene();
  s.renderer->settings().fxaa = false;
  std::vector<double> ms, cpu;
  for (auto _ : state) {
    ms.push_back(
        timeMs([&] { cpu.push_back(cpuMs([&] { s.renderer->render(s.camera, s.list); })); }));
  }
  s.renderer->settings().fxaa = true;
  state.counters["median_ms"] = medianMs(ms);
  state.counters["cpu_ms"] = medianMs(cpu);
}
BENCHMARK(BM_RenderFrameNoFxaa)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(1.0);

}  // namespace
namespace {

// What each layer of the frame costs: the frame's median without it, subtracted from the whole
// (one sample, no FXAA), printed per layer with its triangle count.
void BM_RenderCostPerLayer(benchmark::State& state) {
  BenchScene& s = scene();
  s.renderer->settings().fxaa = false;
  auto median = [&] {
    std::vector<double> ms;
    for (int i = 0; i < 30; ++i)
      ms.push_back(timeMs([&] { s.renderer->render(s.camera, s.list); }));
    return medianMs(ms);
  };
  for (auto _ : state) {
    const double all = median();
    state.counters["all_ms"] = all;
    for (auto& l : s.layers) {
      l->enabled = false;
      std::printf("without %-20s saves %.2f ms (%d triangles)\n", l->name().c_str(), all - median(),
                  l->triangleCount());
      l->enabled = true;
    }
  }
  s.renderer->settings().fxaa = true;
}
BENCHMARK(BM_RenderCostPerLayer)->Iterations(1);

// Encoding a 1280x720 video of the frame with the rope moving (30 frames, rendered once): per
// frame, at the writer's default preset (0) and at x264's "medium" (1, FFmpeg's default, what
// OpenCV's writer used), with the render floor of the same run for the ratio.
void BM_VideoEncodeFrame(benchmark::State& state) {
  BenchScene& s = scene();
  render::TubeLayer* tube = ropeTube(s);
  std::vector<cv::Mat> frames;
  for (int i = 0; i < 30; ++i) {
    tube->setPolylines({rope(25, 0.72 - 0.004 * i, 0.002 * i), rope(25, 0.62, 0.06)});
    frames.push_back(s.renderer->render(s.camera, s.list).color.clone());
  }
  render::VideoEncoding encoding;
  if (state.range(0) == 1) encoding.preset = "medium";
  const std::filesystem::path path = std::filesystem::temp_directory_path() /
                                     ("augscope_bench_" + std::to_string(getpid()) + ".mp4");
  std::vector<double> ms;
  for (auto _ : state) {
    render::VideoWriter writer(path, 30, frames[0].size(), encoding);
    const double total = timeMs([&] {
      for (const cv::Mat& frame : frames) writer.write(frame);
      writer.close();
    });
    ms.push_back(total / frames.size());
  }
  std::filesystem::remove(path);
  state.counters["median_ms"] = medianMs(ms);
  state.counters["ratio_to_render_floor"] = medianMs(ms) / medianMs(floorMs(s));
}
BENCHMARK(BM_VideoEncodeFrame)
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(2.0);

}  // namespace
