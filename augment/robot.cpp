// RobotModel: urdfdom parsing, our own urdf→KDL chain conversion (ROS's kdl_parser would pull in
// roscpp), FK, visuals and the damped-least-squares position IK described in robot.h.
#include "augment/robot.h"

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <kdl/frames.hpp>
#include <kdl/jacobian.hpp>
#include <kdl/jntarray.hpp>
#include <kdl/joint.hpp>
#include <kdl/segment.hpp>
#include <limits>
#include <mutex>
#include <sstream>
#include <unordered_map>

#include "core/input_error.h"

namespace augment {

namespace {

const char* const kArmName[2] = {"left", "right"};
constexpr int kMaxArmJoints = 16;  // IK works on fixed-capacity vectors: no heap in the loop
using ArmVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxArmJoints, 1>;
using ArmJacobian = Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, kMaxArmJoints>;

// Collects urdfdom's console_bridge errors while parsing, so they can go into the core::InputError.
class CapturingOutput : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR && first_error.empty())
      first_error = text;
  }
  std::string first_error;
};

Eigen::Isometry3d toEigen(const urdf::Pose& pose) {
  double x, y, z, w;
  pose.rotation.getQuaternion(x, y, z, w);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::Quaterniond(w, x, y, z).normalized().toRotationMatrix();
  X.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  return X;
}

KDL::Frame toKdl(const urdf::Pose& pose) {
  double x, y, z, w;
  pose.rotation.getQuaternion(x, y, z, w);
  return KDL::Frame(KDL::Rotation::Quaternion(x, y, z, w),
                    KDL::Vector(pose.position.x, pose.position.y, pose.position.z));
}

bool movable(int type) {
  return type == urdf::Joint::REVOLUTE || type == urdf::Joint::PRISMATIC ||
         type == urdf::Joint::CONTINUOUS;
}

// A joint as a KDL segment: the joint moves about/along its axis through its origin, both given
// in the parent link frame, then the origin transform leads to the child link frame. The result is
// X_parent_child(q) = X_origin * motion(axis, q), the URDF convention.
KDL::Segment toSegment(const urdf::Joint& joint) {
  const KDL::Frame X_PJ = toKdl(joint.parent_to_joint_origin_transform);
  const KDL::Vector axis = X_PJ.M * KDL::Vector(joint.axis.x, joint.axis.y, joint.axis.z);
  switch (joint.type) {
    case urdf::Joint::REVOLUTE:
    case urdf::Joint::CONTINUOUS:
      return KDL::Segment(joint.child_link_name,
                          KDL::Joint(joint.name, X_PJ.p, axis, KDL::Joint::RotAxis), X_PJ);
    case urdf::Joint::PRISMATIC:
      return KDL::Segment(joint.child_link_name,
                          KDL::Joint(joint.name, X_PJ.p, axis, KDL::Joint::TransAxis), X_PJ);
    default:
      return KDL::Segment(joint.child_link_name, KDL::Joint(joint.name, KDL::Joint::None), X_PJ);
  }
}

// splitmix64: a tiny deterministic generator for the restart seeds.
uint64_t splitmix(uint64_t& state) {
  uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}
double uniform01(uint64_t& state) {
  return (splitmix(state) >> 11) * (1.0 / 9007199254740992.0);
}

// One URDF geometry element of a link (visual or collision); mesh paths resolve against the
// URDF's folder. The pose and colour are the caller's.
VisualGeometry geometryOf(const urdf::Geometry& geometry, const std::string& link,
                          const std::filesystem::path& folder, const std::filesystem::path& file) {
  VisualGeometry g;
  g.link = link;
  switch (geometry.type) {
    case urdf::Geometry::MESH: {
      const auto& mesh = static_cast<const urdf::Mesh&>(geometry);
      std::string name = mesh.filename;
      if (name.rfind("file://", 0) == 0) name = name.substr(7);
      if (name.find("://") != std::string::npos) {
        throw core::InputError(file, "link '" + link + "' mesh '" + mesh.filename +
                                         "': only plain or file:// paths are supported");
      }
      std::filesystem::path p = name;
      if (p.is_relative()) p = folder / p;
      p = std::filesystem::absolute(p).lexically_normal();
      std::error_code ec;
      if (!std::filesystem::is_regular_file(p, ec)) {
        throw core::InputError(file, "link '" + link + "' mesh '" + mesh.filename +
                                         "' not found (" + p.string() + ")");
      }
      g.kind = VisualGeometry::Kind::kMesh;
      g.mesh = p;
      g.size = Eigen::Vector3d(mesh.scale.x, mesh.scale.y, mesh.scale.z);
      break;
    }
    case urdf::Geometry::BOX: {
      const auto& box = static_cast<const urdf::Box&>(geometry);
      g.kind = VisualGeometry::Kind::kBox;
      g.size = Eigen::Vector3d(box.dim.x, box.dim.y, box.dim.z);
      break;
    }
    case urdf::Geometry::CYLINDER: {
      const auto& c = static_cast<const urdf::Cylinder&>(geometry);
      g.kind = VisualGeometry::Kind::kCylinder;
      g.size = Eigen::Vector3d(c.radius, c.length, 0);
      break;
    }
    case urdf::Geometry::SPHERE: {
      const auto& sphere = static_cast<const urdf::Sphere&>(geometry);
      g.kind = VisualGeometry::Kind::kSphere;
      g.size = Eigen::Vector3d(sphere.radius, 0, 0);
      break;
    }
  }
  return g;
}

}  // namespace

