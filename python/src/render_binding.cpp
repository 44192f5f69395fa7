// Rendering: the figures of `augscope render` (viz/figures.h) as numpy images or PNG bytes. The
// options are the command's, with the same names and defaults, and are validated by the same
// functions, so `render(run, layout="objectives")` is the image `augscope render RUN --layout
// objectives --out F.png` writes (render_png returns exactly that file's bytes, provenance
// included). OSMesa calls are serialized by one mutex; the GIL is released while drawing.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <mutex>
#include <opencv2/imgproc.hpp>
#include <regex>

#include "bindings.h"
#include "core/input_error.h"
#include "render/image_compare.h"
#include "render/image_io.h"
#include "render/png_codec.h"
#include "render/renderer.h"
#include "viz/figure_settings.h"
#include "viz/figures.h"
#include "viz/offscreen_session.h"
#include "viz/view_settings.h"

namespace py = pybind11;

namespace augscope_python {
namespace {

// render()'s keywords: the plain settings structs the command line fills too.
struct RenderArgs {
  viz::ViewSettings view;
  viz::FigureSettings figure;
};

struct Rendered {
  cv::Mat image;  // BGRA
  render::Provenance provenance;
};

std::mutex& glMutex() {
  static std::mutex mutex;
  return mutex;
}

// The compute part of `augscope render` (cli/cmd_render.cpp), for the colour image only.
Rendered renderRun(const RenderArgs& c) {
  const viz::Layout layout = viz::figureLayout(c.figure);
  if (layout == viz::Layout::kCompare) {
    throw core::InputError(
        "the compare layout is augscope render's (with another run); render() draws one run");
  }
  const viz::ViewOptions view =
      viz::viewOptions(c.view, layout == viz::Layout::kObjectives ? "auto" : "off");
  const pipeline::RunData data = pipeline::loadRunData(c.view.source);
  const augment::Scene& scene = data.resources->scene;
  const viz::FigureRequest request = viz::figureRequest(data, c.figure, c.view, view);
  const std::lock_guard<std::mutex> lock(glMutex());
  viz::OffscreenSession session(scene, c.view);
  render::Renderer& renderer = session.renderer();
  viz::FrameScene frame_scene(data);
  Rendered out;
  out.image = viz::renderFigure(data, frame_scene, renderer, request).image;
  out.provenance = viz::figureProvenance(data, request, viz::cameraName(c.view, scene));
  return out;
}

// The message with the command line's option names (--sdf-range) as render()'s keywords
// (sdf_range): the checks are the command line's, shared through viz/view_settings.h.
std::string pythonicMessage(const std::string& message) {
  static const std::regex option(R"((^|[\s('"])--([a-z][a-z0-9]*(-[a-z0-9]+)*))");
  std::string out;
  auto last = message.cbegin();
  for (std::sregex_iterator it(message.begin(), message.end(), option), end; it != end; ++it) {
    out.append(last, message.cbegin() + it->position());
    out += (*it)[1].str();
    std::string name = (*it)[2].str();
    std::replace(name.begin(), name.end(), '-', '_');
    out += name;
    last = message.cbegin() + it->position() + it->length();
  }
  out.append(last, message.cend());
  return out;
}

Rendered renderWithoutGil(const RenderArgs& args) {
  py::gil_scoped_release release;
  try {
    return renderRun(args);
  } catch (const core::InputError& e) {
    throw core::InputError(pythonicMessage(e.what()));
  }
}

// BGRA -> an HxWx3 RGB (or HxWx4 RGBA) numpy array, converted straight into its buffer.
py::array_t<std::uint8_t> toNumpy(const cv::Mat& bgra, bool alpha) {
  const int channels = alpha ? 4 : 3;
  py::array_t<std::uint8_t> out(std::vector<py::ssize_t>{bgra.rows, bgra.cols, channels});
  cv::Mat view(bgra.rows, bgra.cols, CV_8UC(channels), out.mutable_data());
  cv::cvtColor(bgra, view, alpha ? cv::COLOR_BGRA2RGBA : cv::COLOR_BGRA2RGB);
  return out;
}

