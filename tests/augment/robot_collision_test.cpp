// RobotCollision on the bundled robot: link–environment distances against boxes placed around the
// robot, collision-free IK that bends an arm around an obstacle its plain IK passes through, a
// link mesh that is not watertight as bad input, and the certified grid filter against FCL alone
// in the bundled engine bay.
#include "augment/robot_collision.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>

#include "augment/example.h"
#include "augment/mesh_shapes.h"
#include "common/analytic_sdf.h"
#include "common/bundled_bay.h"
#include "common/bundled_robot.h"
#include "core/input_error.h"

namespace augment {
namespace {

namespace fs = std::filesystem;

TEST(RobotCollision, FarObstacleGivesNoneAndABoxAroundAToolNamesItsLinks) {
  const RobotModel robot = RobotModel::load(testing_common::bundledRobotSpec());
  const std::vector<double> home = robot.homeJoints();
  {
    TriangleMesh far;
    addBoxMinMax(far, Eigen::Vector3d(-1, -1, -6), Eigen::Vector3d(1, 1, -5));
    const EnvironmentGeometry env({&far}, {"far"});
    const RobotCollision collision(robot, env);
    EXPECT_TRUE(collision.collisions(home, 0.005).empty());
  }
  const Eigen::Vector3d tool = robot.toolPositions(home)[0];
  TriangleMesh block;
  addBoxMinMax(block, tool - Eigen::Vector3d::Constant(0.05),
               tool + Eigen::Vector3d::Constant(0.05));
  const EnvironmentGeometry env({&block}, {"block"});
  const RobotCollision collision(robot, env);
  const std::vector<LinkCollision> found = collision.collisions(home, 0.005);
  ASSERT_GE(found.size(), 1u);
  for (const LinkCollision& c : found) {
    EXPECT_EQ(c.link.rfind("left_", 0), 0u) << c.link;  // only the left arm is near the block
    EXPECT_LT(c.distance, 0.005);
    EXPECT_EQ(env.partName(c.part), "block");
  }
  EXPECT_LT(found.front().distance, 0.0);  // the hand is inside it
  EXPECT_NE(found.front().describe(env, 0.005).find("inside block by"), std::string::npos);
}

TEST(RobotCollision, ClearanceIkBendsTheArmAroundAnObstacleThePlainSolutionHits) {
  const RobotModel robot = RobotModel::load(testing_common::bundledRobotSpec());
  const std::vector<double> home = robot.homeJoints();
  std::array<Eigen::Vector3d, 2> targets = robot.toolPositions(home);
  targets[0] += Eigen::Vector3d(-0.05, 0.15, 0.05);
  const IkResult plain = robot.solveIk(targets, home, 1e-3);
  ASSERT_TRUE(plain.success);
  // A slab across the left forearm's middle in the plain solution, 10 cm from the target.
  const std::vector<VisualGeometry> geometry = robot.collisionGeometry();
  const std::vector<Eigen::Isometry3d> poses = robot.collisionPoses(plain.joints);
  Eigen::Vector3d forearm = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < geometry.size(); ++i) {
    if (geometry[i].link != "left_link_5") continue;  // the middle of the forearm's mesh
    const Aabb box = bounds(loadMesh(geometry[i].mesh));
    forearm = poses[i] * (0.5 * (box.min + box.max));
  }
  ASSERT_GT(forearm.norm(), 0.0);
  TriangleMesh slab;
  addBoxMinMax(slab, forearm - Eigen::Vector3d(0.03, 0.03, 0.03),
               forearm + Eigen::Vector3d(0.03, 0.03, 0.03));
  const EnvironmentGeometry env({&slab}, {"slab"});
  const RobotCollision collision(robot, env);
  ASSERT_FALSE(collision.collisions(plain.joints, 0.005).empty());
  const Eigen::Vector3d lo = forearm - Eigen::Vector3d::Constant(0.03);
  const Eigen::Vector3d hi = forearm + Eigen::Vector3d::Constant(0.03);
  const SignedDistanceField sdf = testing_common::analyticSdf(
      forearm - Eigen::Vector3d::Constant(0.6), forearm + Eigen::Vector3d::Constant(0.6), 0.01,
      [&](const Eigen::Vector3d& p) {
        return testing_common::boxDistance(p, 0.5 * (lo + hi), 0.5 * (hi - lo));
      });
  const CollisionFreeIk solved =
      solveIkCollisionFree(robot, &collision, sdf, targets, home, 1e-3, 0.005, 8);
  EXPECT_TRUE(solved.ik.success);
  EXPECT_TRUE(solved.collisions.empty()) << solved.collisions.front().describe(env, 0.005);
  EXPECT_GE(solved.starts, 2);
  EXPECT_LT((robot.toolPositions(solved.ik.joints)[0] - targets[0]).norm(), 1e-3);
}

TEST(RobotCollision, ALinkMeshWithAHoleIsBadInput) {
  const fs::path dir = fs::temp_directory_path() / "augscope_robot_collision_test";
  fs::remove_all(dir);
  fs::create_directories(dir);
  for (const auto& entry :
       fs::directory_iterator(fs::path(AUGSCOPE_SOURCE_DIR_PATH) / "assets/robot")) {
    fs::copy_file(entry.path(), dir / entry.path().filename());
  }
  // Drop the last face of the forearm mesh: a hole.
  std::ifstream in(dir / "forearm.obj");
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  in.close();
  for (size_t i = lines.size(); i-- > 0;) {
    if (lines[i].rfind("f ", 0) == 0) {
      lines.erase(lines.begin() + static_cast<long>(i));
      break;
    }
  }
  std::ofstream out(dir / "forearm.obj");
  for (const std::string& line : lines) out << line << "\n";
  out.close();
  RobotSpec spec = testing_common::bundledRobotSpec();
  spec.urdf = dir / "bimanual.urdf";
  const RobotModel robot = RobotModel::load(spec);
  TriangleMesh far;
  addBoxMinMax(far, Eigen::Vector3d(-1, -1, -6), Eigen::Vector3d(1, 1, -5));
  const EnvironmentGeometry env({&far}, {"far"});
  try {
    const RobotCollision collision(robot, env);
    FAIL() << "a link mesh with a hole was accepted";
  } catch (const core::InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("bimanual.urdf"), std::string::npos) << what;
    EXPECT_NE(what.find("forearm.obj"), std::string::npos) << what;
    EXPECT_NE(what.find("not watertight"), std::string::npos) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
  }
  fs::remove_all(dir);
}