struct RobotModel::Impl {
  struct Arm {
    std::string tool;
    // Never evaluated itself, only copied: KDL::Joint::pose() memoizes the last angle and its
    // rotation in mutable members (KDL 1.5), so FK or Jacobians of a chain shared between threads
    // race and can return another thread's joint rotation. Every FK/IK call works on its own copy
    // (workChain()); the copy's cache starts from this chain's untouched initial state.
    KDL::Chain chain;
    int offset = 0;  // index of the chain's first joint in the joint vector
    int count = 0;
    // For each link the chain moves: the number of chain segments up to and including it (KDL's
    // seg_nr, whose FK and Jacobian are those of that link's frame).
    std::unordered_map<std::string, int> segments_to_link;
  };
  // One URDF link for the visuals walk; links are stored parents first.
  struct LinkNode {
    std::string name;
    int parent = -1;
    Eigen::Isometry3d X_PJ = Eigen::Isometry3d::Identity();  // joint origin in the parent link
    Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
    int type = urdf::Joint::FIXED;
    int joint = -1;          // index in the joint vector, -1 if fixed or outside the chains
    double fixed_value = 0;  // the value used for movable joints outside the chains
    std::vector<VisualGeometry> visuals;
    std::vector<VisualGeometry> collisions;  // <collision>, or the visuals when it has none
  };

  std::filesystem::path urdf;
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d X_BW = Eigen::Isometry3d::Identity();
  std::vector<JointInfo> joints;
  std::unordered_map<std::string, int> joint_index;
  std::array<Arm, 2> arms;
  std::vector<LinkNode> links;

  KDL::JntArray armJoints(int arm, const std::vector<double>& q) const {
    const Arm& a = arms[arm];
    KDL::JntArray out(a.count);
    for (int i = 0; i < a.count; ++i) out(i) = q[a.offset + i];
    return out;
  }

  // Pose of every link in the base frame (links order) for the given joints.
  std::vector<Eigen::Isometry3d> linkPoses(const std::vector<double>& q_all) const;

  // A private copy of an arm's chain for one call (see Arm::chain).
  KDL::Chain workChain(int arm) const { return arms[arm].chain; }

  // Position IK of one arm on `chain` (the caller's workChain(arm)). q holds the start on entry
  // and the best configuration on exit. Returns the residual error of that configuration.
  // The clearance task of one arm: its link points grouped by chain segment.
  struct ArmClearance {
    const IkClearance* settings = nullptr;
    // One link's points (the IkClearance's, which outlives the call), in groups
    // (IkClearance::lipschitz_radius; one group without it): group g is (*p_L)[begin[g],
    // begin[g + 1]), all within radius[g] of centre_L[g]. Point i's place in the IkClearance's
    // order, first_order + i, breaks ties in the closest-points sort.
    struct Segment {
      int seg_nr = 0;
      const std::vector<Eigen::Vector3d>* p_L = nullptr;
      int first_order = 0;
      std::vector<int> begin;
      std::vector<Eigen::Vector3d> centre_L;
      std::vector<double> radius;
    };
    std::vector<Segment> segments;
  };
  ArmClearance armClearance(int arm, const IkClearance* clearance) const;

  double solveArm(int arm, const KDL::Chain& chain, const KDL::Vector& target_B, KDL::JntArray& q,
                  const KDL::JntArray& seed, double tolerance, const IkOptions& opt,
                  const ArmClearance& clearance, int& iterations, double* error_out,
                  double* clearance_out) const;
};

RobotModel::RobotModel() : impl_(std::make_unique<Impl>()) {}
RobotModel::RobotModel(RobotModel&&) noexcept = default;
RobotModel& RobotModel::operator=(RobotModel&&) noexcept = default;
RobotModel::~RobotModel() = default;

