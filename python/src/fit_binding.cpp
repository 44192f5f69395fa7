// fit-rope from Python: a raw recording (states whose rope is a depth camera's cloud) fitted as
// `augscope fit-rope` does, through the same pipeline/rope_fitting.h, and one cloud at a time for a
// live camera. Results are numpy arrays; the fitted recording comes as its JSON text, which
// Scene.augment takes as it is (python/augscope/__init__.py, RopeFits).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <filesystem>
#include <optional>

#include "bindings.h"
#include "core/input_error.h"
#include "pipeline/rope_fitting.h"

namespace py = pybind11;

namespace augscope_python {
namespace {

using Rows = py::array_t<double, py::array::c_style | py::array::forcecast>;

augment::Points pointsOf(const Rows& a, const std::string& what) {
  if (a.ndim() != 2 || a.shape(1) != 3) {
    throw core::InputError(what + " has shape " + std::string(py::str(a.attr("shape"))) +
                           ", expected (N, 3)");
  }
  augment::Points out(static_cast<size_t>(a.shape(0)));
  const double* p = a.data();
  for (size_t i = 0; i < out.size(); ++i) out[i] = {p[3 * i], p[3 * i + 1], p[3 * i + 2]};
  return out;
}

py::array_t<double> rowsOf(const augment::Points& points) {
  py::array_t<double> out(std::vector<py::ssize_t>{static_cast<py::ssize_t>(points.size()), 3});
  double* p = out.mutable_data();
  for (const Eigen::Vector3d& q : points) p = std::copy(q.data(), q.data() + 3, p);
  return out;
}

py::array_t<double> spansOf(const augment::RopeFitDiagnostics& d) {
  py::array_t<double> out(std::vector<py::ssize_t>{static_cast<py::ssize_t>(d.occluded.size()), 2});
  for (size_t i = 0; i < d.occluded.size(); ++i) {
    out.mutable_at(i, 0) = d.occluded[i].begin;
    out.mutable_at(i, 1) = d.occluded[i].end;
  }
  return out;
}

// One state's fit as a dict (the per-state fields of python/augscope RopeFits, unstacked).
py::dict stateDict(const augment::StateFit& s) {
  const augment::RopeFitDiagnostics& d = s.fit.diagnostics;
  py::dict out;
  out["rope"] = rowsOf(s.fit.rope);
  out["kept"] = rowsOf(s.filtered.points);
  out["raw_points"] = s.filtered.raw;
  out["cloud_points"] = d.cloud_points;
  out["residual_mean"] = d.residual_mean;
  out["residual_max"] = d.residual_max;
  out["coverage"] = d.coverage;
  out["stretch"] = d.stretch;
  out["walk_disagreement"] = d.walk_disagreement;
  out["from_prior"] = d.from_prior;
  out["occluded"] = spansOf(d);
  out["rejections"] = py::cast(s.rejections);
  return out;
}

}  // namespace

void bindFit(py::module_& m) {
  m.def(
      "fit_rope",
      [](const NativeScene& scene, const std::filesystem::path& raw_file, int threads,
         const std::filesystem::path& out) {
        namespace fs = std::filesystem;
        augment::RawRecording raw;
        std::vector<augment::StateFit> fits;
        std::string text;
        {
          py::gil_scoped_release release;
          raw = augment::loadRawRecording(raw_file, scene.resources->scene.rope.points);
          fits = pipeline::fitRawRecording(*scene.resources, raw, threads);
          // The scene and the raw recording as `fit-rope --out` names them: relative to the
          // output's folder, else absolute.
          const auto reference = [&](const fs::path& file) {
            const fs::path absolute = fs::absolute(file).lexically_normal();
            return out.empty() ? absolute
                               : absolute.lexically_relative(
                                     fs::absolute(out).lexically_normal().parent_path());
          };
          raw.example.scene = reference(scene.resources->scene.file);
          text = augment::fittedRecordingJson(raw, fits, reference(raw_file)).dump(1) + "\n";
        }
        py::list states;
        for (const augment::StateFit& s : fits) states.append(stateDict(s));
        py::dict d;
        d["states"] = states;
        d["cloud_names"] = py::cast(raw.cloud_names);
        d["recording_json"] = text;
        return d;
      },
      py::arg("scene"), py::arg("raw"), py::arg("threads"), py::arg("out"));
  m.def(
      "fit_cloud",
      [](const NativeScene& scene, const Rows& cloud, const Rows& grippers,
         const std::vector<double>& joints, const std::optional<Rows>& prior,
         const std::string& label) {
        const augment::Points points = pointsOf(cloud, label);
        const augment::Points held = pointsOf(grippers, label + " grippers");
        if (held.size() != 2)
          throw core::InputError(label + ": grippers has " + std::to_string(held.size()) +
                                 " rows, expected 2 (left, right)");
        std::optional<augment::Points> previous;
        if (prior) previous = pointsOf(*prior, label + " prior");
        augment::StateFit fit;
        {
          py::gil_scoped_release release;
          fit = scene.cloud_fitter->fit(points, {held[0], held[1]}, joints,
                                        previous ? &*previous : nullptr, label);
        }
        return stateDict(fit);
      },
      py::arg("scene"), py::arg("cloud"), py::arg("grippers"), py::arg("joints"), py::arg("prior"),
      py::arg("label"));
}

}  // namespace augscope_python