// The grid filter may skip FCL only for links FCL finds clear. Oracle: the same RobotCollision
// without the grid, i.e. FCL on every link. Configurations: the bundled recordings' joints, each
// state jittered many times (uniform ±0.3 rad per joint, clamped into the limits), so that arms
// reach into, along and away from the engine bay. For every configuration and two margins:
// no geometry the filter certifies belongs to a link FCL finds within the margin, and the
// collisions are the same with and without the filter. The set must hold enough hard cases:
// colliding links, and certified links that FCL puts within 5 cm of the margin.
// Every state of the bundled recordings, in directory order: its recording's file name and its
// joints in the robot's order.
struct RecordedState {
  std::string file;
  std::vector<double> joints;
};
void bundledRecordedStates(const testing_common::BundledBay& bay, std::vector<RecordedState>* out) {
  const RobotModel& robot = *bay.robot;
  for (const auto& entry :
       fs::directory_iterator(testing_common::sourceDir() / "assets/examples")) {
    if (entry.path().extension() != ".json") continue;
    const Example example = loadExample(entry.path(), bay.scene.rope.points);
    for (const State& state : example.states) {
      RecordedState r{entry.path().filename().string(), {}};
      for (const std::string& name : robot.jointNames()) {
        const auto it = std::find(example.joint_names.begin(), example.joint_names.end(), name);
        ASSERT_NE(it, example.joint_names.end()) << entry.path() << " " << name;
        r.joints.push_back(state.joints.at(static_cast<size_t>(it - example.joint_names.begin())));
      }
      out->push_back(std::move(r));
    }
  }
}

