// Fuzzes what `augscope export --format recordings` reads (pipeline::readHdf5Dataset), by
// structure: the input is a list of edits applied through the HDF5 library to a valid export of two
// synthetic demos: delete a link or an attribute, retype an attribute, replace a dataset with
// other dims and values (NaN and infinities included), replace a string, add a stray member. Raw
// bytes are not fed to HDF5's own file parser: its crashes on corrupt files are the library's,
// not ours. Seeds: tests/fuzz/corpus/dataset/.
#include <hdf5.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "core/input_error.h"
#include "fuzz_input.h"
#include "pipeline/dataset.h"
#include "pipeline/hdf5_dataset.h"

namespace {

namespace fs = std::filesystem;

augment::Example syntheticExample(double offset) {
  augment::Example e;
  e.name = "rope " + std::to_string(offset);
  e.scene = fuzz::workDir() / "scenes/none.json";
  e.joint_names = {"a", "b"};
  for (int s = 0; s < 3; ++s) {
    augment::State state;
    for (int k = 0; k < 4; ++k) state.rope.push_back({offset + k * 0.1, s * 0.01, 0.2});
    state.grippers = {state.rope.front(), state.rope.back()};
    state.joints = {0.1 * s, -0.2};
    e.states.push_back(state);
  }
  for (int a = 0; a < 2; ++a)
    e.actions.push_back({{e.states[a + 1].rope.front(), e.states[a + 1].rope.back()}});
  e.label = {{"category", "fuzz"}};
  return e;
}

// The valid file every input starts from, written once per process.
const std::string& validFileBytes() {
  static const std::string bytes = [] {
    pipeline::Dataset dataset;
    dataset.env_args = {{"scene", (fuzz::workDir() / "scenes/none.json").string()}};
    pipeline::Demo original;
    original.example = syntheticExample(0);
    original.status = "original";
    original.source = original.example_name = "rope";
    pipeline::Demo augmented = original;
    augmented.example = syntheticExample(0.5);
    augmented.status = "rejected";
    augmented.reasons = {"occupancy: 3 points changed", "robot: link inside"};
    augmented.run = "run/augmentations.json";
    augmented.augmentation_index = 4;
    augmented.method = "optimize";
    augmented.solver = "contact";
    augmented.weighted_costs = {{"target", 0.5}, {"robot", 0.01}};
    augmented.resim_error = 0.02;
    dataset.demos = {original, augmented};
    dataset.masks = {{"original", {0}}, {"rejected", {1}}, {"train", {0, 1}}, {"valid", {}}};
    const fs::path file = fuzz::workDir() / "valid.hdf5";
    pipeline::Hdf5DatasetWriter().write(dataset, file);
    std::ifstream in(file, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  }();
  return bytes;
}

const char* const kObjects[] = {"/data",
                                "/data/demo_0",
                                "/data/demo_1",
                                "/data/demo_1/obs",
                                "/data/demo_1/obs/rope",
                                "/data/demo_1/next_obs/rope",
                                "/data/demo_1/obs/joints",
                                "/data/demo_1/next_obs/grippers",
                                "/data/demo_1/actions",
                                "/data/demo_0/obs/grippers",
                                "/mask",
                                "/mask/rejected",
                                "/mask/train",
                                "/flat/rope"};
const char* const kAttributes[] = {
    "env_args",  "num_samples", "kind",        "name",       "source",
    "example",   "status",      "label",       "run",        "augmentation_index",
    "attempt",   "seed",        "method",      "solver",     "reasons",
    "transform", "tangent",     "resim_error", "joint_names"};

// Reads the edits from the fuzz bytes, one byte at a time.
class Edits {
 public:
  Edits(const uint8_t* data, size_t size) : data_(data), size_(size) {}
  bool more() const { return at_ < size_; }
  uint8_t byte() { return at_ < size_ ? data_[at_++] : 0; }
  template <size_t N>
  const char* pick(const char* const (&names)[N]) {
    return names[byte() % N];
  }
  double number() {
    const uint8_t b = byte();
    if (b == 0) return std::numeric_limits<double>::quiet_NaN();
    if (b == 1) return std::numeric_limits<double>::infinity();
    return (b - 128) * 0.25;
  }
  std::string text() {
    std::string s;
    for (uint8_t n = byte() % 24; n > 0 && more(); --n) s += static_cast<char>(byte());
    return s;
  }

 private:
  const uint8_t* data_;
  size_t size_;
  size_t at_ = 0;
};

void replaceDataset(hid_t file, const char* name, Edits& edits) {
  H5Ldelete(file, name, H5P_DEFAULT);
  const int rank = 1 + edits.byte() % 3;
  hsize_t dims[3];
  hsize_t count = 1;
  for (int i = 0; i < rank; ++i) count *= (dims[i] = edits.byte() % 5);
  std::vector<double> values(count);
  for (double& v : values) v = edits.number();
  const hid_t space = H5Screate_simple(rank, dims, nullptr);
  const hid_t lcpl = H5Pcreate(H5P_LINK_CREATE);
  H5Pset_create_intermediate_group(lcpl, 1);
  const hid_t d = H5Dcreate2(file, name, H5T_IEEE_F64LE, space, lcpl, H5P_DEFAULT, H5P_DEFAULT);
  if (d >= 0 && count > 0)
    H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data());
  if (d >= 0) H5Dclose(d);
  H5Pclose(lcpl);
  H5Sclose(space);
}

void setAttribute(hid_t object, const char* key, Edits& edits) {
  H5Adelete(object, key);
  const hid_t scalar = H5Screate(H5S_SCALAR);
  switch (edits.byte() % 3) {
    case 0: {  // a string (variable length)
      const hid_t type = H5Tcopy(H5T_C_S1);
      H5Tset_size(type, H5T_VARIABLE);
      const std::string value = edits.text();
      const char* p = value.c_str();
      const hid_t a = H5Acreate2(object, key, type, scalar, H5P_DEFAULT, H5P_DEFAULT);
      if (a >= 0) H5Awrite(a, type, &p), H5Aclose(a);
      H5Tclose(type);
      break;
    }
    case 1: {  // an integer
      const long long value = static_cast<int8_t>(edits.byte());
      const hid_t a = H5Acreate2(object, key, H5T_STD_I64LE, scalar, H5P_DEFAULT, H5P_DEFAULT);
      if (a >= 0) H5Awrite(a, H5T_NATIVE_LLONG, &value), H5Aclose(a);
      break;
    }
    default: {  // an array of numbers
      hsize_t n = edits.byte() % 20;
      std::vector<double> values(n);
      for (double& v : values) v = edits.number();
      const hid_t space = H5Screate_simple(1, &n, nullptr);
      const hid_t a = H5Acreate2(object, key, H5T_IEEE_F64LE, space, H5P_DEFAULT, H5P_DEFAULT);
      if (a >= 0 && n > 0) H5Awrite(a, H5T_NATIVE_DOUBLE, values.data());
      if (a >= 0) H5Aclose(a);
      H5Sclose(space);
    }
  }
  H5Sclose(scalar);
}

void applyEdits(const fs::path& path, Edits& edits) {
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  if (file < 0) return;
  for (int budget = 16; edits.more() && budget > 0; --budget) {
    const uint8_t op = edits.byte() % 4;
    const char* name = edits.pick(kObjects);
    if (op == 0) {
      H5Ldelete(file, name, H5P_DEFAULT);
    } else if (op == 1) {
      replaceDataset(file, name, edits);
    } else {
      const hid_t object = H5Oopen(file, name, H5P_DEFAULT);
      if (object < 0) continue;
      const char* key = edits.pick(kAttributes);
      if (op == 2)
        H5Adelete(object, key);
      else
        setAttribute(object, key, edits);
      H5Oclose(object);
    }
  }
  H5Fclose(file);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string& valid = validFileBytes();
  const auto path = fuzz::writeInput(reinterpret_cast<const uint8_t*>(valid.data()), valid.size(),
                                     "fuzz_dataset.hdf5");
  Edits edits(data, size);
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  applyEdits(path, edits);
  try {
    const pipeline::Dataset dataset = pipeline::readHdf5Dataset(path);
    for (const pipeline::Demo& d : dataset.demos) {
      for (const augment::State& s : d.example.states) {
        for (const Eigen::Vector3d& p : s.rope) {
          if (!p.allFinite()) __builtin_trap();  // the reader must refuse non-finite values
        }
      }
    }
  } catch (const core::InputError&) {
  }
  return 0;
}