RenderArgs renderArgs(const py::kwargs& kwargs) {
  RenderArgs a;
  viz::ViewSettings& v = a.view;
  for (const auto& [key_handle, value] : kwargs) {
    const std::string key = py::str(key_handle);
    if (value.is_none()) continue;
    if (key == "run")
      v.source.run = py::str(value);
    else if (key == "scene")
      v.source.scene = py::str(value);
    else if (key == "example")
      v.source.example = py::str(value);
    else if (key == "cache")
      v.source.cache = py::str(value);
    else if (key == "layout")
      a.figure.layout = value.cast<std::string>();
    else if (key == "aug")
      a.figure.augmentation = py::str(value);
    else if (key == "step")
      a.figure.step = py::str(value);
    else if (key == "steps")
      a.figure.steps = value.cast<std::string>();
    else if (key == "max")
      a.figure.max = value.cast<int>();
    else if (key == "camera")
      v.camera = value.cast<std::string>();
    else if (key == "azimuth")
      v.azimuth_deg = value.cast<double>();
    else if (key == "elevation")
      v.elevation_deg = value.cast<double>();
    else if (key == "distance")
      v.distance = value.cast<double>();
    else if (key == "size")
      v.size = value.cast<std::string>();
    else if (key == "scale")
      v.scale = value.cast<double>();
    else if (key == "transparent")
      v.transparent = value.cast<bool>();
    else if (key == "samples")
      v.samples = value.cast<int>();
    else if (key == "fxaa")
      v.no_fxaa = !value.cast<bool>();
    else if (key == "objectives")
      v.objectives = value.cast<std::string>();
    else if (key == "sdf_slice")
      v.sdf_slice = value.cast<std::string>();
    else if (key == "sdf_range")
      v.sdf_range = value.cast<double>();
    else if (key == "rope")
      v.no_rope = !value.cast<bool>();
    else if (key == "robot")
      v.no_robot = !value.cast<bool>();
    else if (key == "original")
      v.no_original = !value.cast<bool>();
    else if (key == "target")
      v.no_target = !value.cast<bool>();
    else if (key == "workspace")
      v.no_workspace = !value.cast<bool>();
    else if (key == "contacts")
      v.contacts = value.cast<bool>();
    else if (key == "cloud")
      v.cloud = value.cast<bool>();
    else if (key == "xray")
      v.no_xray = !value.cast<bool>();
    else if (key == "arrows_depth_tested")
      v.arrows_depth_tested = value.cast<bool>();
    else if (key == "robot_state")
      v.robot_state = value.cast<int>();
    else if (key == "arrow_length")
      v.arrow_length = value.cast<double>();
    else if (key == "arrow_scale")
      v.arrow_scale = value.cast<std::string>();
    else if (key == "inset")
      v.inset = value.cast<std::string>();
    else
      throw py::type_error("render() got an unexpected keyword argument '" + key + "'");
  }
  if (v.source.run.empty()) throw py::type_error("render() needs run=");
  return a;
}

}  // namespace

void bindRender(py::module_& m) {
  m.def(
      "render",
      [](const py::kwargs& kwargs) {
        const RenderArgs args = renderArgs(kwargs);
        const Rendered r = renderWithoutGil(args);
        return toNumpy(r.image, args.view.transparent);
      },
      "The figure as an HxWx3 RGB uint8 array (HxWx4 RGBA with transparent=True)");
  m.def(
      "render_png",
      [](const py::kwargs& kwargs) {
        const RenderArgs args = renderArgs(kwargs);
        std::vector<unsigned char> png;
        {
          const Rendered r = renderWithoutGil(args);
          py::gil_scoped_release release;
          png = render::addPngText(render::encodePng(r.image), r.provenance);
        }
        return py::bytes(reinterpret_cast<const char*>(png.data()), png.size());
      },
      "The figure as the PNG bytes `augscope render --out F.png` writes (with provenance)");
  m.def(
      "read_image",
      [](const std::string& path) {
        cv::Mat image;
        {
          py::gil_scoped_release release;
          image = render::readImageForCompare(path);
        }
        cv::Mat bgra;
        if (image.channels() == 1)
          cv::cvtColor(image, bgra, cv::COLOR_GRAY2BGRA);
        else if (image.channels() == 3)
          cv::cvtColor(image, bgra, cv::COLOR_BGR2BGRA);
        else
          bgra = image;
        return toNumpy(bgra, false);
      },
      py::arg("path"), "An 8-bit image file as an HxWx3 RGB uint8 array");
}

}  // namespace augscope_python
