// Scene: a loaded scene (meshes, SDF, robot) shared by every call, and the two heavy operations on
// it, augmentation and SDF queries. Augmentation goes through pipeline/augment_pipeline.h exactly
// as `augscope augment --scene` does (same validation, same seeds, same outputs with out=DIR); the
// results are written straight into freshly allocated numpy arrays.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <chrono>
#include <memory>

#include "bindings.h"
#include "core/input_error.h"
#include "pipeline/augment_pipeline.h"

namespace py = pybind11;

namespace augscope_python {
namespace {

struct AugmentArgs {
  int count = 25;
  std::uint64_t seed = 0;
  std::string method = "optimize";
  int attempts = 1;
  bool trace = false;
  std::string out;  // empty: write nothing
  int start = 0;    // the first augmentation index (a slice start..start+count-1 of a run)
};

augment::AugmentSettings settingsOf(const AugmentArgs& a) {
  pipeline::AugmentOptions o;
  o.count = a.count;
  o.seed = a.seed;
  o.method = a.method;
  o.attempts = a.attempts;
  o.no_trace = !a.trace;
  o.out = a.out.empty() ? "(memory)" : a.out;  // augmentSettings insists on an output
  return pipeline::augmentSettings(o);
}

template <class T>
py::array_t<T> newArray(std::vector<py::ssize_t> shape) {
  return py::array_t<T>(std::move(shape));
}

// The run as a dict of numpy arrays (see python/augscope/__init__.py, Augmentations).
py::dict resultDict(const augment::AugmentationRun& run) {
  const auto& augs = run.augmentations;
  const py::ssize_t n = static_cast<py::ssize_t>(augs.size());
  const augment::Example& first = augs.front().augmented;
  const py::ssize_t T = static_cast<py::ssize_t>(first.states.size());
  const py::ssize_t P = static_cast<py::ssize_t>(first.states.front().rope.size());
  const py::ssize_t J = static_cast<py::ssize_t>(first.joint_names.size());
  auto rope = newArray<double>({n, T, P, 3});
  auto grippers = newArray<double>({n, T, 2, 3});
  auto joints = newArray<double>({n, T, J});
  auto actions = newArray<double>({n, T - 1, 2, 3});
  auto transform = newArray<double>({n, 4, 4});
  auto target = newArray<double>({n, 4, 4});
  auto tangent = newArray<double>({n, 6});
  auto target_tangent = newArray<double>({n, 6});
  auto index = newArray<std::int32_t>({n});
  auto attempt = newArray<std::int32_t>({n});
  auto seed = newArray<std::uint64_t>({n});
  auto accepted = newArray<bool>({n});
  auto seconds = newArray<double>({n});
  std::vector<py::array_t<double>> costs, weighted;
  for (int k = 0; k <= augment::kObjectiveCount; ++k) {
    costs.push_back(newArray<double>({n}));
    weighted.push_back(newArray<double>({n}));
  }
  py::list status, reasons;
  double *r = rope.mutable_data(), *g = grippers.mutable_data(), *j = joints.mutable_data(),
         *a = actions.mutable_data();
  for (py::ssize_t i = 0; i < n; ++i) {
    const augment::AugmentationResult& res = augs[i];
    const augment::Example& ex = res.augmented;
    if (static_cast<py::ssize_t>(ex.states.size()) != T ||
        static_cast<py::ssize_t>(ex.joint_names.size()) != J) {
      throw std::runtime_error("augmentations of one example differ in states or joints");
    }
    for (const augment::State& s : ex.states) {
      for (const Eigen::Vector3d& p : s.rope) r = std::copy(p.data(), p.data() + 3, r);
      for (const Eigen::Vector3d& p : s.grippers) g = std::copy(p.data(), p.data() + 3, g);
      j = std::copy(s.joints.begin(), s.joints.end(), j);
    }
    for (const augment::Action& act : ex.actions) {
      for (const Eigen::Vector3d& p : act.grippers) a = std::copy(p.data(), p.data() + 3, a);
    }
    const Eigen::Matrix4d M = res.final.worldMatrix(run.centroid);
    const Eigen::Matrix4d M_target = res.target.worldMatrix(run.centroid);
    for (int row = 0; row < 4; ++row) {
      for (int col = 0; col < 4; ++col) {
        transform.mutable_at(i, row, col) = M(row, col);
        target.mutable_at(i, row, col) = M_target(row, col);
      }
    }
    const augment::Vector6d xi = res.final.tangent(), xi_target = res.target.tangent();
    for (int k = 0; k < 6; ++k) {
      tangent.mutable_at(i, k) = xi[k];
      target_tangent.mutable_at(i, k) = xi_target[k];
    }
    index.mutable_at(i) = res.index;
    attempt.mutable_at(i) = res.attempt;
    seed.mutable_at(i) = res.seed;
    accepted.mutable_at(i) = res.accepted();
    seconds.mutable_at(i) = res.seconds;
    for (int k = 0; k < augment::kObjectiveCount; ++k) {
      costs[k].mutable_at(i) = res.final_costs[k].cost;
      weighted[k].mutable_at(i) = res.final_costs[k].weighted;
    }
    costs.back().mutable_at(i) = res.robot_cost;  // L_robot has weight 1
    weighted.back().mutable_at(i) = res.robot_cost;
    status.append(std::string(augment::statusName(res.status)));
    reasons.append(py::cast(res.reasons));
  }
  py::dict cost_dict, weighted_dict;
  for (int k = 0; k < augment::kObjectiveCount; ++k) {
    const std::string name(augment::kObjectiveNames[k]);
    cost_dict[name.c_str()] = costs[k];
    weighted_dict[name.c_str()] = weighted[k];
  }
  cost_dict["robot"] = costs.back();
  weighted_dict["robot"] = weighted.back();
  py::dict d;
  d["example"] = run.example_name;
  d["joint_names"] = py::cast(first.joint_names);
  d["rope"] = rope;
  d["grippers"] = grippers;
  d["joints"] = joints;
  d["actions"] = actions;
  d["status"] = status;
  d["accepted"] = accepted;
  d["reasons"] = reasons;
  d["transform"] = transform;
  d["target"] = target;
  d["tangent"] = tangent;
  d["target_tangent"] = target_tangent;
  d["costs"] = cost_dict;
  d["weighted_costs"] = weighted_dict;
  d["index"] = index;
  d["attempt"] = attempt;
  d["seed"] = seed;
  d["seconds"] = seconds;
  d["total_seconds"] = run.seconds;
  return d;
}

// Runs the augmentations of `example` (source: the file as given, or "" for arrays) without the
// GIL, writes the CLI's outputs when asked, and returns the arrays.
py::dict augmentExample(const NativeScene& scene, const std::filesystem::path& source,
                        augment::Example example, const AugmentArgs& args) {
  augment::AugmentationRun run;
  {
    py::gil_scoped_release release;
    const augment::AugmentSettings settings = settingsOf(args);
    const pipeline::SceneResources& resources = *scene.resources;
    const augment::AugmentationProblem problem =
        pipeline::makeProblem(resources, std::move(example));
    run = pipeline::runHeader(source, resources, problem, settings);
    const auto start = std::chrono::steady_clock::now();
    if (args.start < 0) throw core::InputError("start must be ≥ 0");
    if (args.start > 0 && !args.out.empty()) {
      throw core::InputError("out= writes a whole run: it needs start=0");
    }
    // Seeds derive from the index, not the count, so a slice equals that part of the whole run.
    for (int i = 0; i < settings.count; ++i) {
      run.augmentations.push_back(augment::augmentOne(problem, settings, args.start + i));
    }
    run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (!args.out.empty()) augment::writeAugmentationOutputs(run, args.out);
  }
  return resultDict(run);
}

AugmentArgs augmentArgs(int n, std::uint64_t seed, const std::string& method, int attempts,
                        bool trace, const std::string& out, int start) {
  return AugmentArgs{n, seed, method, attempts, trace, out, start};
}

}  // namespace

void bindScene(py::module_& m) {
  py::class_<NativeScene>(m, "NativeScene", "A loaded scene: meshes, SDF and robot")
      .def_static(
          "load",
          [](const std::filesystem::path& path, const std::string& cache) {
            NativeScene s;
            py::gil_scoped_release release;
            s.resources = pipeline::loadSceneResources(path, cache);
            s.cloud_fitter = std::make_shared<pipeline::CloudFitter>(s.resources);
            return s;
          },
          py::arg("path"), py::arg("cache") = "")
      .def_property_readonly("file",
                             [](const NativeScene& s) { return s.resources->scene.file.string(); })
      .def_property_readonly("rope_points",
                             [](const NativeScene& s) { return s.resources->scene.rope.points; })
      .def_property_readonly("rope_radius",
                             [](const NativeScene& s) { return s.resources->scene.rope.radius; })
      .def_property_readonly("joint_names",
                             [](const NativeScene& s) {
                               return s.resources->robot ? s.resources->robot->jointNames()
                                                         : std::vector<std::string>{};
                             })
      .def(
          "augment_file",
          [](const NativeScene& s, const std::string& path, int n, std::uint64_t seed,
             const std::string& method, int attempts, bool trace, const std::string& out,
             int start) {
            augment::Example example;
            {
              py::gil_scoped_release release;
              example = pipeline::loadExampleFor(path, *s.resources);
            }
            return augmentExample(s, path, std::move(example),
                                  augmentArgs(n, seed, method, attempts, trace, out, start));
          },
          py::arg("path"), py::arg("n"), py::arg("seed"), py::arg("method"), py::arg("attempts"),
          py::arg("trace"), py::arg("out"), py::arg("start") = 0)
      .def(
          "augment_recording",
          [](const NativeScene& s, const std::string& recording_json, const std::string& label,
             int n, std::uint64_t seed, const std::string& method, int attempts, bool trace,
             const std::string& out, int start) {
            augment::Example example;
            {
              py::gil_scoped_release release;
              const std::filesystem::path file = label;
              nlohmann::json doc;
              try {
                doc = nlohmann::json::parse(recording_json);
              } catch (const nlohmann::json::exception& e) {
                throw core::InputError(file, std::string("not JSON: ") + e.what());
              }
              example = augment::exampleFromJson(doc, file, s.resources->scene.rope.points);
              if (s.resources->robot && !example.joint_names.empty()) {
                augment::checkJointNames(example, s.resources->robot->jointNames(), file);
              }
              if (example.name.empty()) throw core::InputError(file, "name is empty");
            }
            return augmentExample(s, "", std::move(example),
                                  augmentArgs(n, seed, method, attempts, trace, out, start));
          },
          py::arg("recording_json"), py::arg("label"), py::arg("n"), py::arg("seed"),
          py::arg("method"), py::arg("attempts"), py::arg("trace"), py::arg("out"),
          py::arg("start") = 0)
      .def(
          "sdf",
          [](const NativeScene& s,
             const py::array_t<double, py::array::c_style | py::array::forcecast>& points) {
            if (points.ndim() != 2 || points.shape(1) != 3) {
              throw core::InputError("points has shape " +
                                     std::string(py::str(points.attr("shape"))) +
                                     ", expected (N, 3)");
            }
            const py::ssize_t n = points.shape(0);
            py::array_t<double> values(n);
            py::array_t<double> gradients(std::vector<py::ssize_t>{n, 3});
            const double* p = points.data();
            double* v = values.mutable_data();
            double* g = gradients.mutable_data();
            {
              py::gil_scoped_release release;
              const augment::SignedDistanceField& sdf = s.resources->sdf;
              for (py::ssize_t i = 0; i < n; ++i) {
                Eigen::Vector3d gradient;
                v[i] = sdf.value(Eigen::Vector3d(p[3 * i], p[3 * i + 1], p[3 * i + 2]), &gradient);
                std::copy(gradient.data(), gradient.data() + 3, g + 3 * i);
              }
            }
            return py::make_tuple(values, gradients);
          },
          py::arg("points"));
}

}  // namespace augscope_python
