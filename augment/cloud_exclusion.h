// Cloud exclusion: which points of a depth camera's cloud are not the rope because they lie inside
// the environment or a gripper link (cloud_filter.h step 2). Environment: the scene's signed
// distance field is below -environment_margin (the margin absorbs the grid's interpolation error
// and the camera's noise, so the rope's own points where it rests on a surface stay). Grippers: the
// collision geometry of each arm's gripper link, the link geometry whose local bounding box holds
// the tool point (at the robot's home joints), posed at the state's joints; a point is inside a
// mesh when a ray along the geometry's +z crosses it an odd number of times, inside a box,
// cylinder or sphere by its extent.
#pragma once

#include <functional>
#include <vector>

#include "augment/mesh.h"
#include "augment/robot.h"
#include "augment/sdf.h"

namespace augment {

class CloudExclusion {
 public:
  // sdf and robot may be null (nothing excluded for them); they must outlive this object.
  CloudExclusion(const SignedDistanceField* sdf, double environment_margin,
                 const RobotModel* robot);
  // The predicate for one state, joints in RobotModel::jointNames order.
  std::function<bool(const Eigen::Vector3d&)> forState(const std::vector<double>& joints) const;
  const SignedDistanceField* environment() const { return sdf_; }
  int gripperGeometries() const { return static_cast<int>(grippers_.size()); }

 private:
  struct Geometry {
    int index = 0;  // into RobotModel::collisionGeometry()
    VisualGeometry shape;
    TriangleMesh mesh;       // kMesh: scaled, in the geometry frame
    Eigen::Vector3d lo, hi;  // local bounding box
  };
  static bool inside(const Geometry& g, const Eigen::Vector3d& p_G);
  const SignedDistanceField* sdf_;
  double margin_;
  const RobotModel* robot_;
  std::vector<Geometry> grippers_;
};

}  // namespace augment
