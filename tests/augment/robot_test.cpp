// Tests of RobotModel on the bundled bimanual robot (assets/robot/bimanual.urdf): loading, forward
// kinematics against hand computations and joint-axis geometry, IK round trips, the reach region
// the scene needs, unreachable targets and bad URDF inputs.
#include "augment/robot.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <random>
#include <thread>

#include "common/bundled_robot.h"
#include "core/input_error.h"

namespace augment {
namespace {

using testing_common::sourceDir;

const RobotModel& bundled() {
  static const RobotModel robot = RobotModel::load(testing_common::bundledRobotSpec());
  return robot;
}

// Numbers of tools/gen_robot.cpp.
constexpr double kShoulderX = 0.17, kShoulderY = 0.25, kShoulderZ = 1.15;
constexpr double kUpperArm = 0.55, kForearm = 0.50, kTool = 0.22;
constexpr double kHomeShoulder = 0.4, kHomeElbow = -2.3, kHomeWrist = 1.5;

std::vector<double> randomJoints(const RobotModel& robot, std::mt19937& rng, double margin) {
  std::vector<double> q;
  for (const auto& j : robot.joints()) {
    const double m = margin * (j.upper - j.lower);
    q.push_back(std::uniform_real_distribution<double>(j.lower + m, j.upper - m)(rng));
  }
  return q;
}

TEST(RobotTest, LoadsBundledUrdfWithFourteenLimitedJoints) {
  const RobotModel& robot = bundled();
  ASSERT_EQ(robot.jointCount(), 14);
  const auto names = robot.jointNames();
  for (int k = 0; k < 7; ++k) {
    EXPECT_EQ(names[k], "left_joint_" + std::to_string(k + 1));
    EXPECT_EQ(names[7 + k], "right_joint_" + std::to_string(k + 1));
    EXPECT_EQ(robot.jointIndex(names[7 + k]), 7 + k);
  }
  EXPECT_EQ(robot.jointIndex("torso_joint"), -1);  // fixed
  EXPECT_EQ(robot.armOffset(0), 0);
  EXPECT_EQ(robot.armOffset(1), 7);
  EXPECT_EQ(robot.armJointCount(1), 7);
  for (const auto& j : robot.joints()) {
    EXPECT_LT(j.lower, j.upper) << j.name;
    EXPECT_LE(j.upper - j.lower, 2 * M_PI) << j.name;
  }
  // Elbow: physically from -2.7 (folded, forearm down) to 0.1 rad (slightly over-straight), zero
  // at the -2.3 ready bend.
  EXPECT_NEAR(robot.joints()[3].lower, -2.7 - kHomeElbow, 1e-12);
  EXPECT_NEAR(robot.joints()[3].upper, 0.1 - kHomeElbow, 1e-12);
  // Abduction limits are mirrored between the arms.
  EXPECT_NEAR(robot.joints()[1].lower, -robot.joints()[8].upper, 1e-12);
  EXPECT_NEAR(robot.joints()[1].upper, -robot.joints()[8].lower, 1e-12);
  EXPECT_TRUE(robot.withinLimits(robot.homeJoints()));
  EXPECT_EQ(robot.homeJoints(), std::vector<double>(14, 0.0));
}

TEST(RobotTest, ForwardKinematicsAtZeroMatchesHandComputation) {
  // At zero the arm lies in the plane x = shoulder x: upper arm at 0.4 rad above the horizontal,
  // forearm at 0.4 - 2.3 = -1.9 (down and slightly back), hand at -1.9 + 1.5 = -0.4.
  const double a = kHomeShoulder, b = a + kHomeElbow, c = b + kHomeWrist;
  const double dy = kUpperArm * std::cos(a) + kForearm * std::cos(b) + kTool * std::cos(c);
  const double dz = kUpperArm * std::sin(a) + kForearm * std::sin(b) + kTool * std::sin(c);
  const auto tools = bundled().toolPositions(std::vector<double>(14, 0.0));
  const Eigen::Vector3d left(-kShoulderX, -0.15 + kShoulderY + dy, -0.6 + kShoulderZ + dz);
  const Eigen::Vector3d right(kShoulderX, left.y(), left.z());
  EXPECT_LT((tools[0] - left).norm(), 1e-12) << tools[0].transpose() << " vs " << left.transpose();
  EXPECT_LT((tools[1] - right).norm(), 1e-12) << tools[1].transpose();
  // The ready pose has the tools low in the bay, beside the engine's front.
  EXPECT_NEAR(left.y(), 0.6476, 1e-4);
  EXPECT_NEAR(left.z(), 0.2054, 1e-4);
}

TEST(RobotTest, StraightArmMatchesHandComputation) {
  // Straighten the left arm's elbow to physical 0 (q4 = 2.3) and the wrist to 0 (q6 = -1.5): the
  // whole arm then points along the upper arm, 0.4 rad above the horizontal, 1.27 m long.
  std::vector<double> q(14, 0.0);
  q[3] = -kHomeElbow;
  q[5] = -kHomeWrist;
  const auto tools = bundled().toolPositions(q);
  const double L = kUpperArm + kForearm + kTool;
  const Eigen::Vector3d expected(-kShoulderX, -0.15 + kShoulderY + L * std::cos(kHomeShoulder),
                                 -0.6 + kShoulderZ + L * std::sin(kHomeShoulder));
  EXPECT_LT((tools[0] - expected).norm(), 1e-12) << tools[0].transpose();
  // Abduct that straight arm by +pi/2 about the upper arm's normal: it then points along -x.
  q[1] = M_PI / 2;
  const Eigen::Vector3d sideways(-kShoulderX - L, -0.15 + kShoulderY, -0.6 + kShoulderZ);
  EXPECT_LT((bundled().toolPositions(q)[0] - sideways).norm(), 1e-12)
      << bundled().toolPositions(q)[0].transpose();
}

// Moving joint k by theta rotates the tool about that joint's axis line. The axis comes from the
// visuals' link frames (an independent tree walk over the URDF), the tool from the KDL chain.
TEST(RobotTest, EachJointRotatesToolAboutItsAxis) {
  const RobotModel& robot = bundled();
  std::mt19937 rng(7);
  // Joint axes in their child link frames: 1, 4, 6 about x; 2 about z; 3, 5, 7 about y.
  const Eigen::Vector3d axes[7] = {Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitZ(),
                                   Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitX(),
                                   Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitX(),
                                   Eigen::Vector3d::UnitY()};
  for (int trial = 0; trial < 5; ++trial) {
    const std::vector<double> q = randomJoints(robot, rng, 0.1);
    const auto vis = robot.visuals(q);
    const auto tools = robot.toolPositions(q);
    for (int arm = 0; arm < 2; ++arm) {
      for (int k = 0; k < 7; ++k) {
        const std::string link =
            std::string(arm ? "right" : "left") + "_link_" + std::to_string(k + 1);
        const auto it = std::find_if(vis.begin(), vis.end(),
                                     [&](const auto& v) { return v.first.link == link; });
        ASSERT_NE(it, vis.end()) << link;
        const Eigen::Isometry3d X_WL = it->second * it->first.X_LG.inverse();
        const Eigen::Vector3d axis = X_WL.linear() * axes[k], origin = X_WL.translation();
        const double theta = 0.3;
        std::vector<double> moved = q;
        moved[7 * arm + k] += theta;
        const Eigen::Vector3d expected =
            Eigen::AngleAxisd(theta, axis) * (tools[arm] - origin) + origin;
        EXPECT_LT((robot.toolPositions(moved)[arm] - expected).norm(), 1e-12) << link;
      }
    }
  }
}

TEST(RobotTest, VisualsAgreeWithToolFrames) {
  const RobotModel& robot = bundled();
  std::mt19937 rng(3);
  const std::vector<double> q = randomJoints(robot, rng, 0.0);
  const auto vis = robot.visuals(q);
  EXPECT_EQ(vis.size(), 2u + 2u * 7u);  // pedestal, torso, 7 links per arm (the tools have none)
  for (const auto& [g, X_WG] : vis) {
    EXPECT_EQ(g.kind, VisualGeometry::Kind::kMesh);
    EXPECT_TRUE(std::filesystem::is_regular_file(g.mesh)) << g.mesh;
    EXPECT_TRUE(g.mesh.is_absolute());
    EXPECT_EQ(g.size, Eigen::Vector3d::Ones());  // mesh scale
  }
  for (int arm = 0; arm < 2; ++arm) {
    const std::string link = arm ? "right_link_7" : "left_link_7";
    const auto it =
        std::find_if(vis.begin(), vis.end(), [&](const auto& v) { return v.first.link == link; });
    ASSERT_NE(it, vis.end());
    EXPECT_EQ(it->first.mesh.filename(), "gripper.obj");
    EXPECT_NEAR(it->first.color.x(), 0.2f, 1e-6);  // gripper_dark material
    const Eigen::Vector3d tip = it->second * Eigen::Vector3d(0, kTool, 0);
    EXPECT_LT((tip - robot.toolPositions(q)[arm]).norm(), 1e-12);
    EXPECT_LT((robot.toolPose(arm, q).linear() - it->second.linear()).norm(), 1e-12);
  }
  // The base pose is applied: the pedestal sits at X_WB.
  EXPECT_LT((vis[0].second.translation() - Eigen::Vector3d(0, -0.15, -0.6)).norm(), 1e-12);
}

TEST(RobotTest, IkRoundTripFromPerturbedSeed) {
  const RobotModel& robot = bundled();
  std::mt19937 rng(42);
  std::normal_distribution<double> noise(0.0, 0.15);
  const double tol = 1e-3;
  int solved = 0;
  const int trials = 300;
  for (int t = 0; t < trials; ++t) {
    const std::vector<double> truth = randomJoints(robot, rng, 0.05);
    const auto targets = robot.toolPositions(truth);
    std::vector<double> seed = truth;
    for (double& s : seed) s += noise(rng);
    const IkResult r = robot.solveIk(targets, seed, tol);
    EXPECT_TRUE(robot.withinLimits(r.joints));
    const auto reached = robot.toolPositions(r.joints);
    for (int arm = 0; arm < 2; ++arm) {
      // The reported error is the true distance of the returned joints.
      EXPECT_NEAR((reached[arm] - targets[arm]).norm(), r.error[arm], 1e-12);
    }
    if (r.success) {
      ++solved;
      EXPECT_LT(r.error[0], tol);
      EXPECT_LT(r.error[1], tol);
    }
  }
  EXPECT_GE(solved, trials * 98 / 100) << solved << " of " << trials;
}

// The optimizer's case: targets moved by up to 0.3 m from a solved state, seeded with its joints.
TEST(RobotTest, IkTracksMovedTargetsFromPreviousSolution) {
  const RobotModel& robot = bundled();
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0, 1);
  auto inRegion = [&](int arm) {
    const double x0 = arm == 0 ? -0.45 : -0.15;
    return Eigen::Vector3d(x0 + 0.6 * u(rng), 0.2 + 0.9 * u(rng), 0.6 * u(rng));
  };
  int solved = 0, trials = 0;
  for (int t = 0; t < 200; ++t) {
    const std::array<Eigen::Vector3d, 2> start{inRegion(0), inRegion(1)};
    const IkResult first = robot.solveIkFromHome(start, 1e-3);
    if (!first.success) continue;
    std::array<Eigen::Vector3d, 2> moved;
    const Eigen::Vector3d shift = Eigen::Vector3d::Random().normalized() * 0.3 * u(rng);
    for (int arm = 0; arm < 2; ++arm) {
      moved[arm] = start[arm] + shift;
      moved[arm].x() = std::clamp(moved[arm].x(), arm == 0 ? -0.45 : -0.15, arm == 0 ? 0.15 : 0.45);
      moved[arm].y() = std::clamp(moved[arm].y(), 0.2, 1.1);
      moved[arm].z() = std::clamp(moved[arm].z(), 0.0, 0.6);
    }
    ++trials;
    const IkResult r = robot.solveIk(moved, first.joints, 1e-3);
    if (r.success) ++solved;
    EXPECT_TRUE(robot.withinLimits(r.joints));
  }
  EXPECT_GE(trials, 190);
  EXPECT_GE(solved, trials * 97 / 100) << solved << " of " << trials;
}

// The reach region of the engine-bay scene, per arm, from home (recordings have no seed).
TEST(RobotTest, ReachesTheEngineBayRegion) {
  const RobotModel& robot = bundled();
  const auto home_tools = robot.toolPositions(robot.homeJoints());
  int reached = 0, total = 0;
  double worst = 0;
  Eigen::Vector3d worst_point = Eigen::Vector3d::Zero();
  for (int arm = 0; arm < 2; ++arm) {
    const double x0 = arm == 0 ? -0.45 : -0.15;
    for (int ix = 0; ix <= 6; ++ix) {
      for (int iy = 0; iy <= 9; ++iy) {
        for (int iz = 0; iz <= 6; ++iz) {
          const Eigen::Vector3d p(x0 + 0.1 * ix, 0.2 + 0.1 * iy, 0.1 * iz);
          std::array<Eigen::Vector3d, 2> targets = home_tools;
          targets[arm] = p;
          const IkResult r = robot.solveIkFromHome(targets, 1e-3);
          ++total;
          if (r.error[arm] < 1e-3) {
            ++reached;
          } else if (r.error[arm] > worst) {
            worst = r.error[arm];
            worst_point = p;
          }
        }
      }
    }
  }
  const double fraction = double(reached) / total;
  std::printf(
      "reach region: %d of %d grid points (%.1f%%), worst miss %.3f m at (%.2f %.2f %.2f)\n",
      reached, total, 100 * fraction, worst, worst_point.x(), worst_point.y(), worst_point.z());
  EXPECT_GE(fraction, 0.95);
}

// Low points beside the engine, where the rope is pulled under it: all reachable.
TEST(RobotTest, ReachesLowPointsBesideTheEngine) {
  const RobotModel& robot = bundled();
  for (double z : {0.02, 0.06, 0.1}) {
    for (double y : {0.5, 0.65, 0.8, 0.95, 1.1}) {
      const std::array<Eigen::Vector3d, 2> targets{Eigen::Vector3d(-0.3, y, z),
                                                   Eigen::Vector3d(0.3, y, z)};
      const IkResult r = robot.solveIkFromHome(targets, 1e-3);
      EXPECT_TRUE(r.success) << "y " << y << " z " << z << ": " << r.error[0] << " " << r.error[1];
    }
  }
}

TEST(RobotTest, UnreachableTargetFailsWithFiniteResidual) {
  const RobotModel& robot = bundled();
  const auto home_tools = robot.toolPositions(robot.homeJoints());
  // The left target is 2 m in front of the bay; the right one is reachable.
  const std::array<Eigen::Vector3d, 2> targets{Eigen::Vector3d(-0.2, 2.8, 0.3),
                                               Eigen::Vector3d(0.2, 0.6, 0.2)};
  const IkResult r = robot.solveIk(targets, robot.homeJoints(), 1e-3);
  EXPECT_FALSE(r.success);
  EXPECT_TRUE(std::isfinite(r.error[0]));
  // Shoulder to target is ~2.66 m and the arm reaches 1.27 m: the residual is at least 1.3 m,
  // and the stretched arm gets close to that bound.
  const Eigen::Vector3d shoulder(-kShoulderX, -0.15 + kShoulderY, -0.6 + kShoulderZ);
  const double bound = (targets[0] - shoulder).norm() - (kUpperArm + kForearm + kTool);
  EXPECT_GE(r.error[0], bound - 1e-9);
  EXPECT_LT(r.error[0], bound + 0.02);
  EXPECT_LT(r.error[1], 1e-3);
  EXPECT_TRUE(robot.withinLimits(r.joints));
  EXPECT_LT(r.error[0], (home_tools[0] - targets[0]).norm());
}

TEST(RobotTest, IkFromHomeIsDeterministic) {
  const RobotModel& robot = bundled();
  const std::array<Eigen::Vector3d, 2> targets{Eigen::Vector3d(-0.4, 1.05, 0.05),
                                               Eigen::Vector3d(0.1, 0.25, 0.55)};
  const IkResult a = robot.solveIkFromHome(targets, 1e-4);
  const IkResult b = robot.solveIkFromHome(targets, 1e-4);
  EXPECT_TRUE(a.success);
  EXPECT_EQ(a.joints, b.joints);
  EXPECT_EQ(a.iterations, b.iterations);
}

// robot.h promises that const methods may run concurrently: IK and FK from two threads at once
// give exactly the serial answers. (KDL's Joint::pose memoizes the last angle in mutable members;
// sharing one KDL::Chain between threads made results depend on the interleaving.)
TEST(RobotTest, ConcurrentIkGivesTheSerialResults) {
  const RobotModel& robot = bundled();
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0, 1);
  constexpr int kTargets = 1500;
  std::vector<std::array<Eigen::Vector3d, 2>> targets;
  for (int t = 0; t < kTargets; ++t) {
    targets.push_back({Eigen::Vector3d(-0.45 + 0.6 * u(rng), 0.2 + 0.9 * u(rng), 0.6 * u(rng)),
                       Eigen::Vector3d(-0.15 + 0.6 * u(rng), 0.2 + 0.9 * u(rng), 0.6 * u(rng))});
  }
  const std::vector<double> home = robot.homeJoints();
  auto solveAll = [&](std::vector<std::vector<double>>& joints) {
    joints.clear();
    for (const auto& target : targets) {
      const IkResult r = robot.solveIk(target, home, 1e-4);
      joints.push_back(r.joints);
      const auto tools = robot.toolPositions(r.joints);
      joints.back().insert(joints.back().end(), tools[0].data(), tools[0].data() + 3);
    }
  };
  std::vector<std::vector<double>> serial;
  solveAll(serial);
  std::vector<std::vector<double>> a, b;
  std::thread other([&] { solveAll(b); });
  solveAll(a);
  other.join();
  int mismatches = 0;
  for (int t = 0; t < kTargets; ++t) mismatches += (a[t] != serial[t]) + (b[t] != serial[t]);
  EXPECT_EQ(mismatches, 0) << "of " << 2 * kTargets << " concurrent solves";
}

