#include "augment/engine_bay_layout.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/input_error.h"

namespace augment {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;

Footprint rectangle(const Vector2d& centre, double yaw, const Vector2d& half) {
  const Eigen::Rotation2Dd R(yaw);
  Footprint f;
  const Vector2d corners[4] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};  // counter-clockwise
  for (int k = 0; k < 4; ++k) f[k] = centre + R * corners[k].cwiseProduct(half);
  return f;
}

double segmentDistance(const Vector2d& p, const Vector2d& a, const Vector2d& b) {
  const Vector2d ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (p - (a + t * ab)).norm();
}

// True when an edge normal of `a` separates the two convex polygons.
bool separatedByEdgeOf(const Footprint& a, const Footprint& b) {
  for (int k = 0; k < 4; ++k) {
    const Vector2d edge = a[(k + 1) % 4] - a[k];
    const Vector2d normal(edge.y(), -edge.x());  // outward for counter-clockwise polygons
    double min_b = std::numeric_limits<double>::infinity();
    for (const Vector2d& q : b) min_b = std::min(min_b, normal.dot(q - a[k]));
    if (min_b > 0) return true;
  }
  return false;
}

double minX(const Footprint& f) {
  return std::min({f[0].x(), f[1].x(), f[2].x(), f[3].x()});
}
double maxX(const Footprint& f) {
  return std::max({f[0].x(), f[1].x(), f[2].x(), f[3].x()});
}
double maxY(const Footprint& f) {
  return std::max({f[0].y(), f[1].y(), f[2].y(), f[3].y()});
}

std::string tooClose(const char* a, const char* b, double gap, double need) {
  char buffer[160];
  std::snprintf(buffer, sizeof(buffer), "%s and %s are %.3f m apart (need %.3f)", a, b, gap, need);
  return buffer;
}

BayPart part(const char* name, const char* color) {
  BayPart p;
  p.name = name;
  p.color = color;
  return p;
}

void addBoxMinMax(BayPart& p, const Vector3d& lo, const Vector3d& hi) {
  p.boxes.push_back({0.5 * (lo + hi), 0.5 * (hi - lo), Eigen::Matrix3d::Identity()});
}

// A box given by its min and max corners in a yawed frame (centre `origin`, z as is).
void addFrameBox(BayPart& p, const Vector2d& origin, double yaw, const Vector3d& lo,
                 const Vector3d& hi) {
  const Eigen::Matrix3d R = rotationZ(yaw);
  const Vector3d centre = Vector3d(origin.x(), origin.y(), 0) + R * (0.5 * (lo + hi));
  p.boxes.push_back({centre, 0.5 * (hi - lo), R});
}

void addStandingBox(BayPart& p, const StandingBox& box) {
  addFrameBox(p, box.centre, box.yaw, {-box.half.x(), -box.half.y(), -kSink},
              {box.half.x(), box.half.y(), box.top});
}

void buildMesh(BayPart& p) {
  for (const BoxSolid& b : p.boxes) addSolid(p.mesh, b);
  for (const CylinderSolid& c : p.cylinders) addSolid(p.mesh, c);
}

}  // namespace

Eigen::Vector2d EngineBayLayout::tabOffset() const {
  return {0.5 * engine.body.x() - 0.065, 0.5 * engine.body.y() - 0.06};
}

double EngineBayLayout::frontBack() const {
  return front.y + *std::max_element(front.depth.begin(), front.depth.end());
}

double EngineBayLayout::hoodZ(double y) const {
  return hood.lower_z + (y - hood.lower_y) * std::tan(hood.angle);
}

Footprint engineFootprint(const EngineBayLayout& l) {
  return rectangle(
      l.engine.centre, l.engine.yaw,
      {std::max(0.5 * l.engine.body.x(), l.railHalfLength()), 0.5 * l.engine.body.y()});
}

Footprint boxFootprint(const StandingBox& box) {
  return rectangle(box.centre, box.yaw, box.half);
}