TEST(RobotCollision, TheGridFilterSkipsOnlyLinksFclFindsClear) {
  const testing_common::BundledBay& bay = testing_common::bundledBay();
  const RobotModel& robot = *bay.robot;
  const RobotCollision fcl_only(robot, *bay.geometry);
  const std::vector<VisualGeometry> geometry = robot.collisionGeometry();
  std::map<std::string, int> geometries_of;
  for (const VisualGeometry& g : geometry) ++geometries_of[g.link];

  std::vector<RecordedState> recorded;
  ASSERT_NO_FATAL_FAILURE(bundledRecordedStates(bay, &recorded));
  ASSERT_GE(recorded.size(), 20u);

  std::mt19937_64 rng(16);
  std::uniform_real_distribution<double> jitter(-0.3, 0.3);
  int configurations = 0, colliding = 0, certified = 0, certified_near = 0;
  for (int round = 0; round < 30; ++round) {
    for (const RecordedState& base : recorded) {
      std::vector<double> q = base.joints;
      for (size_t j = 0; j < q.size(); ++j) {
        q[j] = std::clamp(q[j] + jitter(rng), robot.joints()[j].lower, robot.joints()[j].upper);
      }
      ++configurations;
      for (const double margin : {0.005, 0.02}) {
        const std::string where =
            "configuration " + std::to_string(configurations) + " margin " + std::to_string(margin);
        // FCL's distance of every link within margin + 5 cm.
        std::map<std::string, double> distance;
        for (const LinkCollision& c : fcl_only.collisions(q, margin + 0.05))
          distance[c.link] = c.distance;
        const std::vector<bool> clear = bay.collision->certifiedClear(q, margin);
        ASSERT_EQ(clear.size(), geometry.size());
        for (size_t i = 0; i < geometry.size(); ++i) {
          const auto it = distance.find(geometry[i].link);
          if (it != distance.end() && it->second < margin) ++colliding;
          if (!clear[i]) continue;
          ++certified;
          if (it == distance.end()) continue;
          // The link's distance is its closest geometry's; with one geometry it is this one's.
          if (geometries_of[geometry[i].link] == 1) {
            EXPECT_GE(it->second, margin) << where << ": " << geometry[i].link;
          }
          ++certified_near;
        }
        const std::vector<LinkCollision> with = bay.collision->collisions(q, margin);
        const std::vector<LinkCollision> without = fcl_only.collisions(q, margin);
        ASSERT_EQ(with.size(), without.size()) << where;
        for (size_t k = 0; k < with.size(); ++k) {
          EXPECT_EQ(with[k].link, without[k].link) << where;
          EXPECT_EQ(with[k].part, without[k].part) << where;
          EXPECT_EQ(with[k].distance, without[k].distance) << where;
        }
      }
    }
  }
  std::printf("%d configurations: %d colliding links, %d certified clear (%d within 5 cm)\n",
              configurations, colliding, certified, certified_near);
  EXPECT_GE(colliding, 200);
  EXPECT_GE(certified, 1000);
  EXPECT_GE(certified_near, 200);
}

// Clearance IK skips groups of link points the grid's Lipschitz bound puts beyond
// margin + influence. Oracle: the same task without lipschitz_radius, which evaluates every point.
// Targets: the bundled recordings' tool positions moved up to 5 cm, seeded from the recorded
// joints, 3 jittered draws per state. The solutions must be the same to the bit, and the reported
// clearance the same wherever it is below margin + influence (elsewhere a lower bound of it, at
// least margin + influence). The set must hold cases where the clearance task was active (a point
// within margin + influence) and cases where a skipped group decided the reported clearance.
TEST(RobotCollision, ClearanceIkSkipsOnlyPointsThatCannotEnterTheTask) {
  const testing_common::BundledBay& bay = testing_common::bundledBay();
  const RobotModel& robot = *bay.robot;
  const double margin = bay.scene.robot.collision_margin;
  const IkClearance skipping = bay.collision->clearance(bay.sdf, margin);
  ASSERT_TRUE(static_cast<bool>(skipping.lipschitz_radius));
  IkClearance every_point = skipping;
  every_point.lipschitz_radius = nullptr;
  const double limit = skipping.margin + skipping.influence;

  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> offset(-0.05, 0.05);
  IkOptions options;
  options.max_iterations = 120;
  std::vector<RecordedState> recorded;
  ASSERT_NO_FATAL_FAILURE(bundledRecordedStates(bay, &recorded));
  int cases = 0, active = 0, decided_by_skip = 0;
  for (const RecordedState& state : recorded) {
    const std::vector<double>& seed = state.joints;
    for (int draw = 0; draw < 3; ++draw) {
      std::array<Eigen::Vector3d, 2> targets = robot.toolPositions(seed);
      for (Eigen::Vector3d& t : targets)
        t += Eigen::Vector3d(offset(rng), offset(rng), offset(rng));
      const IkResult a = robot.solveIk(targets, seed, 1e-4, options, &skipping);
      const IkResult b = robot.solveIk(targets, seed, 1e-4, options, &every_point);
      const std::string who = state.file + " draw " + std::to_string(draw);
      ++cases;
      ASSERT_EQ(a.joints, b.joints) << who;
      EXPECT_EQ(a.error, b.error) << who;
      EXPECT_EQ(a.iterations, b.iterations) << who;
      EXPECT_EQ(a.success, b.success) << who;
      for (int arm = 0; arm < 2; ++arm) {
        if (b.clearance[arm] < limit) {
          ++active;
          EXPECT_EQ(a.clearance[arm], b.clearance[arm]) << who << " arm " << arm;
        } else {
          EXPECT_GE(a.clearance[arm], limit) << who << " arm " << arm;
          EXPECT_LE(a.clearance[arm], b.clearance[arm]) << who << " arm " << arm;
          decided_by_skip += a.clearance[arm] == limit && b.clearance[arm] > limit;
        }
      }
    }
  }
  std::printf("%d IK cases: %d arms with an active clearance task, %d decided by a skipped group\n",
              cases, active, decided_by_skip);
  EXPECT_GE(active, 20);
  EXPECT_GE(decided_by_skip, 20);
}

}  // namespace
}  // namespace augment
