// FrameScene: the adapter from an augmentation run to render/ layers. It owns the layers of one
// view (environment and robot meshes built once; rope, grippers, ghosts, arrows and the SDF slice
// rebuilt per frame) and shows one step of one augmentation, or an augmentation's final result, or
// the original example. It knows the method's data; the layers only see arrays.
//
// What a step shows: the rope of every state moved by the step's transform X (dark to light blue
// by state), the grippers at the moved rope ends, the robot at the joints of one state (recorded
// joints, translucent, before IK has run; the IK solution from the IK step on; links within the
// scene's collision margin of the environment in red), the original rope
// as a translucent ghost, the target X_target as a fainter one, the workspace box, the SDF slice
// and the contribution arrows (contribution_arrows.h), all scaled by one factor per frame.
// Rope segments that the acceptance check would call newly penetrating (exact_check.h, on the
// exact geometry) are drawn red over everything, for the final result and the steps from IK on.
// With `contacts`, the contact points of the shown rope (filled dots) and of the original (hollow
// rings) are marked with their support normals (contact_marks.h); a contact the original point did
// not have is pink, and a rope point that lost its original contact is a red dot (the occupancy
// arrows' repel and attract colours). With `cloud`, a recording fitted by fit-rope shows its depth
// clouds and the spans the fit bridged (cloud_layers.h).
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "augment/exact_check.h"
#include "augment/se3.h"
#include "pipeline/run_data.h"
#include "render/camera.h"
#include "render/colormap.h"
#include "render/layer.h"
#include "viz/contact_marks.h"
#include "viz/contribution_arrows.h"
#include "viz/inset_view.h"

namespace viz {

// A signed-distance slice: a plane normal to world axis `axis` at `offset`, or automatic (a
// horizontal plane two rope radii below the moved rope point closest to the environment).
struct SdfSlice {
  enum class Mode { kOff, kAuto, kFixed } mode = Mode::kAuto;
  int axis = 1;
  double offset = 0;
  double range = 0.1;  // the colormap spans [-range, range] metres
};
// "off", "auto", or "x=0.1" / "y=0.7" / "z=0.3". Throws core::InputError otherwise.
SdfSlice parseSdfSlice(const std::string& text);

struct ViewOptions {
  bool rope = true;
  bool robot = true;
  bool grippers = true;
  bool original_ghost = true;
  bool target_ghost = true;
  bool workspace = true;
  bool arrows_on_top = true;  // arrows drawn over everything (points inside a mesh show theirs)
  bool contacts = false;      // contact points and support normals (shown rope and original)
  bool cloud = false;         // a fitted recording's depth clouds and occluded spans
  bool xray = true;           // the rope shows through what hides it (render/layer.h xray_alpha)
  SdfSlice sdf;
  std::vector<ArrowGroup> groups;  // arrows to draw
  int robot_state = -1;            // whose joints the robot shows; negative counts from the end
  float robot_alpha = 1.0f;        // after IK (before it the robot is drawn at 0.4 of this)
  ArrowScales arrow_scales{0,
                           0};  // metres per unit by kind; 0: longest of the frame = arrow_length
  double arrow_length = 0.12;
  InsetView inset = InsetView::kOff;  // the step and objectives layouts' orthographic inset
};

inline constexpr float kXrayAlpha = 0.3f;  // the hidden rope: see-through, its depth still read
inline const Eigen::Vector3f kCollisionColor{0.85f, 0.1f, 0.1f};  // colliding links and segments
inline const Eigen::Vector3f kOriginalContactColor{0.25f, 0.25f, 0.28f};
// As the occupancy arrows: attract (a lost contact) and repel (a new one).
inline const Eigen::Vector3f kLostContactColor{0.839f, 0.153f, 0.157f};
inline const Eigen::Vector3f kGainedContactColor{1.0f, 0.596f, 0.588f};
// A fitted recording's spans with no cloud point near, which the fit bridged (as fit-rope's
// figure).
inline const Eigen::Vector3f kOccludedColor{1.0f, 0.55f, 0.0f};
inline const Eigen::Vector3f kCloudColor{0.35f, 0.35f, 0.38f};

// What a frame marked, for legends and titles.
struct FrameMarks {
  std::vector<ContactMark> contacts;           // of the shown rope (with ViewOptions::contacts)
  std::vector<ContactMark> original_contacts;  // of the original (contacts and its ghost shown)
  std::vector<Eigen::Vector3d> lost;  // shown rope points whose original point was in contact
  std::vector<augment::TubePenetration> penetrations;  // of the shown rope, deepest first
  int cloud_points = 0;                                // with ViewOptions::cloud
  bool occluded = false;                               // an occluded span was drawn
};

// What a frame shows. aug == nullptr: the original example. step < 0: the augmentation's final
// result (its augmented example; works without a trace and for the Gaussian baseline).
struct FrameContent {
  const augment::AugmentationResult* aug = nullptr;
  int step = -1;
  std::optional<augment::RigidTransform> X;  // overrides the step's transform (video in-betweens)
};

class FrameScene {
 public:
  explicit FrameScene(const pipeline::RunData& data);
  ~FrameScene();
  FrameScene(const FrameScene&) = delete;
  FrameScene& operator=(const FrameScene&) = delete;

  // Rebuilds the per-frame layers.
  void show(const FrameContent& content, const ViewOptions& options);
  // The environment's layers first (scene order), then the robot's links, then the per-frame ones.
  std::vector<render::Layer*> layers() const;

  // After show(): the arrows drawn and their scale (metres per unit), the SDF colormap if a slice
  // is shown, and the transform used.
  const std::vector<Arrow>& arrows() const { return arrows_; }
  const ArrowScales& arrowScales() const { return arrow_scales_; }
  std::optional<render::Colormap> sdfColormap() const;
  const augment::RigidTransform& transform() const { return X_; }
  const FrameMarks& marks() const { return marks_; }
  // The orthographic inset's camera for this frame's rope (inset_view.h).
  InsetCamera insetCamera(InsetView view, const render::Camera& main, int width, int height) const;

  // The arrows a content would show (for a figure-wide scale across panels).
  std::vector<Arrow> arrowsFor(const FrameContent& content, const ViewOptions& options) const;

  // Mask ids (render/'s object-id mask): environment meshes 1..n in scene order, then these.
  static constexpr std::uint16_t kRopeId = 100, kGripperId = 101, kRobotId = 102, kArrowId = 103,
                                 kCloudId = 104;

 private:
  struct Layers;
  const pipeline::RunData& data_;
  std::unique_ptr<Layers> layers_;
  std::vector<Arrow> arrows_;
  ArrowScales arrow_scales_{1, 1};
  augment::RigidTransform X_;
  std::vector<std::vector<Eigen::Vector3d>> rope_;  // the shown rope, per state
  FrameMarks marks_;
};

// One arrow scale per kind over every arrow that the views draw at the steps of r, so arrow
// lengths compare across the panels of a figure or the frames of a video.
ArrowScales sharedArrowScales(const FrameScene& scene, const augment::AugmentationResult& r,
                              const std::vector<int>& steps, const std::vector<ViewOptions>& views);
// The view with the scales it leaves unset (≤ 0) taken from scales.
ViewOptions withArrowScales(ViewOptions view, const ArrowScales& scales);

}  // namespace viz
