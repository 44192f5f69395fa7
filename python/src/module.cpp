// augscope._augscope: the compiled half of the Python package (the pure-Python half is
// python/augscope/). It runs the same code as the `augscope` command line (pipeline/ and viz/, the
// same figures), releases the GIL during every heavy call, writes results straight into numpy
// buffers, and turns core::InputError into augscope.core::InputError (a ValueError) with the CLI's
// one-line message; other C++ exceptions become RuntimeError with their message.
#include <pybind11/pybind11.h>

#include "augscope_version.h"
#include "bindings.h"
#include "core/input_error.h"

PYBIND11_MODULE(_augscope, m) {
  m.doc() = "augscope: optimization-based rope-data augmentation (compiled core)";
  m.attr("__version__") = AUGSCOPE_VERSION;
  pybind11::register_exception<core::InputError>(m, "InputError", PyExc_ValueError);
  augscope_python::bindScene(m);
  augscope_python::bindFit(m);
  augscope_python::bindRender(m);
  augscope_python::bindEvaluate(m);
}