RobotModel RobotModel::load(const RobotSpec& spec) {
  const std::filesystem::path& file = spec.urdf;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) {
    throw core::InputError(file, "cannot open URDF file " + file.string());
  }
  std::ifstream in(file, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  if (!in) throw core::InputError(file, "cannot read URDF file " + file.string());
  const std::string xml = text.str();
  // urdfdom passes some of the text it fails to parse (numbers, sizes) to printf as the format:
  // a "%n" there crashes the process, so a '%' anywhere is refused before it gets that far.
  if (const size_t percent = xml.find('%'); percent != std::string::npos) {
    const long line = 1 + std::count(xml.begin(), xml.begin() + static_cast<long>(percent), '\n');
    throw core::InputError(file, "'%' on line " + std::to_string(line) +
                                     ": not accepted in a URDF (urdfdom would read it as a printf "
                                     "directive)");
  }

  urdf::ModelInterfaceSharedPtr model;
  std::string parse_error;
  {
    // console_bridge's handler is global: serialize loads.
    static std::mutex console_mutex;
    std::lock_guard<std::mutex> lock(console_mutex);
    CapturingOutput capture;
    console_bridge::useOutputHandler(&capture);
    try {
      model = urdf::parseURDF(xml);
    } catch (const std::exception& e) {
      capture.first_error = e.what();
      model.reset();
    }
    console_bridge::restorePreviousOutputHandler();
    parse_error = capture.first_error;
  }
  if (!model) {
    throw core::InputError(file,
                           "URDF parse failed" + (parse_error.empty() ? "" : ": " + parse_error));
  }
  if (!model->getRoot()) throw core::InputError(file, "URDF has no root link");
  if (!spec.X_WB.matrix().allFinite())
    throw core::InputError(file, "robot base pose is not finite");

  RobotModel robot;
  Impl& m = *robot.impl_;
  m.urdf = file;
  m.X_WB = spec.X_WB;
  m.X_BW = spec.X_WB.inverse();
  const std::string root = model->getRoot()->name;

  for (int arm = 0; arm < 2; ++arm) {
    Impl::Arm& a = m.arms[arm];
    a.tool = spec.grippers[arm].link;
    urdf::LinkConstSharedPtr link = model->getLink(a.tool);
    if (!link) {
      throw core::InputError(
          file, std::string(kArmName[arm]) + " tool link '" + a.tool + "' not found in the URDF");
    }
    std::vector<urdf::JointConstSharedPtr> path;  // tool up to the root
    for (; link && link->name != root; link = link->getParent()) {
      if (!link->parent_joint) break;
      path.push_back(link->parent_joint);
      // urdfdom accepts parent cycles away from the root (found by tests/fuzz): without this the
      // walk never ends.
      if (path.size() > model->links_.size()) {
        // The cycle's links own each other (child_links are shared pointers): break it, or the
        // whole model leaks.
        for (auto& [name, l] : model->links_) l->child_links.clear();
        throw core::InputError(file, "the links above '" + a.tool + "' form a cycle");
      }
    }
    std::reverse(path.begin(), path.end());
    a.offset = static_cast<int>(m.joints.size());
    for (const auto& joint : path) {
      if (joint->type == urdf::Joint::FLOATING || joint->type == urdf::Joint::PLANAR) {
        throw core::InputError(file, "joint '" + joint->name + "' on the chain to '" + a.tool +
                                         "' is floating or planar (unsupported)");
      }
      if (movable(joint->type)) {
        if (joint->type == urdf::Joint::CONTINUOUS || !joint->limits ||
            !std::isfinite(joint->limits->lower) || !std::isfinite(joint->limits->upper) ||
            !(joint->limits->lower < joint->limits->upper)) {
          throw core::InputError(
              file, "joint '" + joint->name + "' has no finite limits (lower < upper)");
        }
        if (m.joint_index.count(joint->name)) {
          throw core::InputError(
              file,
              "joint '" + joint->name + "' is on both tool chains; the arms must be independent");
        }
        m.joint_index[joint->name] = static_cast<int>(m.joints.size());
        m.joints.push_back({joint->name, joint->limits->lower, joint->limits->upper});
      }
      a.chain.addSegment(toSegment(*joint));
      if (m.joints.size() > static_cast<size_t>(a.offset)) {  // below the arm's first joint
        a.segments_to_link[joint->child_link_name] = static_cast<int>(a.chain.getNrOfSegments());
      }
    }
    a.count = static_cast<int>(m.joints.size()) - a.offset;
    if (a.count > kMaxArmJoints) {
      throw core::InputError(file, "chain to '" + a.tool + "' has " + std::to_string(a.count) +
                                       " movable joints, at most " + std::to_string(kMaxArmJoints) +
                                       " are supported");
    }
    if (a.count == 0) {
      throw core::InputError(
          file, "no chain with movable joints from '" + root + "' to tool link '" + a.tool + "'");
    }
    AUGSCOPE_CHECK(static_cast<int>(a.chain.getNrOfJoints()) == a.count, "%u vs %d",
                   a.chain.getNrOfJoints(), a.count);
  }

  // The link tree for visuals, parents first.
  const std::filesystem::path folder = file.parent_path();
  std::vector<std::pair<urdf::LinkConstSharedPtr, int>> stack{{model->getRoot(), -1}};
  while (!stack.empty()) {
    auto [link, parent] = stack.back();
    stack.pop_back();
    Impl::LinkNode node;
    node.name = link->name;
    node.parent = parent;
    if (link->parent_joint) {
      const urdf::Joint& j = *link->parent_joint;
      node.X_PJ = toEigen(j.parent_to_joint_origin_transform);
      node.type = j.type;
      if (movable(j.type)) {
        node.axis = Eigen::Vector3d(j.axis.x, j.axis.y, j.axis.z).normalized();
        const auto it = m.joint_index.find(j.name);
        node.joint = it == m.joint_index.end() ? -1 : it->second;
        if (j.limits && j.limits->lower <= j.limits->upper) {
          node.fixed_value = std::clamp(0.0, j.limits->lower, j.limits->upper);
        }
      }
    }
    for (const auto& v : link->visual_array) {
      if (!v || !v->geometry) continue;
      VisualGeometry g = geometryOf(*v->geometry, link->name, folder, file);
      g.X_LG = toEigen(v->origin);
      if (v->material) {
        g.color = Eigen::Vector3f(v->material->color.r, v->material->color.g, v->material->color.b);
      }
      node.visuals.push_back(std::move(g));
    }
    for (const auto& c : link->collision_array) {
      if (!c || !c->geometry) continue;
      VisualGeometry g = geometryOf(*c->geometry, link->name, folder, file);
      g.X_LG = toEigen(c->origin);
      node.collisions.push_back(std::move(g));
    }
    if (node.collisions.empty()) node.collisions = node.visuals;
    const int index = static_cast<int>(m.links.size());
    m.links.push_back(std::move(node));
    for (auto it = link->child_links.rbegin(); it != link->child_links.rend(); ++it) {
      stack.emplace_back(*it, index);
    }
  }
  return robot;
}

