// Every input the fuzz targets (tests/fuzz/) found to crash or hang a loader is committed under
// tests/fuzz/regressions/<target>/ and replayed here in the normal and sanitizer builds, through
// the same loader call as its target: each must now be an core::InputError (one line naming the
// file), not a crash, an escaping exception of another type, or a hang (ctest's timeout).
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>

#include "augment/augmentation_io.h"
#include "augment/example.h"
#include "augment/mesh.h"
#include "augment/pcd_reader.h"
#include "augment/robot.h"
#include "augment/scene.h"
#include "augment/trace_file.h"
#include "common/run_command.h"
#include "core/input_error.h"
#include "render/image_compare.h"

namespace {

namespace fs = std::filesystem;
using testing_common::slurp;
using testing_common::sourceDir;

struct Case {
  std::string target;
  fs::path input;
};

std::vector<Case> regressionInputs() {
  std::vector<Case> cases;
  const fs::path root = sourceDir() / "tests/fuzz/regressions";
  if (!fs::is_directory(root)) return cases;
  for (const auto& dir : fs::directory_iterator(root)) {
    if (!dir.is_directory()) continue;
    for (const auto& file : fs::directory_iterator(dir.path())) {
      cases.push_back({dir.path().filename().string(), file.path()});
    }
  }
  std::sort(cases.begin(), cases.end(),
            [](const Case& a, const Case& b) { return a.input < b.input; });
  return cases;
}

// Writes bytes where the loader will find them (fuzz_input.h's layout: links to the bundled
// assets beside the file).
fs::path place(const fs::path& dir, const std::string& name, const std::string& bytes) {
  fs::create_directories((dir / name).parent_path());
  std::ofstream(dir / name, std::ios::binary) << bytes;
  return dir / name;
}

// The loader call of each fuzz target (tests/fuzz/<target>_fuzz.cpp).
void load(const std::string& target, const std::string& bytes, const fs::path& dir) {
  fs::create_directories(dir / "scenes");
  std::error_code ec;
  fs::create_directory_symlink(sourceDir() / "assets", dir / "assets", ec);
  if (target == "scene") {
    augment::loadScene(place(dir, "scenes/fuzz_scene.json", bytes));
  } else if (target == "recording") {
    augment::loadExample(place(dir, "scenes/fuzz_recording.json", bytes));
  } else if (target == "pcd") {
    augment::readPcdPoints(place(dir, "fuzz_rope.pcd", bytes), -1);
  } else if (target == "mesh") {
    if (bytes.empty()) return;
    static const char* const kExtensions[] = {".obj", ".stl", ".ply", ".off", ".dae"};
    const std::string ext = kExtensions[static_cast<unsigned char>(bytes[0]) % 5];
    augment::checkWatertight(augment::loadMesh(place(dir, "fuzz_mesh" + ext, bytes.substr(1))));
  } else if (target == "urdf") {
    augment::RobotSpec spec = augment::loadScene(sourceDir() / "scenes/engine_bay.json").robot;
    fs::create_directories(dir / "robot");
    for (const auto& entry : fs::directory_iterator(spec.urdf.parent_path())) {
      fs::create_symlink(entry.path(), dir / "robot" / entry.path().filename(), ec);
    }
    spec.urdf = place(dir, "robot/fuzz_robot.urdf", bytes);
    augment::RobotModel::load(spec);
  } else if (target == "augmentations") {
    augment::loadAugmentations(place(dir, "augmentations.json", bytes));
  } else if (target == "trace") {
    augment::decodeTraceFile(bytes, place(dir, "fuzz_trace.bin", bytes));
  } else if (target == "compare") {
    const cv::Mat image = render::readImageForCompare(place(dir, "fuzz_image.png", bytes));
    render::compareImages(image, image);
  } else {
    FAIL() << "no loader for fuzz target '" << target << "'";
  }
}

TEST(FuzzRegressions, EveryCommittedInputIsAnInputError) {
  const std::vector<Case> cases = regressionInputs();
  ASSERT_FALSE(cases.empty()) << "no inputs under tests/fuzz/regressions";
  const fs::path dir = testing_common::freshDir("fuzz_regressions");
  for (const Case& c : cases) {
    SCOPED_TRACE(c.input.string());
    try {
      load(c.target, slurp(c.input), dir);
      ADD_FAILURE() << "loaded without an error";
    } catch (const core::InputError& e) {
      const std::string what = e.what();
      EXPECT_EQ(what.find('\n'), std::string::npos) << what;
      EXPECT_NE(what.find("fuzz_"), std::string::npos) << "names the file: " << what;
    }
  }
  fs::remove_all(dir);
}

}  // namespace
