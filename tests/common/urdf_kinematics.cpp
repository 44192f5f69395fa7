#include "common/urdf_kinematics.h"

#include <tinyxml.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>
#include <stdexcept>

namespace testing_common {

namespace {

struct UrdfJoint {
  std::string name, type, parent, child;
  Eigen::Isometry3d X_PJ = Eigen::Isometry3d::Identity();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();
  bool has_limit = false;
  double lower = 0, upper = 0;
};

struct UrdfVisual {
  std::string geometry, mesh;
  Eigen::Isometry3d X_LG = Eigen::Isometry3d::Identity();
};

[[noreturn]] void fail(const std::filesystem::path& file, const std::string& what) {
  throw std::runtime_error(file.string() + ": " + what);
}

Eigen::Vector3d vector3(const std::filesystem::path& file, const char* text, const char* what) {
  std::istringstream in(text);
  Eigen::Vector3d v;
  if (!(in >> v.x() >> v.y() >> v.z())) fail(file, std::string("bad ") + what + " '" + text + "'");
  std::string rest;
  if (in >> rest) fail(file, std::string("bad ") + what + " '" + text + "'");
  return v;
}

// <origin xyz rpy> of `element` (identity when absent); R = Rz(yaw)·Ry(pitch)·Rx(roll).
Eigen::Isometry3d origin(const std::filesystem::path& file, const TiXmlElement* element) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  const TiXmlElement* o = element->FirstChildElement("origin");
  if (!o) return X;
  if (const char* xyz = o->Attribute("xyz")) X.translation() = vector3(file, xyz, "origin xyz");
  if (const char* rpy = o->Attribute("rpy")) {
    const Eigen::Vector3d r = vector3(file, rpy, "origin rpy");
    const double cr = std::cos(r.x()), sr = std::sin(r.x());
    const double cp = std::cos(r.y()), sp = std::sin(r.y());
    const double cy = std::cos(r.z()), sy = std::sin(r.z());
    Eigen::Matrix3d Rx, Ry, Rz;
    Rx << 1, 0, 0, 0, cr, -sr, 0, sr, cr;
    Ry << cp, 0, sp, 0, 1, 0, -sp, 0, cp;
    Rz << cy, -sy, 0, sy, cy, 0, 0, 0, 1;
    X.linear() = Rz * Ry * Rx;
  }
  return X;
}

double number(const std::filesystem::path& file, const TiXmlElement* e, const char* attribute) {
  const char* text = e->Attribute(attribute);
  if (!text) return 0;
  std::istringstream in(text);
  double v = 0;
  if (!(in >> v)) fail(file, std::string("bad ") + attribute + " '" + text + "'");
  return v;
}

std::string attribute(const TiXmlElement* e, const char* name) {
  const char* text = e->Attribute(name);
  return text ? text : "";
}

UrdfJoint readJoint(const std::filesystem::path& file, const TiXmlElement* e) {
  UrdfJoint j;
  j.name = attribute(e, "name");
  j.type = attribute(e, "type");
  const TiXmlElement* parent = e->FirstChildElement("parent");
  const TiXmlElement* child = e->FirstChildElement("child");
  if (!parent || !child) fail(file, "joint '" + j.name + "' lacks <parent> or <child>");
  j.parent = attribute(parent, "link");
  j.child = attribute(child, "link");
  j.X_PJ = origin(file, e);
  if (const TiXmlElement* axis = e->FirstChildElement("axis")) {
    if (const char* xyz = axis->Attribute("xyz")) j.axis = vector3(file, xyz, "axis xyz");
  }
  if (j.axis.norm() == 0) fail(file, "joint '" + j.name + "' has a zero axis");
  j.axis.normalize();
  if (const TiXmlElement* limit = e->FirstChildElement("limit")) {
    j.has_limit = true;
    j.lower = number(file, limit, "lower");
    j.upper = number(file, limit, "upper");
  }
  if (j.type != "fixed" && j.type != "revolute" && j.type != "continuous" &&
      j.type != "prismatic") {
    fail(file, "joint '" + j.name + "' has unsupported type '" + j.type + "'");
  }
  return j;
}

std::vector<UrdfVisual> readVisuals(const std::filesystem::path& file, const TiXmlElement* link) {
  std::vector<UrdfVisual> out;
  for (const TiXmlElement* v = link->FirstChildElement("visual"); v;
       v = v->NextSiblingElement("visual")) {
    UrdfVisual visual;
    visual.X_LG = origin(file, v);
    const TiXmlElement* g = v->FirstChildElement("geometry");
    const TiXmlElement* shape = g ? g->FirstChildElement() : nullptr;
    if (!shape) fail(file, "link '" + attribute(link, "name") + "' has a visual without geometry");
    visual.geometry = shape->Value();
    if (visual.geometry == "mesh") visual.mesh = attribute(shape, "filename");
    out.push_back(std::move(visual));
  }
  return out;
}

Eigen::Isometry3d motion(const UrdfJoint& j, double q) {
  Eigen::Isometry3d M = Eigen::Isometry3d::Identity();
  if (j.type == "revolute" || j.type == "continuous") {
    M.linear() = Eigen::AngleAxisd(q, j.axis).toRotationMatrix();
  } else if (j.type == "prismatic") {
    M.translation() = q * j.axis;
  }
  return M;
}

}  // namespace

