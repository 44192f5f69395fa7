#include "pipeline/hdf5_dataset.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>

#include "core/input_error.h"
#include "pipeline/hdf5_file.h"

namespace pipeline {
namespace {

namespace fs = std::filesystem;

// Every demo's states and actions back to back, joints in the dataset's order.
struct FlatArrays {
  std::vector<double> rope, grippers, joints, actions;
  std::vector<std::int64_t> state_offsets{0}, action_offsets{0};
  hsize_t points = 0;
  std::vector<std::string> joint_names;
};

FlatArrays flatten(const Dataset& dataset, const fs::path& out) {
  FlatArrays flat;
  const Demo& first = dataset.demos.front();
  flat.points = first.example.states.front().rope.size();
  flat.joint_names = first.example.joint_names;
  for (size_t i = 0; i < dataset.demos.size(); ++i) {
    const augment::Example& e = dataset.demos[i].example;
    if (e.joint_names.size() != flat.joint_names.size()) {
      throw core::InputError(out, demoName(static_cast<int>(i)) + " has " +
                                      std::to_string(e.joint_names.size()) + " joints, " +
                                      demoName(0) + " " + std::to_string(flat.joint_names.size()));
    }
    // The joints in the dataset's order (recordings may list them in any order).
    std::vector<size_t> column(flat.joint_names.size());
    for (size_t j = 0; j < column.size(); ++j) {
      const auto it = std::find(e.joint_names.begin(), e.joint_names.end(), flat.joint_names[j]);
      if (it == e.joint_names.end()) {
        throw core::InputError(
            out, demoName(static_cast<int>(i)) + " has no joint " + flat.joint_names[j]);
      }
      column[j] = static_cast<size_t>(it - e.joint_names.begin());
    }
    for (const augment::State& s : e.states) {
      if (s.rope.size() != flat.points) {
        throw core::InputError(out, demoName(static_cast<int>(i)) + " has " +
                                        std::to_string(s.rope.size()) + " rope points, " +
                                        demoName(0) + " " + std::to_string(flat.points));
      }
      for (const Eigen::Vector3d& p : s.rope)
        flat.rope.insert(flat.rope.end(), {p.x(), p.y(), p.z()});
      for (const Eigen::Vector3d& g : s.grippers) {
        flat.grippers.insert(flat.grippers.end(), {g.x(), g.y(), g.z()});
      }
      for (size_t j : column) flat.joints.push_back(s.joints.at(j));
    }
    for (const augment::Action& a : e.actions) {
      for (const Eigen::Vector3d& g : a.grippers) {
        flat.actions.insert(flat.actions.end(), {g.x(), g.y(), g.z()});
      }
    }
    flat.state_offsets.push_back(flat.state_offsets.back() +
                                 static_cast<std::int64_t>(e.states.size()));
    flat.action_offsets.push_back(flat.action_offsets.back() +
                                  static_cast<std::int64_t>(e.actions.size()));
  }
  return flat;
}

nlohmann::json demoRecord(const Demo& d) {
  nlohmann::json costs = nlohmann::json::object();
  for (const auto& [name, value] : d.weighted_costs) costs[name] = value;
  std::vector<double> transform(16), tangent(6);
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) transform[r * 4 + c] = d.transform(r, c);
  for (int k = 0; k < 6; ++k) tangent[k] = d.tangent(k);
  return {{"name", d.example.name},
          {"kind", d.kind()},
          {"source", d.source},
          {"example", d.example_name},
          {"run", d.run},
          {"augmentation_index", d.augmentation_index},
          {"attempt", d.attempt},
          {"seed", d.seed},
          {"method", d.method},
          {"solver", d.solver},
          {"status", d.status},
          {"reasons", d.reasons},
          {"transform", transform},
          {"tangent", tangent},
          {"weighted_costs", costs},
          {"resim_error", d.resim_error ? nlohmann::json(*d.resim_error) : nlohmann::json()},
          {"label", d.example.label}};
}

void writeDemo(const hdf5::File& f, const Demo& d, int index, const FlatArrays& flat) {
  const std::string group = "/data/" + demoName(index);
  const hsize_t first = static_cast<hsize_t>(flat.state_offsets[index]);
  const hsize_t samples = d.example.actions.size();
  hdf5::createGroup(f, group);
  hdf5::createGroup(f, group + "/obs");
  hdf5::createGroup(f, group + "/next_obs");
  hdf5::setAttribute(f, group, "num_samples", static_cast<std::int64_t>(samples));
  hdf5::setAttribute(f, group, "name", d.example.name);
  hdf5::setAttribute(f, group, "kind", std::string(d.kind()));
  hdf5::setAttribute(f, group, "source", d.source);
  hdf5::setAttribute(f, group, "example", d.example_name);
  hdf5::setAttribute(f, group, "status", d.status);
  if (!d.original()) {
    hdf5::setAttribute(f, group, "run", d.run);
    hdf5::setAttribute(f, group, "augmentation_index",
                       static_cast<std::int64_t>(d.augmentation_index));
    hdf5::setAttribute(f, group, "attempt", static_cast<std::int64_t>(d.attempt));
    hdf5::setAttributeU64(f, group, "seed", d.seed);
    hdf5::setAttribute(f, group, "method", d.method);
    hdf5::setAttribute(f, group, "solver", d.solver);
    hdf5::setAttribute(f, group, "reasons", d.reasons);
    const Eigen::Matrix<double, 4, 4, Eigen::RowMajor> transform = d.transform;  // HDF5's order
    hdf5::setAttribute(f, group, "transform", {4, 4}, transform.data());
    hdf5::setAttribute(f, group, "tangent", {6}, d.tangent.data());
    for (const auto& [name, value] : d.weighted_costs) {
      hdf5::setAttribute(f, group, "cost_" + name, value);
    }
    if (d.resim_error) hdf5::setAttribute(f, group, "resim_error", *d.resim_error);
  }
  if (!d.example.label.is_null()) hdf5::setAttribute(f, group, "label", d.example.label.dump());
  for (const char* obs : {"obs", "next_obs"}) {
    const hsize_t start = first + (std::string(obs) == "next_obs" ? 1 : 0);
    for (const char* key : {"rope", "grippers", "joints"}) {
      hdf5::writeRowView(f, group + "/" + obs + "/" + key, std::string("/flat/") + key, start,
                         samples);
    }
    hdf5::setFixedStringsAttribute(f, group + "/" + obs + "/joints", "joint_names",
                                   flat.joint_names);
  }
  hdf5::writeRowView(f, group + "/actions", "/flat/actions",
                     static_cast<hsize_t>(flat.action_offsets[index]), samples);
  const std::vector<double> rewards(samples, 0.0);
  std::vector<std::int64_t> dones(samples, 0);
  dones.back() = 1;
  hdf5::writeDoubles(f, group + "/rewards", {samples}, rewards.data());
  hdf5::writeInts(f, group + "/dones", {samples}, dones.data());
}

void writeFile(const Dataset& dataset, const fs::path& path, const fs::path& out) {
  const FlatArrays flat = flatten(dataset, out);
  hdf5::File f = hdf5::File::create(path, out);
  const hsize_t states = static_cast<hsize_t>(flat.state_offsets.back());
  const hsize_t actions = static_cast<hsize_t>(flat.action_offsets.back());
  const hsize_t demos = dataset.demos.size();
  for (const char* group : {"/flat", "/data", "/mask"}) hdf5::createGroup(f, group);
  hdf5::writeDoubles(f, "/flat/rope", {states, flat.points, 3}, flat.rope.data());
  hdf5::writeDoubles(f, "/flat/grippers", {states, 2, 3}, flat.grippers.data());
  hdf5::writeDoubles(f, "/flat/joints", {states, flat.joint_names.size()}, flat.joints.data());
  hdf5::writeDoubles(f, "/flat/actions", {actions, 6}, flat.actions.data());
  hdf5::writeInts(f, "/flat/state_offsets", {demos + 1}, flat.state_offsets.data());
  hdf5::writeInts(f, "/flat/action_offsets", {demos + 1}, flat.action_offsets.data());
  nlohmann::json records = nlohmann::json::array();
  for (const Demo& d : dataset.demos) records.push_back(demoRecord(d));
  hdf5::writeFixedStrings(f, "/flat/demos_json", {records.dump()});

  hdf5::setAttribute(f, "/data", "total", static_cast<std::int64_t>(actions));
  hdf5::setAttribute(f, "/data", "env_args", dataset.env_args.dump());
  hdf5::setAttribute(f, "/data", "joint_names", flat.joint_names);
  for (size_t i = 0; i < dataset.demos.size(); ++i) {
    writeDemo(f, dataset.demos[i], static_cast<int>(i), flat);
  }
  for (const auto& [key, indices] : dataset.masks) {
    std::vector<std::string> names;
    for (int i : indices) names.push_back(demoName(i));
    hdf5::writeFixedStrings(f, "/mask/" + key, names);
  }
  f.close();
}

std::vector<Eigen::Vector3d> points(const std::vector<double>& v, size_t first, size_t count) {
  std::vector<Eigen::Vector3d> out(count);
  for (size_t k = 0; k < count; ++k) {
    out[k] = {v[3 * (first + k)], v[3 * (first + k) + 1], v[3 * (first + k) + 2]};
  }
  return out;
}

void expectDims(const hdf5::File& f, const std::string& name, const std::vector<hsize_t>& want) {
  const std::vector<hsize_t> got = hdf5::dims(f, name);
  if (got != want) {
    auto text = [](const std::vector<hsize_t>& d) {
      std::string s;
      for (size_t i = 0; i < d.size(); ++i) s += (i ? "x" : "") + std::to_string(d[i]);
      return s;
    };
    throw core::InputError(f.path(), name + " is " + text(got) + ", expected " + text(want));
  }
}

Demo readDemo(const hdf5::File& f, int index, const fs::path& scene) {
  const std::string group = "/data/" + demoName(index);
  Demo d;
  const std::int64_t samples = hdf5::intAttribute(f, group, "num_samples");
  if (samples < 1) throw core::InputError(f.path(), group + " has num_samples < 1");
  const hsize_t n = static_cast<hsize_t>(samples);
  const std::vector<hsize_t> rope_dims = hdf5::dims(f, group + "/obs/rope");
  if (rope_dims.size() != 3 || rope_dims[2] != 3 || rope_dims[1] < 2) {
    throw core::InputError(f.path(), group + "/obs/rope is not N×P×3");
  }
  const hsize_t p = rope_dims[1];
  d.example.joint_names = hdf5::stringsAttribute(f, group + "/obs/joints", "joint_names");
  const hsize_t j = d.example.joint_names.size();
  std::vector<std::vector<double>> obs[2];
  const char* groups[2] = {"obs", "next_obs"};
  for (int o = 0; o < 2; ++o) {
    const std::string prefix = group + "/" + groups[o] + "/";
    expectDims(f, prefix + "rope", {n, p, 3});
    expectDims(f, prefix + "grippers", {n, 2, 3});
    expectDims(f, prefix + "joints", {n, j});
    obs[o] = {hdf5::readDoubles(f, prefix + "rope"), hdf5::readDoubles(f, prefix + "grippers"),
              hdf5::readDoubles(f, prefix + "joints")};
  }
  expectDims(f, group + "/actions", {n, 6});
  const std::vector<double> actions = hdf5::readDoubles(f, group + "/actions");
  // Recordings hold finite numbers only (JSON would write the others as null).
  const auto finite = [](const std::vector<double>& v) {
    return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
  };
  bool all_finite = finite(actions);
  for (const std::vector<std::vector<double>>& arrays : obs) {
    for (const std::vector<double>& values : arrays) all_finite = all_finite && finite(values);
  }
  if (!all_finite) throw core::InputError(f.path(), group + " holds a non-finite number");
  // States 0..N−1 from obs, state N from the last next_obs.
  for (hsize_t s = 0; s <= n; ++s) {
    const std::vector<std::vector<double>>& from = s < n ? obs[0] : obs[1];
    const hsize_t row = s < n ? s : n - 1;
    augment::State state;
    state.rope = points(from[0], row * p, p);
    const std::vector<Eigen::Vector3d> g = points(from[1], row * 2, 2);
    state.grippers = {g[0], g[1]};
    state.joints.assign(from[2].begin() + row * j, from[2].begin() + (row + 1) * j);
    d.example.states.push_back(std::move(state));
  }
  for (hsize_t a = 0; a < n; ++a) {
    const std::vector<Eigen::Vector3d> g = points(actions, a * 2, 2);
    d.example.actions.push_back({{g[0], g[1]}});
  }
  d.example.name = hdf5::stringAttribute(f, group, "name");
  d.example.scene = scene;
  d.source = hdf5::stringAttribute(f, group, "source");
  d.example_name = hdf5::stringAttribute(f, group, "example");
  d.status = hdf5::stringAttribute(f, group, "status");
  if (d.status != "original" && d.status != "accepted" && d.status != "rejected") {
    throw core::InputError(f.path(), group + " status is '" + d.status + "'");
  }
  // kind is derived from status; a file where they disagree was not written by us.
  const std::string kind = hdf5::stringAttribute(f, group, "kind");
  if (kind != d.kind()) {
    throw core::InputError(f.path(), group + " kind is '" + kind + "' for status " + d.status);
  }
  if (hdf5::hasAttribute(f, group, "label")) {
    const std::string label = hdf5::stringAttribute(f, group, "label");
    d.example.label = nlohmann::json::parse(label, nullptr, false);
    if (d.example.label.is_discarded()) {
      throw core::InputError(f.path(), group + " label is not JSON");
    }
  }
  if (d.original()) return d;
  d.run = hdf5::stringAttribute(f, group, "run");
  d.augmentation_index = static_cast<int>(hdf5::intAttribute(f, group, "augmentation_index"));
  d.attempt = static_cast<int>(hdf5::intAttribute(f, group, "attempt"));
  d.seed = hdf5::u64Attribute(f, group, "seed");
  d.method = hdf5::stringAttribute(f, group, "method");
  d.solver = hdf5::stringAttribute(f, group, "solver");
  d.reasons = hdf5::stringsAttribute(f, group, "reasons");
  const std::vector<double> transform = hdf5::doublesAttribute(f, group, "transform");
  const std::vector<double> tangent = hdf5::doublesAttribute(f, group, "tangent");
  if (transform.size() != 16 || tangent.size() != 6) {
    throw core::InputError(f.path(), group + " transform is not 4×4 or tangent not 6");
  }
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) d.transform(r, c) = transform[r * 4 + c];
  for (int k = 0; k < 6; ++k) d.tangent(k) = tangent[k];
  if (hdf5::hasAttribute(f, group, "resim_error")) {
    const std::vector<double> resim = hdf5::doublesAttribute(f, group, "resim_error");
    if (resim.size() != 1)
      throw core::InputError(f.path(), group + " resim_error is not one number");
    d.resim_error = resim.front();
  }
  return d;
}

}  // namespace

