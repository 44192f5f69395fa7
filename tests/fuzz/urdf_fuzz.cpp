// Fuzzes the robot loader (augment::RobotModel::load: urdfdom's parser, then our chain building
// and limit checks) with the bundled scene's tool links. The URDF is written into a folder of
// links to the bundled robot meshes, so its relative mesh names resolve. Seeds: assets/robot/.
#include "augment/robot.h"
#include "augment/scene.h"
#include "core/input_error.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const augment::RobotSpec spec = [] {
    augment::RobotSpec s =
        augment::loadScene(std::filesystem::path(AUGSCOPE_SOURCE_DIR) / "scenes/engine_bay.json")
            .robot;
    const std::filesystem::path robot_dir = fuzz::workDir() / "robot";
    std::filesystem::create_directories(robot_dir);
    for (const auto& entry : std::filesystem::directory_iterator(s.urdf.parent_path())) {
      std::error_code ec;
      std::filesystem::create_symlink(entry.path(), robot_dir / entry.path().filename(), ec);
    }
    s.urdf = robot_dir / "fuzz_robot.urdf";
    return s;
  }();
  fuzz::writeInput(data, size, "robot/fuzz_robot.urdf");
  try {
    augment::RobotModel::load(spec);
  } catch (const core::InputError&) {
  }
  return 0;
}
