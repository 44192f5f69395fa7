// A training dataset made from augmentation runs: the originals and their augmentations as demos,
// each with the record of why it was kept or not, and the filter keys (original, accepted,
// rejected, train, valid). One writer interface (DatasetWriter) takes it to a file format; HDF5 in
// the robomimic layout is the first (pipeline/hdf5_dataset.h), and recordings the way back.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "augment/example.h"

namespace pipeline {

// One demo: an original example or one augmentation of it.
struct Demo {
  augment::Example example;  // states, actions, joint names, label; scene as written
  std::string source;        // the source example file, as the run names it
  std::string example_name;
  std::string run;  // the augmentations.json it came from (empty for an original)
  int augmentation_index = -1, attempt = 0;  // -1 for an original
  std::uint64_t seed = 0;
  std::string method, solver;  // empty for an original
  std::string status;          // "original", "accepted" or "rejected"
  std::vector<std::string> reasons;
  Eigen::Matrix4d transform = Eigen::Matrix4d::Identity();  // world frame (augment/se3.h)
  Eigen::Matrix<double, 6, 1> tangent = Eigen::Matrix<double, 6, 1>::Zero();  // [t; ω]
  std::map<std::string, double> weighted_costs;  // final, per objective, plus "robot"
  std::optional<double> resim_error;             // metres, when re-simulation ran

  bool original() const { return status == "original"; }
  const char* kind() const { return original() ? "original" : "augmentation"; }
};

struct Dataset {
  // The scene file (absolute), its fingerprint, the augscope version and each run's settings.
  nlohmann::json env_args;
  std::vector<Demo> demos;
  // Filter key -> demo indices, ascending: original, accepted, rejected, train, valid.
  std::map<std::string, std::vector<int>> masks;
};

struct DatasetOptions {
  bool include_rejected = false;  // rejected augmentations, as their rejected state
  std::uint64_t seed = 0;         // of the train/valid split
  double valid_fraction = 0.1;    // of the source examples (at least one when there are two)
};

// Reads the runs (augmentations.json files or their folders, in the given order) and their
// original examples. Every run must be of one scene (core::InputError naming the run that is not).
Dataset datasetFromRuns(const std::vector<std::filesystem::path>& run_files,
                        const DatasetOptions& options);

// The train/valid split by source example: a seeded shuffle of the distinct sources, the first
// ceil(valid_fraction × n) (at least one when n ≥ 2, none when n = 1) are valid. Augmentations of
// one example therefore never straddle the split.
void splitBySource(Dataset& dataset, std::uint64_t seed, double valid_fraction);

class DatasetWriter {
 public:
  virtual ~DatasetWriter() = default;
  // Writes the whole dataset to `out` through a temporary name and a rename.
  virtual void write(const Dataset& dataset, const std::filesystem::path& out) const = 0;
};

// Each demo as a recording DIR/demo_<i>.json (its scene path rewritten to resolve from DIR), so an
// exported demo can be rendered, inspected and augmented again. DIR is staged and renamed.
class RecordingsWriter : public DatasetWriter {
 public:
  void write(const Dataset& dataset, const std::filesystem::path& out) const override;
};

std::string demoName(int index);  // "demo_<index>" (robomimic)

}  // namespace pipeline
