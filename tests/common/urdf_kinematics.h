// forwardKinematicsFromUrdf: the world pose of every link and visual of a URDF robot, computed
// from the XML alone (read with TinyXML, not urdfdom; no KDL), to check augment::RobotModel's
// kinematics against an independent implementation.
//
// Conventions (URDF specification):
// - X_WL(root) = X_WB, the root being the one link that is no joint's child;
//   X_WL(child) = X_WL(parent) · X_origin · motion(axis, q) for the joint between them, where
//   X_origin is the joint's <origin xyz rpy> (R = Rz(yaw)·Ry(pitch)·Rx(roll)), motion is a rotation
//   by q about the unit axis for revolute and continuous joints, a translation q·axis for
//   prismatic ones and the identity for fixed ones. <axis> defaults to (1, 0, 0), <origin> to the
//   identity.
// - X_WG(visual) = X_WL(link) · X_LG, X_LG the visual's <origin>.
// - Movable joints not named in joint_names are at 0 clamped into their <limit> (RobotModel's
//   convention for joints outside its chains).
// Throws std::runtime_error naming the file for unreadable XML, a joint naming a missing link, a
// link with two parent joints, no single root, floating or planar joints, and for names in
// joint_names that are not movable joints of the file.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace testing_common {

struct UrdfVisualPose {
  std::string link;
  int index = 0;         // the visual's position among its link's <visual> elements
  std::string geometry;  // "mesh", "box", "cylinder" or "sphere"
  std::string mesh;      // the mesh's filename attribute as written (empty for primitives)
  Eigen::Isometry3d X_WG = Eigen::Isometry3d::Identity();
};

struct UrdfPoses {
  std::map<std::string, Eigen::Isometry3d> X_WL;  // every link
  std::vector<UrdfVisualPose> visuals;            // in file order
};

UrdfPoses forwardKinematicsFromUrdf(const std::filesystem::path& urdf,
                                    const Eigen::Isometry3d& X_WB,
                                    const std::vector<std::string>& joint_names,
                                    const std::vector<double>& joint_values);

}  // namespace testing_common