void Hdf5DatasetWriter::write(const Dataset& dataset, const fs::path& out) const {
  if (dataset.demos.empty()) throw core::InputError(out, "would hold no demos");
  // The temporary-name scheme of render/image_io.cpp, which batch --resume and the crash-safety
  // tests recognize.
  const fs::path tmp = out.parent_path() / ("." + out.stem().string() + ".tmp" +
                                            std::to_string(getpid()) + out.extension().string());
  try {
    writeFile(dataset, tmp, out);
    fs::rename(tmp, out);
  } catch (...) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw;
  }
}

Dataset readHdf5Dataset(const fs::path& file) {
  const hdf5::File f = hdf5::File::open(file);
  Dataset dataset;
  dataset.env_args =
      nlohmann::json::parse(hdf5::stringAttribute(f, "/data", "env_args"), nullptr, false);
  if (!dataset.env_args.is_object() || !dataset.env_args.contains("scene") ||
      !dataset.env_args["scene"].is_string()) {
    throw core::InputError(file, "/data env_args is not a JSON object naming the scene");
  }
  const fs::path scene = dataset.env_args["scene"].get<std::string>();
  const std::vector<std::string> names = hdf5::members(f, "/data");
  for (size_t i = 0; i < names.size(); ++i) {
    // members() lists by name: demo_10 sorts before demo_2, so look each index up.
    if (!hdf5::exists(f, "/data/" + demoName(static_cast<int>(i)))) {
      throw core::InputError(file, "/data has " + std::to_string(names.size()) +
                                       " members but no " + demoName(static_cast<int>(i)));
    }
    dataset.demos.push_back(readDemo(f, static_cast<int>(i), scene));
  }
  if (dataset.demos.empty()) throw core::InputError(file, "/data holds no demos");
  for (const std::string& key : hdf5::members(f, "/mask")) {
    std::vector<int>& indices = dataset.masks[key];
    for (const std::string& name : hdf5::readFixedStrings(f, "/mask/" + key)) {
      const std::string prefix = "demo_";
      const std::string digits = name.substr(std::min(name.size(), prefix.size()));
      if (name.rfind(prefix, 0) != 0 || digits.empty() ||
          digits.find_first_not_of("0123456789") != std::string::npos || digits.size() > 9 ||
          std::stoul(digits) >= dataset.demos.size()) {
        throw core::InputError(file, "/mask/" + key + " names '" + name + "', not a demo");
      }
      indices.push_back(static_cast<int>(std::stoul(digits)));
    }
  }
  return dataset;
}

}  // namespace pipeline
