// The dataset as one HDF5 file in the robomimic layout, so robomimic-style loaders open it
// (docs/formats.md has the full listing):
//   data/                 attrs total (Σ num_samples), env_args (JSON), joint_names
//   data/demo_<i>/        attrs num_samples and the demo's record (pipeline/dataset.h: source,
//                         augmentation index, attempt, seed, method, solver, status, reasons,
//                         transform, tangent, cost_<objective>, resim_error, label, kind)
//     obs/rope            N×P×3   float64, metres, world frame
//     obs/grippers        N×2×3   float64 (left, right tool positions)
//     obs/joints          N×J     float64, radians, attr joint_names
//     next_obs/*          the same, one state later
//     actions             N×6     float64: commanded left xyz, right xyz for the next state
//     rewards, dones      N       float64 zeros; int64, 1 at the last sample
//   mask/<key>            names of the demos (bytes): original, accepted, rejected, train, valid
//   flat/                 every demo's states back to back (rope, grippers, joints: ΣT rows),
//                         actions (ΣN rows), state_offsets and action_offsets (D+1 each), and
//                         demos_json: every demo's record as one JSON list (fast readers)
// N = T − 1 samples for T recorded states (robomimic's convention: obs[i], actions[i] and
// next_obs[i] are one transition; the last state appears only in next_obs). obs/* and next_obs/*
// are virtual datasets viewing rows of flat/*, so each state is stored once. float64 keeps the
// recordings' values to the last bit (the round trip).
#pragma once

#include <filesystem>

#include "pipeline/dataset.h"

namespace pipeline {

class Hdf5DatasetWriter : public DatasetWriter {
 public:
  // Builds the file in memory, writes it under a temporary name and renames it to `out`.
  void write(const Dataset& dataset, const std::filesystem::path& out) const override;
};

// Reads a file Hdf5DatasetWriter wrote (through the per-demo datasets, as a robomimic loader
// does). core::InputError naming the file and the object for anything missing or malformed.
Dataset readHdf5Dataset(const std::filesystem::path& file);

}  // namespace pipeline
