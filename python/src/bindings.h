// The parts of the module, one function per file that registers its classes and functions.
#pragma once

#include <pybind11/pybind11.h>

#include <memory>

#include "pipeline/augment_pipeline.h"
#include "pipeline/rope_fitting.h"

namespace augscope_python {

// A loaded scene: what every call on a Scene shares (Python: augscope.Scene wraps it).
struct NativeScene {
  std::shared_ptr<const pipeline::SceneResources> resources;
  // fit_cloud's, made with the scene: it reads the gripper link meshes once, not every frame.
  std::shared_ptr<const pipeline::CloudFitter> cloud_fitter;
};

void bindScene(pybind11::module_& m);     // scene_binding.cpp: Scene.load, augment, sdf
void bindFit(pybind11::module_& m);       // fit_binding.cpp: fit_rope, fit_cloud (after bindScene)
void bindRender(pybind11::module_& m);    // render_binding.cpp: render, render_png, read_image
void bindEvaluate(pybind11::module_& m);  // evaluate_binding.cpp: evaluate

}  // namespace augscope_python
