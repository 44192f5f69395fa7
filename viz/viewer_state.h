// ViewerState: what `augscope view` shows (augmentation, trace step, recording state, arrow groups,
// ghosts, SDF slice, robot, camera) and how keys and mouse drags change it. Pure logic, no window:
// cmd_view.cpp owns the HighGUI loop and draws what this state describes with renderFigure.
//
// Key codes are those of cv::waitKeyEx. HighGUI backends differ: GTK reports the X keysym with the
// modifier state in the bits above 16 (so 'S' and Ctrl-S are distinct); Qt reports printable keys
// as lower-case ASCII without modifiers (Shift-s is 's', Ctrl-combinations never arrive) and other
// keys as X keysyms. Every action therefore has a key that works on both (F12 saves a screenshot).
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "pipeline/run_data.h"
#include "render/camera.h"
#include "viz/contribution_arrows.h"
#include "viz/frame_scene.h"

namespace viz {

// An orbit camera about a target point: the mouse orbits (azimuth, elevation), pans (moves the
// target in the image plane) and zooms (distance).
struct OrbitCamera {
  Eigen::Vector3d target = Eigen::Vector3d::Zero(), up = Eigen::Vector3d::UnitZ();
  double azimuth = 0, elevation = 0, distance = 1;  // radians, radians, metres
  double fov_y_deg = 45;
  int width = 1280, height = 720;

  // The camera of `camera` re-expressed as an orbit about target.
  static OrbitCamera about(const render::Camera& camera, const Eigen::Vector3d& target,
                           const Eigen::Vector3d& up, double fov_y_deg);
  render::Camera camera() const;
  void rotate(double dx_px, double dy_px);  // a drag of (dx, dy) pixels
  void pan(double dx_px, double dy_px);     // the scene follows the pointer at the target's depth
  void zoom(double notches);                // > 0: closer, by 10% per notch
};

enum class ViewerAction { kNone, kRedraw, kScreenshot, kToggleRecording, kQuit };

struct ViewerState {
  explicit ViewerState(const pipeline::RunData& data);

  const pipeline::RunData* data;
  std::vector<int> traced;  // indices of the augmentations with a trace (the ones n/p visit)
  int aug_pos = 0;          // into traced
  int step = 0;
  bool playing = false;
  int speed_index = 3;                                                              // into kSpeeds
  static constexpr std::array<double, 8> kSpeeds = {0.5, 1, 2, 5, 10, 20, 30, 60};  // steps/s
  std::array<bool, kArrowGroupCount> groups{};
  ViewOptions view;  // everything else from the command line; groups/sdf/robot_state are derived
  SdfSlice::Mode sdf_mode = SdfSlice::Mode::kOff;
  int sdf_axis = 2;  // kFixed: the slice's normal (a world axis) and its offset along it
  double sdf_offset = 0;
  int robot_state = 0;  // 0 .. states - 1
  int preset = 0;       // index into the scene's camera presets
  OrbitCamera camera;
  bool camera_moved = false;  // differs from the preset
  std::string note;           // the last action's feedback for the status line

  const augment::AugmentationResult& aug() const;
  int lastStep() const { return static_cast<int>(aug().trace.steps.size()) - 1; }
  int states() const { return static_cast<int>(data->original.states.size()); }
  double stepsPerSecond() const { return kSpeeds[speed_index]; }
  // The options for renderFigure.
  ViewOptions viewOptions() const;
  // Shows augmentation `index` (must have a trace), keeping the step where it exists.
  void selectAugmentation(int index);
  void selectPreset(int index);
  // Playing: one step on; stops at the last step. Returns whether the step changed.
  bool advance();
  // Where the automatic slice would be at this step (z two rope radii below the rope point nearest
  // the environment), the starting height when an automatic slice is first moved.
  double autoSliceHeight() const;
};

// Applies a waitKeyEx code. Unknown keys are kNone.
ViewerAction handleKey(ViewerState& s, int key);

}  // namespace viz