// ---- bad inputs ------------------------------------------------------------------------------

std::filesystem::path writeTemp(const std::string& name, const std::string& text) {
  const std::filesystem::path p = std::filesystem::path(testing::TempDir()) / name;
  std::ofstream(p) << text;
  return p;
}

void expectInputError(const RobotSpec& spec, const std::string& part) {
  try {
    RobotModel::load(spec);
    ADD_FAILURE() << "no error for " << spec.urdf;
  } catch (const core::InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(spec.urdf.filename().string()), std::string::npos) << what;
    EXPECT_NE(what.find(part), std::string::npos) << what;
  }
}

// A one-joint arm per side; `joint` replaces the left joint's type and limit.
std::string tinyUrdf(const std::string& left_joint) {
  return "<robot name='t'><link name='base'/>"
         "<link name='l1'/><link name='left_tool'/><link name='r1'/><link name='right_tool'/>" +
         left_joint +
         "<joint name='lt' type='fixed'><parent link='l1'/><child link='left_tool'/></joint>"
         "<joint name='rj' type='revolute'><parent link='base'/><child link='r1'/>"
         "<axis xyz='0 0 1'/><limit lower='-1' upper='1' effort='1' velocity='1'/></joint>"
         "<joint name='rt' type='fixed'><parent link='r1'/><child link='right_tool'/></joint>"
         "</robot>";
}