const std::vector<JointInfo>& RobotModel::joints() const {
  return impl_->joints;
}

std::vector<std::string> RobotModel::jointNames() const {
  std::vector<std::string> names;
  names.reserve(impl_->joints.size());
  for (const auto& j : impl_->joints) names.push_back(j.name);
  return names;
}

int RobotModel::jointIndex(const std::string& name) const {
  const auto it = impl_->joint_index.find(name);
  return it == impl_->joint_index.end() ? -1 : it->second;
}

int RobotModel::jointCount() const {
  return static_cast<int>(impl_->joints.size());
}
int RobotModel::armOffset(int arm) const {
  return impl_->arms.at(arm).offset;
}
int RobotModel::armJointCount(int arm) const {
  return impl_->arms.at(arm).count;
}
const std::filesystem::path& RobotModel::urdfPath() const {
  return impl_->urdf;
}
const Eigen::Isometry3d& RobotModel::X_WB() const {
  return impl_->X_WB;
}

std::vector<double> RobotModel::homeJoints() const {
  std::vector<double> q(impl_->joints.size());
  for (size_t i = 0; i < q.size(); ++i) {
    q[i] = std::clamp(0.0, impl_->joints[i].lower, impl_->joints[i].upper);
  }
  return q;
}

bool RobotModel::withinLimits(const std::vector<double>& joints, double slack) const {
  if (joints.size() != impl_->joints.size()) return false;
  for (size_t i = 0; i < joints.size(); ++i) {
    if (!(joints[i] >= impl_->joints[i].lower - slack &&
          joints[i] <= impl_->joints[i].upper + slack))
      return false;
  }
  return true;
}

Eigen::Isometry3d RobotModel::toolPose(int arm, const std::vector<double>& joints) const {
  AUGSCOPE_CHECK(arm == 0 || arm == 1, "arm %d", arm);
  AUGSCOPE_CHECK(joints.size() == impl_->joints.size(), "%zu joints given, the robot has %zu",
                 joints.size(), impl_->joints.size());
  const KDL::Chain chain = impl_->workChain(arm);
  KDL::ChainFkSolverPos_recursive fk(chain);
  KDL::Frame F;
  const int rc = fk.JntToCart(impl_->armJoints(arm, joints), F);
  AUGSCOPE_CHECK(rc >= 0, "KDL FK failed with %d", rc);
  Eigen::Isometry3d X_BT = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) X_BT.linear()(r, c) = F.M(r, c);
    X_BT.translation()[r] = F.p[r];
  }
  return impl_->X_WB * X_BT;
}

