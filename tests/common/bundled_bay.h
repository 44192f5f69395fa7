// The bundled engine bay as the augment tests use it: the scene, its SDF (default cache), the
// robot, and the exact geometry with the robot's links on it, loaded once per test binary.
#pragma once

#include <memory>

#include "augment/environment_geometry.h"
#include "augment/example.h"
#include "augment/robot.h"
#include "augment/robot_collision.h"
#include "augment/scene.h"
#include "augment/sdf.h"
#include "common/run_command.h"

namespace testing_common {

struct BundledBay {
  augment::Scene scene;
  augment::SignedDistanceField sdf;
  std::unique_ptr<augment::RobotModel> robot;
  std::unique_ptr<augment::EnvironmentGeometry> geometry;
  std::unique_ptr<augment::RobotCollision> collision;
};

inline const BundledBay& bundledBay() {
  static const std::unique_ptr<BundledBay> bay = [] {
    auto b = std::make_unique<BundledBay>();
    b->scene = augment::loadScene(sourceDir() / "scenes/engine_bay.json");
    b->sdf = augment::sceneSdf(b->scene, augment::defaultSdfCacheDir());
    b->robot = std::make_unique<augment::RobotModel>(augment::RobotModel::load(b->scene.robot));
    b->geometry = std::make_unique<augment::EnvironmentGeometry>(b->scene);
    b->collision = std::make_unique<augment::RobotCollision>(*b->robot, *b->geometry, &b->sdf);
    return b;
  }();
  return *bay;
}

// The bundled recording assets/examples/NAME.json, read with the bundled scene's rope.
inline augment::Example bundledRecording(const std::string& name) {
  return augment::loadExample(examplePath(name), bundledBay().scene.rope.points);
}

}  // namespace testing_common