Footprint pulleyFootprint(const EngineBayLayout& l) {
  const double x0 = l.pulleyFaceX() - l.pulley.length, x1 = l.pulley.plate_x + 0.02;
  const double half_y = l.pulley.radius + 0.01;
  return rectangle({0.5 * (x0 + x1), l.pulley.y}, 0, {0.5 * (x1 - x0), half_y});
}

Footprint frontFootprint(const EngineBayLayout& l) {
  const double y0 = l.platform.y_min, y1 = l.frontBack();
  return rectangle({0, 0.5 * (y0 + y1)}, 0, {l.platform.half_width, 0.5 * (y1 - y0)});
}

double footprintGap(const Footprint& a, const Footprint& b) {
  if (!separatedByEdgeOf(a, b) && !separatedByEdgeOf(b, a)) return 0;  // overlapping
  double gap = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 4; ++k) {
    for (int j = 0; j < 4; ++j) {
      gap = std::min(gap, segmentDistance(a[k], b[j], b[(j + 1) % 4]));
      gap = std::min(gap, segmentDistance(b[k], a[j], a[(j + 1) % 4]));
    }
  }
  return gap;
}

Eigen::Vector3d boxFrameToWorld(const StandingBox& box, const Eigen::Vector3d& p) {
  return Vector3d(box.centre.x(), box.centre.y(), 0) + rotationZ(box.yaw) * p;
}

Eigen::Vector3d engineFrameToWorld(const EngineBayLayout& l, const Eigen::Vector3d& p) {
  return Vector3d(l.engine.centre.x(), l.engine.centre.y(), 0) + rotationZ(l.engine.yaw) * p;
}

EngineBayLayout bundledLayout() {
  EngineBayLayout l;
  l.front.depth = {0.10, 0.12, 0.14, 0.125, 0.105};
  l.front.height = {0.19, 0.20, 0.21, 0.205, 0.195};
  l.tank.box = {{-0.34, 0.99}, 0.0, {0.10, 0.15}, 0.25};
  l.tank.tube_offset = {-0.02, -0.07};
  l.alternator = {{0.33, 0.96}, 0.0, {0.09, 0.10}, 0.18};
  l.hood.angle = std::atan2(0.45, 0.5);
  return l;
}

std::string layoutProblem(const EngineBayLayout& l) {
  const Footprint engine = engineFootprint(l), tank = boxFootprint(l.tank.box),
                  alternator = boxFootprint(l.alternator), pulley = pulleyFootprint(l),
                  front = frontFootprint(l);
  // Gaps the scripts need: ropes lie and are pushed between the front panel and the engine, hang
  // down the engine's and the alternator's flanks and pass between the pulley and the alternator.
  const struct {
    const char *a, *b;
    const Footprint &fa, &fb;
    double need;
  } gaps[] = {{"engine", "front", engine, front, 0.28},
              {"engine", "tank", engine, tank, 0.04},
              {"engine", "alternator", engine, alternator, 0.08},
              {"engine", "pulley", engine, pulley, 0.08},
              {"pulley", "alternator", pulley, alternator, 0.16},
              {"pulley", "front", pulley, front, 0.15},
              {"tank", "front", tank, front, 0.15},
              {"alternator", "front", alternator, front, 0.15}};
  for (const auto& g : gaps) {
    const double gap = footprintGap(g.fa, g.fb);
    if (gap < g.need) return tooClose(g.a, g.b, gap, g.need);
  }
  // The robot's tools reach x in [-0.45, 0.45] and y up to 1.1 above the parts.
  if (minX(tank) < -0.46) return "tank leaves x >= -0.46";
  if (maxX(alternator) > 0.44) return "alternator leaves x <= 0.44";
  if (maxX(pulley) > 0.42) return "pulley leaves x <= 0.42";
  const double back = std::max(maxY(tank), maxY(alternator));
  if (back > 1.26) return "tank or alternator reaches beyond y = 1.26";
  if (l.hood.present && l.hood.lower_y < back + 0.04)
    return "hood starts above the tank or alternator";
  const Eigen::Vector2d reach =
      l.tank.tube_offset.cwiseAbs() + Eigen::Vector2d::Constant(l.tank.tube_radius + 0.01);
  if ((reach.array() > l.tank.box.half.array()).any()) return "filler tube leaves the tank top";
  return "";
}