std::array<Eigen::Vector3d, 2> RobotModel::toolPositions(const std::vector<double>& joints) const {
  return {toolPose(0, joints).translation(), toolPose(1, joints).translation()};
}

std::vector<Eigen::Isometry3d> RobotModel::Impl::linkPoses(const std::vector<double>& q_all) const {
  AUGSCOPE_CHECK(q_all.size() == joints.size(), "%zu joints given, the robot has %zu", q_all.size(),
                 joints.size());
  std::vector<Eigen::Isometry3d> X_BL(links.size(), Eigen::Isometry3d::Identity());
  for (size_t i = 0; i < links.size(); ++i) {
    const LinkNode& n = links[i];
    if (n.parent < 0) continue;
    const double q = n.joint >= 0 ? q_all[n.joint] : n.fixed_value;
    Eigen::Isometry3d motion = Eigen::Isometry3d::Identity();
    if (n.type == urdf::Joint::REVOLUTE || n.type == urdf::Joint::CONTINUOUS) {
      motion.linear() = Eigen::AngleAxisd(q, n.axis).toRotationMatrix();
    } else if (n.type == urdf::Joint::PRISMATIC) {
      motion.translation() = q * n.axis;
    }
    X_BL[i] = X_BL[n.parent] * n.X_PJ * motion;
  }
  return X_BL;
}

std::vector<std::pair<VisualGeometry, Eigen::Isometry3d>> RobotModel::visuals(
    const std::vector<double>& joints) const {
  const std::vector<Eigen::Isometry3d> X_BL = impl_->linkPoses(joints);
  std::vector<std::pair<VisualGeometry, Eigen::Isometry3d>> out;
  for (size_t i = 0; i < impl_->links.size(); ++i) {
    for (const auto& g : impl_->links[i].visuals)
      out.emplace_back(g, impl_->X_WB * X_BL[i] * g.X_LG);
  }
  return out;
}

std::vector<VisualGeometry> RobotModel::collisionGeometry() const {
  std::vector<VisualGeometry> out;
  for (const Impl::LinkNode& n : impl_->links)
    out.insert(out.end(), n.collisions.begin(), n.collisions.end());
  return out;
}

std::vector<Eigen::Isometry3d> RobotModel::collisionPoses(const std::vector<double>& joints) const {
  const std::vector<Eigen::Isometry3d> X_BL = impl_->linkPoses(joints);
  std::vector<Eigen::Isometry3d> out;
  for (size_t i = 0; i < impl_->links.size(); ++i) {
    for (const auto& g : impl_->links[i].collisions) out.push_back(impl_->X_WB * X_BL[i] * g.X_LG);
  }
  return out;
}

int RobotModel::armOfLink(const std::string& link) const {
  for (int arm = 0; arm < 2; ++arm) {
    if (impl_->arms[arm].segments_to_link.count(link)) return arm;
  }
  return -1;
}

RobotModel::Impl::ArmClearance RobotModel::Impl::armClearance(int arm,
                                                              const IkClearance* clearance) const {
  ArmClearance out;
  if (!clearance || !clearance->distance) return out;
  out.settings = clearance;
  const bool grouped = static_cast<bool>(clearance->lipschitz_radius);
  int order = 0;
  for (const IkClearance::LinkPoints& link : clearance->links) {
    const auto it = arms[arm].segments_to_link.find(link.link);
    if (it == arms[arm].segments_to_link.end() || link.p_L.empty()) {
      order += static_cast<int>(link.p_L.size());
      continue;
    }
    ArmClearance::Segment segment;
    segment.seg_nr = it->second;
    segment.p_L = &link.p_L;
    segment.first_order = order;
    // Groups: runs of consecutive points in one cell (RobotCollision orders its points by cell,
    // so there each cell is one run). Any partition would do: the skip test holds per group.
    Eigen::Vector3i last_cell = Eigen::Vector3i::Zero();
    for (size_t i = 0; i < link.p_L.size(); ++i) {
      Eigen::Vector3i cell = Eigen::Vector3i::Zero();
      if (grouped) cell = (link.p_L[i] / kClearanceGroupCell).array().floor().cast<int>().matrix();
      if (i == 0 || cell != last_cell) segment.begin.push_back(static_cast<int>(i));
      last_cell = cell;
    }
    segment.begin.push_back(static_cast<int>(link.p_L.size()));
    for (size_t g = 0; g + 1 < segment.begin.size(); ++g) {
      Eigen::Vector3d centre = Eigen::Vector3d::Zero();
      for (int i = segment.begin[g]; i < segment.begin[g + 1]; ++i) centre += link.p_L[i];
      centre /= segment.begin[g + 1] - segment.begin[g];
      double radius = 0;
      for (int i = segment.begin[g]; i < segment.begin[g + 1]; ++i)
        radius = std::max(radius, (link.p_L[i] - centre).norm());
      segment.centre_L.push_back(centre);
      segment.radius.push_back(radius);
    }
    order += static_cast<int>(link.p_L.size());
    out.segments.push_back(std::move(segment));
  }
  if (out.segments.empty()) out.settings = nullptr;
  return out;
}

