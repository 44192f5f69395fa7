// The parts of the module, one function per file that registers its classes and functions.
#pragma once

#include <pybind11/pybind11.h>

namespace augscope_python {

void bindScene(pybind11::module_& m);     // scene_binding.cpp: Scene.load, augment, sdf
void bindRender(pybind11::module_& m);    // render_binding.cpp: render, render_png, read_image
void bindEvaluate(pybind11::module_& m);  // evaluate_binding.cpp: evaluate

}  // namespace augscope_python