EngineBayLayout drawLayout(Rng& rng) {
  auto u = [&](double lo, double hi) { return rng.uniform(lo, hi); };
  for (int attempt = 0; attempt < 200; ++attempt) {
    EngineBayLayout l;
    const int boxes = 4 + static_cast<int>(3 * rng.uniform01());  // 4, 5 or 6
    l.front.y = u(0.08, 0.095);
    for (int b = 0; b < boxes; ++b) {
      l.front.depth.push_back(u(0.09, 0.15));
      l.front.height.push_back(u(0.16, 0.24));
    }
    l.engine.centre = {u(-0.04, 0.04), u(0.70, 0.84)};
    l.engine.yaw = u(0.0, 0.4);
    l.engine.body = {u(0.26, 0.31), u(0.30, 0.36), u(0.26, 0.33)};
    l.engine.tunnel = u(0.055, 0.07);
    l.engine.tab_height = u(0.03, 0.05);
    l.engine.tab = {u(0.085, 0.115), u(0.075, 0.10)};

    l.tank.box.centre = {u(-0.355, -0.325), u(0.92, 1.08)};
    l.tank.box.yaw = u(-0.1, 0.1);
    l.tank.box.half = {u(0.085, 0.105), u(0.13, 0.17)};
    l.tank.box.top = u(0.22, 0.29);
    l.tank.tube_radius = u(0.03, 0.04);
    l.tank.tube_offset = {u(-0.025, 0.025), -l.tank.box.half.y() + u(0.065, 0.10)};
    l.tank.tube_height = u(0.06, 0.10);

    l.alternator.centre = {u(0.32, 0.35), u(0.88, 1.04)};
    l.alternator.yaw = u(-0.1, 0.1);
    l.alternator.half = {u(0.075, 0.095), u(0.085, 0.115)};
    l.alternator.top = u(0.16, 0.22);

    l.pulley.plate_x = u(0.35, 0.39);
    l.pulley.y = u(0.50, 0.60);
    l.pulley.z = u(0.19, 0.25);
    l.pulley.radius = u(0.06, 0.08);
    l.pulley.length = u(0.05, 0.07);

    l.hood.present = rng.uniform01() < 0.75;
    const double back = std::max(maxY(boxFootprint(l.tank.box)), maxY(boxFootprint(l.alternator)));
    l.hood.lower_y = std::max(u(1.28, 1.34), back + 0.05);
    l.hood.lower_z = u(0.08, 0.13);
    l.hood.angle = u(0.62, 0.84);
    if (layoutProblem(l).empty()) return l;
  }
  AUGSCOPE_CHECK(false, "no valid engine-bay layout in 200 draws; the ranges contradict the gaps");
  return {};
}

