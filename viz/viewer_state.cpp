#include "viz/viewer_state.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/input_error.h"

namespace viz {
namespace {

// X keysyms (GTK and Qt report them for non-printable keys).
constexpr int kKeyHome = 0xff50, kKeyLeft = 0xff51, kKeyUp = 0xff52, kKeyRight = 0xff53,
              kKeyDown = 0xff54, kKeyPageUp = 0xff55, kKeyPageDown = 0xff56, kKeyEnd = 0xff57,
              kKeyEscape = 0xff1b, kKeyF12 = 0xffc9, kKeyKpAdd = 0xffab, kKeyKpSubtract = 0xffad;
// GTK's modifier bits (GdkModifierType) above bit 16.
constexpr int kGtkControl = 1 << 2;

constexpr double kDeg = M_PI / 180;

}  // namespace

OrbitCamera OrbitCamera::about(const render::Camera& camera, const Eigen::Vector3d& target,
                               const Eigen::Vector3d& up, double fov_y_deg) {
  OrbitCamera o;
  o.target = target;
  o.up = up;
  o.fov_y_deg = fov_y_deg;
  o.width = camera.width();
  o.height = camera.height();
  const Eigen::Vector3d p = render::Camera::orbitParameters(camera.eye(), target, up);
  o.azimuth = p[0];
  o.elevation = p[1];
  o.distance = p[2];
  return o;
}

render::Camera OrbitCamera::camera() const {
  return render::Camera::orbit(target, azimuth, elevation, distance, up, fov_y_deg, width, height);
}

void OrbitCamera::rotate(double dx_px, double dy_px) {
  // Half a turn per window width; dragging right turns the scene right.
  const double per_px = M_PI / std::max(1, width);
  azimuth -= dx_px * per_px;
  elevation = std::clamp(elevation + dy_px * per_px, -89 * kDeg, 89 * kDeg);
}

void OrbitCamera::pan(double dx_px, double dy_px) {
  const render::Camera c = camera();
  const double metres_per_px = 2 * distance * std::tan(fov_y_deg * kDeg / 2) / height;
  const Eigen::Matrix3d R_WC = c.X_WC().linear();  // columns: image right, image down, forward
  target -= metres_per_px * (dx_px * R_WC.col(0) + dy_px * R_WC.col(1));
}

void OrbitCamera::zoom(double notches) {
  distance = std::clamp(distance * std::pow(0.9, notches), 0.05, 100.0);
}

ViewerState::ViewerState(const pipeline::RunData& d) : data(&d) {
  for (const augment::AugmentationResult& r : d.run.augmentations) {
    if (!r.trace.steps.empty()) traced.push_back(r.index);
  }
}

const augment::AugmentationResult& ViewerState::aug() const {
  return pipeline::augmentationAt(*data, traced.at(aug_pos));
}

ViewOptions ViewerState::viewOptions() const {
  ViewOptions v = view;
  v.groups.clear();
  for (int g = 0; g < kArrowGroupCount; ++g) {
    if (groups[g]) v.groups.push_back(static_cast<ArrowGroup>(g));
  }
  v.sdf.mode = sdf_mode;
  if (sdf_mode == SdfSlice::Mode::kFixed) {
    v.sdf.axis = sdf_axis;
    v.sdf.offset = sdf_offset;
  }
  v.robot_state = robot_state;
  return v;
}

void ViewerState::selectAugmentation(int index) {
  const auto it = std::find(traced.begin(), traced.end(), index);
  if (it == traced.end())
    throw core::InputError("augmentation " + std::to_string(index) +
                           " has no trace (run augment with --trace)");
  aug_pos = static_cast<int>(it - traced.begin());
  step = std::min(step, lastStep());
}

void ViewerState::selectPreset(int index) {
  const std::vector<augment::CameraPreset>& presets = data->resources->scene.cameras;
  preset = index;
  const augment::CameraPreset& p = presets.at(index);
  const render::Camera c =
      render::Camera::lookAt(p.eye, p.target, p.up, p.fov_y_deg, camera.width, camera.height);
  camera = OrbitCamera::about(c, p.target, p.up, p.fov_y_deg);
  camera_moved = false;
}

bool ViewerState::advance() {
  if (step >= lastStep()) {
    playing = false;
    return false;
  }
  ++step;
  if (step == lastStep()) playing = false;
  return true;
}

double ViewerState::autoSliceHeight() const {
  const augment::RigidTransform& X = aug().trace.steps.at(step).X;
  const double radius = data->resources->scene.rope.radius;
  double best = std::numeric_limits<double>::infinity(), z = 0;
  for (const augment::State& state : data->original.states) {
    for (const Eigen::Vector3d& p : state.rope) {
      const Eigen::Vector3d q = X.apply(p, data->run.centroid);
      const double d = data->resources->sdf.value(q);
      if (d < best) {
        best = d;
        z = q.z() - 2 * radius;
      }
    }
  }
  return z;
}

ViewerAction handleKey(ViewerState& s, int code) {
  if (code < 0) return ViewerAction::kNone;
  const int key = code & 0xffff;
  const bool control = (code >> 16) & kGtkControl;
  const int n = static_cast<int>(s.traced.size());
  s.note.clear();
  auto redraw = [] { return ViewerAction::kRedraw; };
  if (control) {
    if (key == 's' || key == 'S') return ViewerAction::kScreenshot;
    if (key == 'q' || key == 'w') return ViewerAction::kQuit;
    return ViewerAction::kNone;
  }
  switch (key) {
    case kKeyRight:
    case 'l':
      s.playing = false;
      s.step = std::min(s.step + 1, s.lastStep());
      return redraw();
    case kKeyLeft:
    case 'h':
      s.playing = false;
      s.step = std::max(s.step - 1, 0);
      return redraw();
    case kKeyHome:
    case 'g':
      s.playing = false;
      s.step = 0;
      return redraw();
    case kKeyEnd:
    case 'G':
      s.playing = false;
      s.step = s.lastStep();
      return redraw();
    case ' ':
      s.playing = !s.playing;
      if (s.playing && s.step >= s.lastStep()) s.step = 0;  // play again from the start
      return redraw();
    case '+':
    case '=':
    case kKeyKpAdd:
      s.speed_index = std::min(s.speed_index + 1, int(ViewerState::kSpeeds.size()) - 1);
      return redraw();
    case '-':
    case '_':
    case kKeyKpSubtract:
      s.speed_index = std::max(s.speed_index - 1, 0);
      return redraw();
    case 'n':
    case kKeyPageDown:
      s.aug_pos = (s.aug_pos + 1) % n;
      s.step = std::min(s.step, s.lastStep());
      return redraw();
    case 'p':
    case kKeyPageUp:
      s.aug_pos = (s.aug_pos + n - 1) % n;
      s.step = std::min(s.step, s.lastStep());
      return redraw();
    case ']':
      s.robot_state = std::min(s.robot_state + 1, s.states() - 1);
      return redraw();
    case '[':
      s.robot_state = std::max(s.robot_state - 1, 0);
      return redraw();
    case 'o':
      s.view.original_ghost = !s.view.original_ghost;
      return redraw();
    case 't':
      s.view.target_ghost = !s.view.target_ghost;
      return redraw();
    case 'r':
      s.view.robot = !s.view.robot;
      return redraw();
    case 'k':
      s.view.contacts = !s.view.contacts;
      s.note = s.view.contacts ? "contacts on" : "contacts off";
      return redraw();
    case 's':
      s.sdf_mode =
          s.sdf_mode == SdfSlice::Mode::kOff ? SdfSlice::Mode::kAuto : SdfSlice::Mode::kOff;
      return redraw();
    case 'w':
    case 'x':
      if (s.sdf_mode != SdfSlice::Mode::kFixed) {
        s.sdf_axis = 2;
        s.sdf_offset = s.autoSliceHeight();
      }
      s.sdf_mode = SdfSlice::Mode::kFixed;
      s.sdf_offset += key == 'w' ? 0.01 : -0.01;  // 1 cm along the slice's axis
      return redraw();
    case 'c': {
      const int presets = static_cast<int>(s.data->resources->scene.cameras.size());
      // A moved camera returns to its own preset first.
      s.selectPreset(s.camera_moved ? s.preset : (s.preset + 1) % presets);
      s.note = "camera " + s.data->resources->scene.cameras[s.preset].name;
      return redraw();
    }
    case kKeyUp:
      s.camera.zoom(1);
      s.camera_moved = true;
      return redraw();
    case kKeyDown:
      s.camera.zoom(-1);
      s.camera_moved = true;
      return redraw();
    case 'S':
    case kKeyF12:
      return ViewerAction::kScreenshot;
    case 'v':
      return ViewerAction::kToggleRecording;
    case 'q':
    case 27:
    case kKeyEscape:
      return ViewerAction::kQuit;
    default:
      if (key >= '1' && key < '1' + kArrowGroupCount) {
        const int g = key - '1';
        s.groups[g] = !s.groups[g];
        s.note = std::string(arrowGroupLabel(static_cast<ArrowGroup>(g))) +
                 (s.groups[g] ? " arrows on" : " arrows off");
        return redraw();
      }
      return ViewerAction::kNone;
  }
}

}  // namespace viz