TEST(RobotTest, TinyUrdfLoads) {
  RobotSpec spec = testing_common::bundledRobotSpec();
  spec.urdf = writeTemp("tiny_ok.urdf",
                        tinyUrdf("<joint name='lj' type='revolute'><parent link='base'/>"
                                 "<child link='l1'/><axis xyz='0 0 1'/>"
                                 "<limit lower='-2' upper='2' effort='1' velocity='1'/></joint>"));
  const RobotModel robot = RobotModel::load(spec);
  EXPECT_EQ(robot.jointNames(), (std::vector<std::string>{"lj", "rj"}));
  EXPECT_DOUBLE_EQ(robot.joints()[0].lower, -2);
}

TEST(RobotTest, BadUrdfInputsNameTheFile) {
  RobotSpec spec = testing_common::bundledRobotSpec();
  spec.urdf = std::filesystem::path(testing::TempDir()) / "does_not_exist.urdf";
  expectInputError(spec, "cannot open");

  spec.urdf = writeTemp("malformed.urdf", "<robot name='x'><link name='a'>");
  expectInputError(spec, "parse failed");

  spec.urdf = writeTemp("not_a_robot.urdf", "<?xml version='1.0'?><plant/>");
  expectInputError(spec, "parse failed");

  spec = testing_common::bundledRobotSpec();
  spec.grippers[1].link = "right_hand";
  expectInputError(spec, "'right_hand' not found");

  spec = testing_common::bundledRobotSpec();
  spec.grippers[0].link = "base_link";  // the root: no chain
  expectInputError(spec, "no chain");

  spec = testing_common::bundledRobotSpec();
  spec.urdf = writeTemp("continuous.urdf",
                        tinyUrdf("<joint name='lj' type='continuous'><parent link='base'/>"
                                 "<child link='l1'/><axis xyz='0 0 1'/></joint>"));
  expectInputError(spec, "'lj' has no finite limits");

  spec.urdf = writeTemp("empty_range.urdf",
                        tinyUrdf("<joint name='lj' type='revolute'><parent link='base'/>"
                                 "<child link='l1'/><axis xyz='0 0 1'/>"
                                 "<limit lower='1' upper='1' effort='1' velocity='1'/></joint>"));
  expectInputError(spec, "'lj' has no finite limits");

  std::string with_mesh = tinyUrdf(
      "<joint name='lj' type='revolute'><parent link='base'/><child link='l1'/>"
      "<axis xyz='0 0 1'/><limit lower='-1' upper='1' effort='1' velocity='1'/></joint>");
  const std::string base = "<link name='base'/>";
  with_mesh.replace(with_mesh.find(base), base.size(),
                    "<link name='base'><visual><geometry><mesh filename='nowhere.obj'/></geometry>"
                    "</visual></link>");
  spec.urdf = writeTemp("missing_mesh.urdf", with_mesh);
  expectInputError(spec, "nowhere.obj");
}

