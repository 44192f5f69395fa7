// evaluate: `augscope evaluate` in-process (viz/evaluate_runs.h): the same scoring, outputs and
// table text; the Python side reads the written evaluation.json back into a dict.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "bindings.h"
#include "viz/evaluate_runs.h"

namespace py = pybind11;

namespace augscope_python {

void bindEvaluate(py::module_& m) {
  m.def(
      "evaluate",
      [](std::vector<std::string> runs, std::string out, std::uint64_t seed, int bootstrap,
         int worst, int threads, std::string cache, bool include_rejected) {
        viz::EvaluateOptions o;
        o.runs = std::move(runs);
        o.out = std::move(out);
        o.seed = seed;
        o.bootstrap = bootstrap;
        o.worst = worst;
        o.threads = threads;
        o.cache = std::move(cache);
        o.include_rejected = include_rejected;
        py::gil_scoped_release release;
        return viz::evaluateRuns(o);
      },
      py::arg("runs"), py::arg("out"), py::arg("seed") = 0, py::arg("bootstrap") = 1000,
      py::arg("worst") = 10, py::arg("threads") = 0, py::arg("cache") = "",
      py::arg("include_rejected") = false,
      "Scores runs as `augscope evaluate` does, writes its outputs into out, returns its text.");
}

}  // namespace augscope_python