UrdfPoses forwardKinematicsFromUrdf(const std::filesystem::path& urdf,
                                    const Eigen::Isometry3d& X_WB,
                                    const std::vector<std::string>& joint_names,
                                    const std::vector<double>& joint_values) {
  if (joint_names.size() != joint_values.size())
    fail(urdf, "joint names and values differ in size");
  TiXmlDocument doc;
  if (!doc.LoadFile(urdf.string())) fail(urdf, std::string("cannot read XML: ") + doc.ErrorDesc());
  const TiXmlElement* robot = doc.RootElement();
  if (!robot || std::string(robot->Value()) != "robot") fail(urdf, "no <robot> element");

  std::vector<std::string> links;  // file order
  std::map<std::string, std::vector<UrdfVisual>> visuals;
  for (const TiXmlElement* e = robot->FirstChildElement("link"); e;
       e = e->NextSiblingElement("link")) {
    const std::string name = attribute(e, "name");
    if (visuals.count(name)) fail(urdf, "link '" + name + "' appears twice");
    links.push_back(name);
    visuals[name] = readVisuals(urdf, e);
  }
  std::map<std::string, UrdfJoint> parent_joint;  // by child link
  std::map<std::string, std::vector<std::string>> children;
  std::set<std::string> movable;
  for (const TiXmlElement* e = robot->FirstChildElement("joint"); e;
       e = e->NextSiblingElement("joint")) {
    UrdfJoint j = readJoint(urdf, e);
    if (!visuals.count(j.parent) || !visuals.count(j.child)) {
      fail(urdf, "joint '" + j.name + "' names a missing link");
    }
    if (parent_joint.count(j.child)) fail(urdf, "link '" + j.child + "' has two parent joints");
    if (j.type != "fixed") movable.insert(j.name);
    children[j.parent].push_back(j.child);
    parent_joint.emplace(j.child, std::move(j));
  }
  std::map<std::string, double> q;
  for (size_t k = 0; k < joint_names.size(); ++k) {
    if (!movable.count(joint_names[k])) {
      fail(urdf, "'" + joint_names[k] + "' is not a movable joint");
    }
    q[joint_names[k]] = joint_values[k];
  }
  std::vector<std::string> roots;
  for (const std::string& l : links) {
    if (!parent_joint.count(l)) roots.push_back(l);
  }
  if (roots.size() != 1) fail(urdf, std::to_string(roots.size()) + " root links, expected 1");

  UrdfPoses out;
  std::vector<std::string> stack{roots[0]};
  out.X_WL[roots[0]] = X_WB;
  while (!stack.empty()) {
    const std::string parent = stack.back();
    stack.pop_back();
    for (const std::string& child : children[parent]) {
      const UrdfJoint& j = parent_joint.at(child);
      double value = 0;
      if (const auto it = q.find(j.name); it != q.end()) {
        value = it->second;
      } else if (j.has_limit && j.lower <= j.upper) {
        value = std::clamp(0.0, j.lower, j.upper);
      }
      out.X_WL[child] = out.X_WL.at(parent) * j.X_PJ * motion(j, value);
      stack.push_back(child);
    }
  }
  if (out.X_WL.size() != links.size()) fail(urdf, "links not connected to the root (a cycle?)");
  for (const std::string& l : links) {
    const auto& vs = visuals.at(l);
    for (size_t k = 0; k < vs.size(); ++k) {
      out.visuals.push_back(
          {l, static_cast<int>(k), vs[k].geometry, vs[k].mesh, out.X_WL.at(l) * vs[k].X_LG});
    }
  }
  return out;
}

}  // namespace testing_common