// urdfdom passes the text of some values it cannot parse to printf as the format; with a "%n" in
// a mass, a box size or an origin the process crashed (a segfault, or glibc's "%n in writable
// segment" abort) instead of refusing the file.
TEST(RobotTest, PercentSignsAreRefusedBeforeUrdfdomReadsThem) {
  RobotSpec spec = testing_common::bundledRobotSpec();
  const std::string joint =
      "<joint name='lj' type='revolute'><parent link='base'/><child link='l1'/>"
      "<axis xyz='0 0 1'/><limit lower='-1' upper='1' effort='1' velocity='1'/></joint>";
  const std::string base = "<link name='base'/>";
  const std::string bases[] = {
      "<link name='base'><inertial><mass value='x%s%s%n'/></inertial></link>",
      "<link name='base'><visual><geometry><box size='1 %s%s%n 2'/></geometry></visual></link>",
      "<link name='base'><visual><origin xyz='0 0 %n'/><geometry><sphere radius='1'/>"
      "</geometry></visual></link>"};
  int refused = 0;
  for (const std::string& bad_base : bases) {
    std::string text = tinyUrdf(joint);
    text.replace(text.find(base), base.size(), bad_base);
    spec.urdf = writeTemp("percent_" + std::to_string(refused) + ".urdf", text);
    expectInputError(spec, "'%' on line 1");
    ++refused;
  }
  EXPECT_EQ(refused, 3);
}

}  // namespace
}  // namespace augment