namespace {

// Link points that are closer to the obstacle than margin + influence, as rows of the clearance
// task (see robot.h): row nᵀ J_p and wanted rate gain (margin + influence − d).
struct ClearanceRows {
  static constexpr int kMaxRows = 16;
  using Rows = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxRows, kMaxArmJoints>;
  using Rates = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxRows, 1>;
  Rows J;
  Rates rate;
  double min_distance = std::numeric_limits<double>::infinity();
};

struct ClearancePoint {
  double d;
  Eigen::Vector3d n_B, p_B, o_B;
  int segment;
  int order;  // the point's place in the IkClearance (ties in d)
};

// Slack of the group skip: rounding of the transformed points and of the Lipschitz radius (the
// one OccupancyObjective keeps, sdf.h).
constexpr double kGroupSkipSlack = 1e-9;

}  // namespace

double RobotModel::Impl::solveArm(int arm, const KDL::Chain& chain, const KDL::Vector& target_B,
                                  KDL::JntArray& q, const KDL::JntArray& seed, double tolerance,
                                  const IkOptions& opt, const ArmClearance& clearance,
                                  int& iterations, double* error_out, double* clearance_out) const {
  const Arm& a = arms[arm];
  const int n = a.count;
  KDL::ChainFkSolverPos_recursive fk(chain);
  KDL::ChainJntToJacSolver jac_solver(chain);
  KDL::Jacobian J(n);
  KDL::Frame F;
  ArmVector lo(n), hi(n), w(n), dq(n), z(n), zw(n), best(n);
  for (int i = 0; i < n; ++i) {
    lo[i] = joints[a.offset + i].lower;
    hi[i] = joints[a.offset + i].upper;
    q(i) = std::clamp(q(i), lo[i], hi[i]);
  }
  ArmJacobian Jw(3, n);
  double best_error = std::numeric_limits<double>::infinity();
  double best_score = std::numeric_limits<double>::infinity();
  double best_clearance = std::numeric_limits<double>::infinity();
  best = q.data;
  int no_progress = 0;  // iterations since the best score last improved by 0.1 %
  const IkClearance* c = clearance.settings;
  ClearanceRows rows;
  std::vector<ClearancePoint> near;
  // Per clearance segment, its frame and (once a point of it enters the task) its Jacobian at the
  // current q. The frames are the running product of the segment poses, the same products in the
  // same order as KDL's JntToCart up to each segment, so the same values.
  const size_t segment_count = clearance.segments.size();
  int deepest_segment = 0;
  for (const auto& segment : clearance.segments)
    deepest_segment = std::max(deepest_segment, segment.seg_nr);
  std::vector<KDL::Frame> chain_frames(static_cast<size_t>(deepest_segment));
  std::vector<KDL::Jacobian> segment_jacobians(c ? segment_count : 0, KDL::Jacobian(n));
  std::vector<char> jacobian_ready(segment_count, 0);
  for (int it = 0; it < opt.max_iterations; ++it) {
    fk.JntToCart(q, F);
    const Eigen::Vector3d p(F.p.x(), F.p.y(), F.p.z());
    Eigen::Vector3d e = Eigen::Vector3d(target_B.x(), target_B.y(), target_B.z()) - p;
    const double err = e.norm();
    // The score: the tool error, plus the missing clearance when there is a clearance task (an
    // attempt is done when both are met).
    double score = err;
    if (c) {
      near.clear();
      rows.min_distance = std::numeric_limits<double>::infinity();
      KDL::Frame running = KDL::Frame::Identity();
      for (int s = 0, j = 0; s < deepest_segment; ++s) {
        const KDL::Segment& segment = chain.getSegment(s);
        running = running *
                  segment.pose(segment.getJoint().getType() != KDL::Joint::Fixed ? q(j++) : 0.0);
        chain_frames[s] = running;
      }
      const double reach_limit = c->margin + c->influence;
      for (size_t k = 0; k < segment_count; ++k) {
        const ArmClearance::Segment& segment = clearance.segments[k];
        const KDL::Frame& Fs = chain_frames[segment.seg_nr - 1];
        Eigen::Isometry3d X_BS = Eigen::Isometry3d::Identity();
        for (int r = 0; r < 3; ++r) {
          for (int col = 0; col < 3; ++col) X_BS.linear()(r, col) = Fs.M(r, col);
          X_BS.translation()[r] = Fs.p[r];
        }
        for (size_t g = 0; g + 1 < segment.begin.size(); ++g) {
          if (c->lipschitz_radius) {
            // Every point of the group is within radius[g] of its centre; where the distance
            // cannot fall below margin + influence within that ball, no point enters the task.
            const Eigen::Vector3d centre_W = X_WB * (X_BS * segment.centre_L[g]);
            const double reach = c->distance(centre_W, nullptr) - reach_limit - kGroupSkipSlack;
            if (reach > 0 &&
                c->lipschitz_radius(centre_W, reach) > segment.radius[g] + kGroupSkipSlack) {
              rows.min_distance = std::min(rows.min_distance, reach_limit);
              continue;
            }
          }
          for (int i = segment.begin[g]; i < segment.begin[g + 1]; ++i) {
            const Eigen::Vector3d p_B = X_BS * (*segment.p_L)[i];
            Eigen::Vector3d g_W;
            const double d = c->distance(X_WB * p_B, &g_W);
            rows.min_distance = std::min(rows.min_distance, d);
            if (d < reach_limit && g_W.norm() > 1e-9) {
              near.push_back({d, X_BW.linear() * g_W.normalized(), p_B, X_BS.translation(),
                              static_cast<int>(k), segment.first_order + i});
            }
          }
        }
      }
      if (rows.min_distance < c->margin) score += tolerance + (c->margin - rows.min_distance);
    }
    no_progress = score < best_score * 0.999 - 1e-9 ? 0 : no_progress + 1;
    if (score < best_score) {
      best_score = score;
      best_error = err;
      best_clearance = rows.min_distance;
      best = q.data;
    }
    if (score < tolerance) break;
    if (no_progress >= opt.stall_iterations) break;  // e.g. stretched toward an unreachable target
    ++iterations;
    jac_solver.JntToJac(q, J);
    const auto Jp = J.data.topRows<3>();
    if (err > opt.max_step) e *= opt.max_step / err;
    const double lambda = e.squaredNorm() + opt.damping;
    z = opt.null_space_gain * (seed.data - q.data);
    w.setOnes();
    // Solve, then freeze joints that sit on a limit and would be pushed out, and solve again.
    for (int pass = 0; pass < 3; ++pass) {
      Jw = Jp * w.asDiagonal();
      Eigen::Matrix3d A = Jw * Jp.transpose();
      A.diagonal().array() += lambda;
      const Eigen::LLT<Eigen::Matrix3d> llt(A);
      zw = w.cwiseProduct(z);
      dq = Jw.transpose() * llt.solve(e - Jp * zw) + zw;
      bool changed = false;
      for (int i = 0; i < n; ++i) {
        if (w[i] == 0) continue;
        if ((q(i) <= lo[i] && dq[i] < 0) || (q(i) >= hi[i] && dq[i] > 0)) {
          w[i] = 0;
          changed = true;
        }
      }
      if (!changed) break;
    }
    if (c && !near.empty()) {
      // The clearance task in the tool task's null space P = I − Jwᵀ A⁻¹ Jp (on free joints).
      std::sort(near.begin(), near.end(), [](const ClearancePoint& x, const ClearancePoint& y) {
        return x.d < y.d || (x.d == y.d && x.order < y.order);
      });
      const int m_rows =
          std::min<int>({static_cast<int>(near.size()), c->max_points, ClearanceRows::kMaxRows});
      rows.J.resize(m_rows, n);
      rows.rate.resize(m_rows);
      std::fill(jacobian_ready.begin(), jacobian_ready.end(), 0);
      for (int r = 0; r < m_rows; ++r) {
        const ClearancePoint& pt = near[r];
        KDL::Jacobian& Js = segment_jacobians[pt.segment];
        if (!jacobian_ready[pt.segment]) {
          jac_solver.JntToJac(q, Js, clearance.segments[pt.segment].seg_nr);
          jacobian_ready[pt.segment] = 1;
        }
        const auto Jv = Js.data.topRows<3>();
        const auto Jomega = Js.data.bottomRows<3>();
        const Eigen::Vector3d arm_B = pt.p_B - pt.o_B;
        // v_p = v_o + ω × (p − o); the row is nᵀ v_p per joint rate.
        rows.J.row(r) = pt.n_B.transpose() * Jv + (arm_B.cross(pt.n_B)).transpose() * Jomega;
        rows.rate[r] = c->gain * (c->margin + c->influence - pt.d);
      }
      Jw = Jp * w.asDiagonal();
      Eigen::Matrix3d A = Jw * Jp.transpose();
      A.diagonal().array() += lambda;
      const Eigen::LLT<Eigen::Matrix3d> llt(A);
      using ArmMatrix =
          Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxArmJoints, kMaxArmJoints>;
      ArmMatrix P = -Jw.transpose() * llt.solve(Jp);
      P.diagonal().array() += 1.0;
      P = P * w.asDiagonal();
      const ClearanceRows::Rows Jc = rows.J * P;
      Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, ClearanceRows::kMaxRows,
                    ClearanceRows::kMaxRows>
          B = Jc * Jc.transpose();
      B.diagonal().array() += 1e-3;
      const ClearanceRows::Rates residual = rows.rate - rows.J * dq;
      dq += P * (Jc.transpose() * B.ldlt().solve(residual));
    }
    double moved = 0;
    for (int i = 0; i < n; ++i) {
      const double next = std::clamp(q(i) + dq[i], lo[i], hi[i]);
      moved = std::max(moved, std::abs(next - q(i)));
      q(i) = next;
    }
    if (moved < 1e-9) break;  // stalled: on limits or at the closest reachable point
  }
  if (best_error >= tolerance && !c) {
    // The loop may have ended on a step; check the final configuration too.
    fk.JntToCart(q, F);
    const double err = (target_B - F.p).Norm();
    if (err < best_error) {
      best_error = err;
      best_score = err;
      best = q.data;
    }
  }
  q.data = best;
  *error_out = best_error;
  *clearance_out = best_clearance;
  return best_score;
}

