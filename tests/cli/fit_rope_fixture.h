// What the fit-rope command tests share (fit_rope_cli_test.cpp, fit_rope_cli_gl_test.cpp): the
// bundled recordings, their synthetic raw recordings, and a fresh folder per test.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "augment/example.h"
#include "augment/synthetic_cloud.h"
#include "common/run_command.h"

namespace fit_rope_cli {

namespace fs = std::filesystem;

inline fs::path bundled(const std::string& name) {
  return testing_common::examplePath(name);
}

// The raw recording of a true one, written beside its clouds.
inline fs::path writeRaw(const fs::path& truth_file, const fs::path& dir, double outliers = 0.05) {
  const augment::Example truth = augment::loadExample(truth_file);
  augment::SyntheticCloudOptions options;
  options.outlier_share = outliers;
  return augment::writeSyntheticRawRecording(truth, truth_file, dir, 0.01, options, 5);
}

class FitRopeCommand : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = testing_common::freshDir("fit_rope"); }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

}  // namespace fit_rope_cli