std::vector<BayPart> bayParts(const EngineBayLayout& l) {
  std::vector<BayPart> parts;
  const double hw = l.platform.half_width;

  BayPart platform = part("platform", "#8a6a4a");
  addBoxMinMax(platform, {-hw, l.platform.y_min, -l.platform.thickness}, {hw, l.platform.y_max, 0});
  parts.push_back(platform);

  // Boxes equally wide across the platform; neighbours overlap by 1 cm.
  BayPart front = part("front", "#7a5535");
  const int n = static_cast<int>(l.front.depth.size());
  const double width = 2 * hw / n;
  for (int b = 0; b < n; ++b) {
    const double x0 = -hw + width * b - (b > 0 ? 0.005 : 0.0);
    const double x1 = -hw + width * (b + 1) + (b < n - 1 ? 0.005 : 0.0);
    addBoxMinMax(front, {x0, l.front.y, -kSink},
                 {x1, l.front.y + l.front.depth[b], l.front.height[b]});
  }
  parts.push_back(front);

  // Body on two mount rails (entering the body by 1 cm) with the tunnel between them; lift tabs
  // stand tab_height above the top and enter it by 1 cm.
  BayPart engine = part("engine", "#9c5b2e");
  const Eigen::Vector3d half_body = 0.5 * l.engine.body;
  const double t = l.engine.tunnel, top = l.engineTop();
  const Vector2d& c = l.engine.centre;
  const double yaw = l.engine.yaw;
  addFrameBox(engine, c, yaw, {-half_body.x(), -half_body.y(), t},
              {half_body.x(), half_body.y(), top});
  const double rl = l.railHalfLength(), rc = l.railCentreY();
  for (int s = -1; s <= 1; s += 2) {
    addFrameBox(engine, c, yaw, {-rl, s * rc - 0.025, -kSink}, {rl, s * rc + 0.025, t + 0.01});
  }
  const Vector2d tab = l.tabOffset(), tab_half = 0.5 * l.engine.tab;
  for (int sx = -1; sx <= 1; sx += 2) {
    for (int sy = -1; sy <= 1; sy += 2) {
      const Vector3d centre(sx * tab.x(), sy * tab.y(), 0);
      addFrameBox(engine, c, yaw, centre + Vector3d(-tab_half.x(), -tab_half.y(), top - 0.01),
                  centre + Vector3d(tab_half.x(), tab_half.y(), top + l.engine.tab_height));
    }
  }
  parts.push_back(engine);

  BayPart tank = part("tank", "#a67b50");
  addStandingBox(tank, l.tank.box);
  const Vector3d tube =
      boxFrameToWorld(l.tank.box, {l.tank.tube_offset.x(), l.tank.tube_offset.y(), 0});
  tank.cylinders.push_back({{tube.x(), tube.y(), l.tank.box.top - 0.05},
                            {tube.x(), tube.y(), l.tank.box.top + l.tank.tube_height},
                            l.tank.tube_radius});
  parts.push_back(tank);

  BayPart alternator = part("alternator", "#8f6540");
  addStandingBox(alternator, l.alternator);
  parts.push_back(alternator);

  // Plate 4 cm thick, r + 1 cm wide either side of the axis, 8 cm above it; the pulley enters it
  // by 5 mm.
  BayPart pulley = part("pulley", "#6e4a2c");
  const double py = l.pulley.y, pz = l.pulley.z, half_plate = l.pulley.radius + 0.01;
  addBoxMinMax(pulley, {l.pulley.plate_x - 0.02, py - half_plate, -kSink},
               {l.pulley.plate_x + 0.02, py + half_plate, pz + 0.08});
  pulley.cylinders.push_back(
      {{l.pulleyFaceX() - l.pulley.length, py, pz}, {l.pulleyFaceX(), py, pz}, l.pulley.radius});
  parts.push_back(pulley);

  if (l.hood.present) {
    // A 3 cm plate across the platform from the lower to the upper edge, on two posts near its
    // back corners whose tops enter the plate by 5 mm.
    BayPart hood = part("hood", "#b08a62");
    const Vector3d lower(0, l.hood.lower_y, l.hood.lower_z);
    const Vector3d upper(0, l.hood.upper_y, l.hoodZ(l.hood.upper_y));
    hood.boxes.push_back({0.5 * (lower + upper), Vector3d(hw, 0.5 * (upper - lower).norm(), 0.015),
                          rotationX(l.hood.angle)});
    const double post_y = l.hood.upper_y - 0.05;
    for (int s = -1; s <= 1; s += 2) {
      const double x = s * (hw - 0.06);
      addBoxMinMax(hood, {x - 0.02, post_y - 0.02, -kSink},
                   {x + 0.02, post_y + 0.02, l.hoodZ(post_y) - 0.005});
    }
    parts.push_back(hood);
  }
  for (BayPart& p : parts) buildMesh(p);
  return parts;
}

double bayDistance(const std::vector<BayPart>& parts, const Eigen::Vector3d& p) {
  double d = std::numeric_limits<double>::infinity();
  for (const BayPart& part : parts) {
    for (const BoxSolid& b : part.boxes) d = std::min(d, signedDistance(b, p));
    for (const CylinderSolid& c : part.cylinders) d = std::min(d, signedDistance(c, p));
  }
  return d;
}

}  // namespace augment