IkResult RobotModel::solveIk(const std::array<Eigen::Vector3d, 2>& targets_W,
                             const std::vector<double>& seed, double tolerance,
                             const IkOptions& options, const IkClearance* clearance) const {
  const Impl& m = *impl_;
  AUGSCOPE_CHECK(seed.size() == m.joints.size(), "%zu seed joints given, the robot has %zu",
                 seed.size(), m.joints.size());
  IkResult result;
  result.joints = seed;
  const std::vector<double> home = homeJoints();
  bool ok = true;
  for (int arm = 0; arm < 2; ++arm) {
    const Impl::Arm& a = m.arms[arm];
    const Eigen::Vector3d t_B = m.X_BW * targets_W[arm];
    const KDL::Vector target(t_B.x(), t_B.y(), t_B.z());
    KDL::JntArray start = m.armJoints(arm, seed);
    for (int i = 0; i < a.count; ++i) {
      start(i) = std::clamp(start(i), m.joints[a.offset + i].lower, m.joints[a.offset + i].upper);
    }
    const KDL::Chain chain = m.workChain(arm);
    const Impl::ArmClearance arm_clearance = m.armClearance(arm, clearance);
    KDL::JntArray q = start;
    double err = 0, clear = 0;
    double score = m.solveArm(arm, chain, target, q, start, tolerance, options, arm_clearance,
                              result.iterations, &err, &clear);
    uint64_t rng = 0x5eed0000ULL + static_cast<uint64_t>(arm);
    for (int attempt = 0; attempt < options.restarts && !(score < tolerance); ++attempt) {
      KDL::JntArray s = m.armJoints(arm, home);
      if (attempt > 0) {
        // Deterministic pseudo-random start: home moved toward a uniform point within the limits.
        for (int i = 0; i < a.count; ++i) {
          const JointInfo& j = m.joints[a.offset + i];
          const double u = j.lower + uniform01(rng) * (j.upper - j.lower);
          s(i) = s(i) + 0.6 * (u - s(i));
        }
      }
      KDL::JntArray qa = s;
      double e = 0, cl = 0;
      const double sc = m.solveArm(arm, chain, target, qa, s, tolerance, options, arm_clearance,
                                   result.iterations, &e, &cl);
      if (sc < score) {
        score = sc;
        err = e;
        clear = cl;
        q = qa;
      }
    }
    for (int i = 0; i < a.count; ++i) result.joints[a.offset + i] = q(i);
    result.error[arm] = err;
    result.clearance[arm] = clear;
    ok = ok && err < tolerance;
  }
  result.success = ok;
  return result;
}

IkResult RobotModel::solveIkFromHome(const std::array<Eigen::Vector3d, 2>& targets_W,
                                     double tolerance) const {
  IkOptions options;
  options.restarts = 8;
  return solveIk(targets_W, homeJoints(), tolerance, options);
}

std::vector<double> robotJoints(const RobotModel& robot, const Example& example, int state) {
  std::vector<double> q = robot.homeJoints();
  const std::vector<std::string> names = robot.jointNames();
  const State& s = example.states[state];
  for (size_t i = 0; i < names.size(); ++i) {
    const auto it = std::find(example.joint_names.begin(), example.joint_names.end(), names[i]);
    if (it != example.joint_names.end()) q[i] = s.joints[it - example.joint_names.begin()];
  }
  return q;
}

}  // namespace augment
