#include "augment/generated_scripts.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>

#include "augment/polyline.h"
#include "core/input_error.h"

namespace augment {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;

constexpr double kRopeLength = 0.8;             // scenes' rope.length; polylines are fitted to it
constexpr double kRopeRadius = 0.01;            // scenes' rope.radius
constexpr double kOnTop = kRopeRadius + 0.005;  // height of a rope lying on a surface (centre)
constexpr int kSubDraws = 40;                   // sub-draws per draw before a category gives up

std::uint64_t scriptSeed(std::uint64_t scene_seed, const std::string& name, int draw,
                         int sub_draw) {
  std::uint64_t s = splitmix64(scene_seed ^ fnv1a64("generated_script:" + name));
  s = splitmix64(s ^ static_cast<std::uint64_t>(draw));
  return splitmix64(s ^ static_cast<std::uint64_t>(sub_draw));
}

// Moves both end points along their segments (equally) so that the polyline is `length` long.
void fitEnds(Points& via, double length) {
  const double extra = 0.5 * (length - polylineLength(via));
  const size_t n = via.size();
  via[0] += extra * (via[0] - via[1]).normalized();
  via[n - 1] += extra * (via[n - 1] - via[n - 2]).normalized();
}

// The grippers' waypoints, built move by move from the rope's end points.
struct Moves {
  std::array<Vector3d, 2> at;
  std::vector<Action> actions;
  void by(const Vector3d& left, const Vector3d& right) {
    at[0] += left;
    at[1] += right;
    actions.push_back({at});
  }
};

std::string fmt(const char* format, double a, double b = 0, double c = 0) {
  char buffer[320];
  std::snprintf(buffer, sizeof(buffer), format, a, b, c);
  return buffer;
}

// One draw of a category: the polyline, the moves and one sentence.
struct Draw {
  Points via;
  std::vector<Action> waypoints;
  std::string description;
};

using Drawer = std::function<std::optional<Draw>(const EngineBayLayout&, Rng&)>;

// Lowest y of the engine's footprint: the back of the free band in front of the engine.
double engineFrontY(const EngineBayLayout& l) {
  const Footprint f = engineFootprint(l);
  return std::min({f[0].y(), f[1].y(), f[2].y(), f[3].y()});
}

// Engine frame: x along the body (the tunnel's direction), y across, z world.
Vector3d engineDelta(const EngineBayLayout& l, const Vector3d& d) {
  return rotationZ(l.engine.yaw) * d;
}

std::optional<Draw> drapedEngine(const EngineBayLayout& l, Rng& rng) {
  auto u = [&](double a, double b) { return rng.uniform(a, b); };
  const double hx = 0.5 * l.engine.body.x();
  // Between the two rows of lift tabs, 1.5 cm clear of them.
  const double lane =
      std::max(0.0, l.tabOffset().y() - 0.5 * l.engine.tab.y() - kRopeRadius - 0.015);
  const double y0 = u(-lane, lane), z = l.engineTop() + kOnTop;
  // The rope bends 2 cm outside the top's edges, so its 3.3 cm segments clear the corners.
  const double edge = hx + 0.02;
  const double side = 0.5 * (kRopeLength - 2 * edge);  // each flank's share of the rope
  // How far out each end hangs: steep beside a close neighbour (tank, pulley), or far out.
  const double dl = u(0.06, 0.19), dr = u(0.06, 0.19), dyl = u(-0.04, 0.04), dyr = u(-0.04, 0.04);
  const double drop_l = std::sqrt(side * side - dl * dl - dyl * dyl);
  const double drop_r = std::sqrt(side * side - dr * dr - dyr * dyr);
  Draw out;
  out.via = {engineFrameToWorld(l, {-edge - dl, y0 + dyl, z - drop_l}),
             engineFrameToWorld(l, {-edge, y0, z}), engineFrameToWorld(l, {edge, y0, z}),
             engineFrameToWorld(l, {edge + dr, y0 + dyr, z - drop_r})};
  Moves m{{out.via.front(), out.via.back()}, {}};
  // Lift, coming in a little; then drag sideways, the end that moves toward the body staying
  // 4 cm off its flank.
  const double lift = u(0.08, 0.12);
  const double in_l = std::min(u(0.02, 0.05), dl - 0.05), in_r = std::min(u(0.02, 0.05), dr - 0.05);
  m.by(engineDelta(l, {std::max(in_l, 0.0), 0, lift}),
       engineDelta(l, {-std::max(in_r, 0.0), 0, lift}));
  const double room_plus = dl - std::max(in_l, 0.0) - 0.04,
               room_minus = dr - std::max(in_r, 0.0) - 0.04;
  double sign = rng.uniform01() < 0.5 ? -1 : 1;
  if ((sign > 0 ? room_plus : room_minus) < 0.03) sign = -sign;
  const double sideways = sign * std::min(u(0.05, 0.08), sign > 0 ? room_plus : room_minus);
  if (std::abs(sideways) < 0.03) return std::nullopt;
  const Vector3d drag = engineDelta(l, {sideways, 0, u(0, 0.02)});
  m.by(drag, drag);
  const bool raise_left = rng.uniform01() < 0.5;
  const Vector3d raise(0, -u(0.02, 0.05), u(0.10, 0.15)), follow(0, -u(0, 0.02), u(0, 0.05));
  m.by(raise_left ? raise : follow, raise_left ? follow : raise);
  out.waypoints = m.actions;
  out.description =
      fmt("Rope laid across the engine top (z %.3f) between the lift tabs, both sides hanging "
          "%.2f m down its flanks; the grippers lift it, drag it %.2f m sideways across the top, "
          "then raise one end.",
          z, 0.5 * (drop_l + drop_r), std::abs(sideways));
  return out;
}

std::optional<Draw> drapedAlternator(const EngineBayLayout& l, Rng& rng) {
  auto u = [&](double a, double b) { return rng.uniform(a, b); };
  const StandingBox& a = l.alternator;
  const double hx = a.half.x(), y0 = u(-0.4, 0.4) * a.half.y(), z = a.top + kOnTop;
  // The right end hangs down the alternator's outer flank, the left one rises over the gap to
  // the engine, so each arm stays on its own side.
  const double edge = hx + 0.02;  // as for the engine
  const Vector3d p1(-edge, y0, z), p2(edge, y0, z);
  const double drop = u(0.09, std::min(0.14, z - 0.05));
  const Vector3d p3(edge + u(0.02, 0.03), y0, z - drop);
  const double rise = kRopeLength - (p2 - p1).norm() - (p3 - p2).norm();
  const double tilt = u(0.15, 0.45);  // from vertical, toward the engine
  const Vector3d p0 = p1 + rise * Vector3d(-std::sin(tilt), 0, std::cos(tilt));
  Draw out;
  out.via = {boxFrameToWorld(a, p0), boxFrameToWorld(a, p1), boxFrameToWorld(a, p2),
             boxFrameToWorld(a, p3)};
  Moves m{{out.via.front(), out.via.back()}, {}};
  m.by(Vector3d::Zero(), {0, 0, u(0.06, 0.10)});
  const Vector3d toward_robot(0, -u(0.04, 0.07), 0);
  m.by(toward_robot, toward_robot);
  m.by({-u(0.02, 0.05), 0, -u(0.08, 0.12)}, {0, 0, -u(0, 0.03)});
  out.waypoints = m.actions;
  out.description =
      fmt("Rope draped over the alternator top (z %.3f), its right end hanging %.2f m down the "
          "outer flank and its left end held high over the gap to the engine; the right end "
          "rises, both drag the rope %.2f m along the top toward the robot, then the left end "
          "comes down.",
          z, drop, -toward_robot.y());
  return out;
}

std::optional<Draw> onPlatform(const EngineBayLayout& l, Rng& rng) {
  auto u = [&](double a, double b) { return rng.uniform(a, b); };
  const double y0 = l.frontBack() + 0.05 + u(0, 0.03);
  const double depth = std::min(u(0.10, 0.15), engineFrontY(l) - 0.04 - y0);
  if (depth < 0.07) return std::nullopt;
  const double cx = u(-0.05, 0.05), flare = u(0.02, 0.04), h = u(0.05, 0.07);
  const double leg = std::sqrt(flare * flare + depth * depth +
                               (h - kRopeRadius - 0.001) * (h - kRopeRadius - 0.001));
  const double w = 0.5 * kRopeLength - leg - flare;  // half the U's opening
  const double zb = kRopeRadius + 0.001;
  Draw out;
  out.via = {{cx - w, y0, h},
             {cx - w - flare, y0 + depth, zb},
             {cx + w + flare, y0 + depth, zb},
             {cx + w, y0, h}};
  Moves m{{out.via.front(), out.via.back()}, {}};
  const double sign = rng.uniform01() < 0.5 ? -1 : 1;
  const Vector3d drag(sign * u(0.06, 0.10), -u(0, 0.02), 0);
  m.by(drag, drag);
  const Vector3d lift(sign * u(0.02, 0.04), -u(0, 0.02), u(0.13, 0.18));
  if (sign > 0) {
    m.by(lift, Vector3d::Zero());  // the trailing (left) end comes up
  } else {
    m.by(Vector3d::Zero(), lift);
  }
  out.waypoints = m.actions;
  out.description =
      fmt("Rope lying in a U (%.2f m deep) on the platform between the front panel and the "
          "engine; the grippers drag it %.2f m sideways, then lift the trailing end %.2f m.",
          depth, std::abs(drag.x()), lift.z());
  return out;
}

std::optional<Draw> onPlatformPush(const EngineBayLayout& l, Rng& rng) {
  auto u = [&](double a, double b) { return rng.uniform(a, b); };
  const double y_lo = l.frontBack() + 0.06, y_hi = engineFrontY(l) - 0.06;
  if (y_hi < y_lo) return std::nullopt;
  const double yc = u(std::min(y_hi, y_lo + 0.04), std::min(y_hi, y_lo + 0.12));
  const double slope = u(-0.05, 0.05);
  const double cx = u(-0.03, 0.03), a = u(0.06, 0.08), zb = kRopeRadius + 0.001, ze = 0.04;
  const double stretch = std::sqrt(1 + slope * slope);
  const double end = std::sqrt(a * a * stretch * stretch + (ze - zb) * (ze - zb));
  const double s = (0.5 * kRopeLength - end) / stretch;
  auto at = [&](double x, double z) { return Vector3d(cx + x, yc + slope * x, z); };
  Draw out;
  out.via = {at(-s - a, ze), at(-s, zb), at(s, zb), at(s + a, ze)};
  Moves m{{out.via.front(), out.via.back()}, {}};
  const double push = u(0.10, 0.14);
  m.by({push, 0, 0}, {-u(0.10, 0.14), 0, 0});
  // Toward the robot in two steps, stopping short of the front panel.
  const double room = std::min(m.at[0].y(), m.at[1].y()) - (l.frontBack() + 0.045);
  const double drag = std::min(u(0.05, 0.08), room);
  if (drag < 0.03) return std::nullopt;
  m.by({0, -0.5 * drag, u(0, 0.01)}, {0, -0.5 * drag, u(0, 0.01)});
  m.by({u(-0.02, 0.02), -0.5 * drag, 0}, {u(-0.02, 0.02), -0.5 * drag, 0});
  out.waypoints = m.actions;
  out.description =
      fmt("Rope lying almost straight across the platform in front of the engine; the grippers "
          "push its ends %.2f m together so it bends on the platform, then drag it %.2f m toward "
          "the robot.",
          push, drag);
  return out;
}

std::optional<Draw> hangingFree(const EngineBayLayout& l, Rng& rng) {
  auto u = [&](double a, double b) { return rng.uniform(a, b); };
  const double y_lo = std::max(l.frontBack() + 0.10, 0.33);
  const double y_hi = std::max(y_lo, engineFrontY(l) - 0.10);
  const Vector3d c(u(-0.08, 0.08), u(y_lo, y_hi), u(0.64, 0.72));
  const double s = u(0.20, 0.27), heading = u(-0.25, 0.25);
  const Vector3d e = s * Vector3d(std::cos(heading), std::sin(heading), 0);
  const double depth = std::sqrt(0.25 * kRopeLength * kRopeLength - s * s);
  Draw out;
  out.via = {c - e, c - Vector3d(0, 0, depth), c + e};
  Moves m{{out.via.front(), out.via.back()}, {}};
  const Vector3d carry(0, -u(0.04, 0.08), u(0.04, 0.08));
  const double narrow = u(0.02, 0.05);
  m.by(carry + narrow * e.normalized(), carry - narrow * e.normalized());
  const double turn = (rng.uniform01() < 0.5 ? -1 : 1) * u(0.25, 0.5);
  const Vector3d mid = 0.5 * (m.at[0] + m.at[1]);
  const Eigen::Matrix3d R = rotationZ(turn);
  const Vector3d up(0, 0, u(0, 0.05));
  m.by(mid + R * (m.at[0] - mid) + up - m.at[0], mid + R * (m.at[1] - mid) + up - m.at[1]);
  // Back toward the start, at most 19 cm per gripper.
  const Vector3d offset(u(-0.02, 0.02), u(-0.02, 0.02), 0.03);
  std::array<Vector3d, 2> back = {out.via.front() + offset - m.at[0],
                                  out.via.back() + offset - m.at[1]};
  const double longest = std::max(back[0].norm(), back[1].norm());
  if (longest > 0.19) {
    for (Vector3d& b : back) b *= 0.19 / longest;
  }
  m.by(back[0], back[1]);
  out.waypoints = m.actions;
  out.description =
      fmt("Rope hanging between the grippers in free space in front of and above the engine "
          "(ends at z %.2f); the grippers carry it up and toward the robot, turn it by %.2f rad, "
          "and bring it back.",
          c.z(), turn);
  return out;
}

std::optional<Draw> hangingAboveEngine(const EngineBayLayout& l, Rng& rng) {
  auto u = [&](double a, double b) { return rng.uniform(a, b); };
  const double s = u(0.26, 0.30), skew = u(-0.03, 0.03), y0 = u(-0.03, 0.03);
  const double zb = l.tabTop() + u(0.05, 0.08);  // lowest point of the V, above the lift tabs
  const double h = std::sqrt(0.25 * kRopeLength * kRopeLength - s * s - skew * skew);
  Draw out;
  out.via = {engineFrameToWorld(l, {-s, y0 - skew, zb + h}), engineFrameToWorld(l, {0, y0, zb}),
             engineFrameToWorld(l, {s, y0 + skew, zb + h})};
  Moves m{{out.via.front(), out.via.back()}, {}};
  const double sign = rng.uniform01() < 0.5 ? -1 : 1;
  const Vector3d across = engineDelta(l, {sign * u(0.06, 0.10), 0, u(0, 0.02)});
  m.by(across, across);
  const Vector3d along =
      engineDelta(l, {-sign * u(0.08, 0.14), 0, u(0.01, 0.03)}) + Vector3d(0, -u(0.03, 0.06), 0);
  m.by(along, along);
  out.waypoints = m.actions;
  out.description =
      fmt("Rope hanging in free space %.2f m above the engine's lift tabs (at its lowest, as "
          "laid out), carried across and along the engine without touching it.",
          zb - l.tabTop());
  return out;
}

std::optional<Draw> snaggedPulley(const EngineBayLayout& l, Rng& rng) {
  auto u = [&](double a, double b) { return rng.uniform(a, b); };
  const double r = l.pulley.radius, rho = r + 0.016, x = l.pulleyMidX();
  auto at = [&](const Vector2d& yz) {  // (y, z) relative to the pulley's axis
    return Vector3d(x, l.pulley.y + yz.x(), l.pulley.z + yz.y());
  };
  // Over the rim from the front (a low dip in front of the pulley) to the back end, held low;
  // the rim is followed every 22.5 degrees, so the chords stay clear of it.
  std::vector<Vector2d> yz = {{-(r + u(0.10, 0.14)), u(0.01, 0.05)}};
  for (int k = 0; k < 5; ++k) {
    const double angle = M_PI * (0.75 - 0.125 * k);
    yz.push_back(rho * Vector2d(std::cos(angle), std::sin(angle)));
  }
  yz.push_back({r + u(0.09, 0.13), -u(0.0, 0.04)});
  double rest = kRopeLength;
  for (size_t i = 1; i < yz.size(); ++i) rest -= (yz[i] - yz[i - 1]).norm();
  const Vector2d up = Vector2d(-u(0.05, 0.20), 1).normalized();  // the front end rises
  yz.insert(yz.begin(), yz.front() + rest * up);
  Draw out;
  for (const Vector2d& p : yz) out.via.push_back(at(p));
  Moves m{{out.via.front(), out.via.back()}, {}};
  const double pull = u(0.04, 0.06);
  m.by({0, -pull, 0}, Vector3d::Zero());
  m.by({-u(0, 0.03), -u(0.01, 0.03), u(0.02, 0.05)}, Vector3d::Zero());
  m.by(Vector3d::Zero(), {0, -u(0, 0.02), u(0.06, 0.10)});
  out.waypoints = m.actions;
  out.description =
      fmt("Rope hooked over the pulley (r %.3f) with its back end held low behind it; the front "
          "gripper pulls %.2f m toward the robot and the rope wraps around the rim instead of "
          "coming free, then the back end is lifted.",
          r, pull);
  return out;
}

std::optional<Draw> snaggedTank(const EngineBayLayout& l, Rng& rng) {
  auto u = [&](double a, double b) { return rng.uniform(a, b); };
  const StandingBox& tank = l.tank.box;
  const Vector2d tube = l.tank.tube_offset;
  const double rho = l.tank.tube_radius + u(0.018, 0.024);
  const double front = tube.y() + tank.half.y();  // tube axis to the tank's front edge
  const double k = std::sqrt(0.5);
  auto at = [&](double x, double y, double z) {  // tank frame, relative to the tube and the top
    return boxFrameToWorld(tank, {tube.x() + x, tube.y() + y, tank.top + z});
  };
  // Both ends in front of the tank, the middle looped behind the tube on the tank top.
  Draw out;
  out.via = {at(-u(0.07, 0.10), -(front + u(0.12, 0.16)), u(0.14, 0.19)),
             at(-(rho + 0.005), -(front - 0.02), 0.02),
             at(-k * rho, k * rho, 0.015),
             at(0, rho, 0.015),
             at(k * rho, k * rho, 0.015),
             at(rho + 0.005, -(front - 0.02), 0.02),
             at(u(0.07, 0.10), -(front + u(0.12, 0.16)), u(0.14, 0.19))};
  fitEnds(out.via, kRopeLength);
  Moves m{{out.via.front(), out.via.back()}, {}};
  const Eigen::Matrix3d R = rotationZ(tank.yaw);
  const double lower = u(0.04, 0.07);
  m.by({0, 0, -lower}, {0, 0, -lower});
  const double spread = u(0.02, 0.04), back = u(0.01, 0.03);
  m.by(R * Vector3d(-spread, back, 0), R * Vector3d(spread, back, 0));
  const double pull = u(0.03, 0.06), raise = u(0.04, 0.07), in = u(0.02, 0.05);
  m.by(R * Vector3d(in, -pull, raise), R * Vector3d(-in, -pull, raise));
  out.waypoints = m.actions;
  out.description =
      fmt("Rope looped behind the tank's filler tube (r %.3f) on the tank top, both ends held in "
          "front of the tank; the grippers lower, spread and pull %.2f m toward the robot, and "
          "the rope stays caught on the tube.",
          l.tank.tube_radius, pull);
  return out;
}

std::optional<Draw> underEnginePull(const EngineBayLayout& l, Rng& rng) {
  auto u = [&](double a, double b) { return rng.uniform(a, b); };
  const double y = u(-0.02, 0.02), z = 0.5 * l.engine.tunnel;
  const double mouth = l.railHalfLength() + u(0.04, 0.06);
  const double rise = 0.5 * kRopeLength - mouth;  // each end's share beyond the tunnel
  // The ends rise out of the tunnel's mouths, outward and toward the robot (steeper beside a
  // close neighbour).
  const Vector3d dir_l = Vector3d(-u(0.02, 0.11), -u(0.0, 0.11), u(0.13, 0.17)).normalized();
  const Vector3d dir_r = Vector3d(u(0.02, 0.11), -u(0.0, 0.11), u(0.13, 0.17)).normalized();
  const Vector3d west(-mouth, y, z), east(mouth, y, z);
  Draw out;
  out.via = {engineFrameToWorld(l, west + rise * dir_l), engineFrameToWorld(l, west),
             engineFrameToWorld(l, east), engineFrameToWorld(l, east + rise * dir_r)};
  Moves m{{out.via.front(), out.via.back()}, {}};
  double pulled = 0;
  for (int step = 0; step < 2; ++step) {
    const double dx = u(0.02, 0.04);
    pulled += dx;
    m.by(engineDelta(l, {-dx, -u(0, 0.02), u(0.01, 0.03)}),
         engineDelta(l, {-u(0.02, 0.04), u(0, 0.02), -u(0.03, 0.05)}));
  }
  out.waypoints = m.actions;
  out.description =
      fmt("Rope threaded through the %.3f m tunnel between the engine's mount rails; the left "
          "gripper pulls it %.2f m west while the right one follows toward the tunnel's east "
          "mouth, sliding the rope under the engine.",
          l.engine.tunnel, pulled);
  return out;
}

struct Category {
  std::string name;
  std::string category;  // as the bundled recordings' label.category
  Drawer draw;
};

// The one list of generated script categories.
const std::vector<Category>& categories() {
  static const std::vector<Category> list = {
      {"draped_engine", "draped", drapedEngine},
      {"draped_alternator", "draped", drapedAlternator},
      {"on_platform", "on_platform", onPlatform},
      {"on_platform_push", "on_platform", onPlatformPush},
      {"hanging_free", "hanging", hangingFree},
      {"hanging_above_engine", "hanging", hangingAboveEngine},
      {"snagged_pulley", "snagged", snaggedPulley},
      {"snagged_tank", "snagged", snaggedTank},
      {"under_engine_pull", "under_engine", underEnginePull},
  };
  return list;
}

// Files hold 0.1 mm: short numbers, and the script read back is the script simulated.
Vector3d rounded(const Vector3d& p) {
  return (p * 1e4).array().round().matrix() / 1e4;
}

// The robot's tools reach x in [-0.45, 0.45], y in [0.2, 1.1], z up to about 0.85 (left arm
// x < 0.15, right arm x > -0.15; assets/robot/README.md); the pulley scripts reach farther
// across, as the bundled ones do.
std::string gripperProblem(const std::array<Vector3d, 2>& g, const std::vector<BayPart>& parts,
                           const std::string& where, bool check_spread = true) {
  for (int k = 0; k < 2; ++k) {
    const Vector3d& p = g[k];
    const char* side = k == 0 ? "left" : "right";
    if (p.x() < -0.5 || p.x() > 0.5 || p.y() < 0.18 || p.y() > 1.15 || p.z() < 0.03 ||
        p.z() > 0.88) {
      return where + ": " + side + " gripper outside the reach box";
    }
    if ((k == 0 && p.x() > 0.36) || (k == 1 && p.x() < -0.36)) {
      return where + ": " + side + " gripper too far across";
    }
    if (bayDistance(parts, p) < 0.03) return where + ": " + side + " gripper within 3 cm of a part";
  }
  if (g[0].x() > g[1].x()) return where + ": the grippers cross";
  if (check_spread && (g[0] - g[1]).norm() > 0.78) {
    return where + ": grippers farther apart than the rope allows";
  }
  return "";
}

}  // namespace

const std::vector<std::string>& generatedScriptNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const Category& c : categories()) n.push_back(c.name);
    return n;
  }();
  return names;
}

std::string scriptProblem(const RecordingScript& script, const std::vector<BayPart>& parts) {
  const double length = polylineLength(script.via);
  if (std::abs(length - kRopeLength) > 2e-3) {
    return fmt("rope polyline is %.4f m long, expected %.1f", length, kRopeLength);
  }
  // The initial rope (and between its points) clear of every part, inside the workspace.
  const Points rope = ropeFromPolyline(script.via, 25, kRopeLength);
  for (size_t i = 0; i + 1 < rope.size(); ++i) {
    for (int s = 0; s < 4; ++s) {
      const Vector3d p = rope[i] + (s / 4.0) * (rope[i + 1] - rope[i]);
      if (bayDistance(parts, p) < kRopeRadius - 0.001) {
        return "initial rope enters a part near point " + std::to_string(i);
      }
      if (p.x() < -0.5 || p.x() > 0.5 || p.y() < 0.15 || p.y() > 1.2 || p.z() > 0.8) {
        return "initial rope leaves the workspace near point " + std::to_string(i);
      }
    }
  }
  std::array<Vector3d, 2> at = {rope.front(), rope.back()};
  // The start is the polyline's ends: as far apart as it allows.
  std::string problem = gripperProblem(at, parts, "start", /*check_spread=*/false);
  for (size_t w = 0; w < script.waypoints.size() && problem.empty(); ++w) {
    const std::string where = "waypoint " + std::to_string(w);
    const std::array<Vector3d, 2>& to = script.waypoints[w].grippers;
    const double move = std::max((to[0] - at[0]).norm(), (to[1] - at[1]).norm());
    if (move < 0.02 || move > 0.20)
      return where + fmt(": moves %.3f m, expected 0.02 to 0.2", move);
    for (int s = 1; s <= 10 && problem.empty(); ++s) {  // straight gripper paths stay clear
      for (int k = 0; k < 2; ++k) {
        if (bayDistance(parts, at[k] + (s / 10.0) * (to[k] - at[k])) < 0.02) {
          problem = where + ": a gripper's path passes within 2 cm of a part";
        }
      }
    }
    if (problem.empty()) problem = gripperProblem(to, parts, where);
    at = to;
  }
  return problem;
}

std::optional<RecordingScript> generateScript(const EngineBayLayout& layout,
                                              const std::vector<BayPart>& parts,
                                              std::uint64_t scene_seed, const std::string& name,
                                              int draw, std::string* problem) {
  const auto it = std::find_if(categories().begin(), categories().end(),
                               [&](const Category& c) { return c.name == name; });
  AUGSCOPE_CHECK(it != categories().end(), "unknown generated script \"%s\"", name.c_str());
  std::string last = "the layout leaves no room for it";
  for (int sub = 0; sub < kSubDraws; ++sub) {
    Rng rng(scriptSeed(scene_seed, name, draw, sub));
    const std::optional<Draw> d = it->draw(layout, rng);
    if (!d) continue;
    RecordingScript script;
    script.file = name + ".json";
    script.name = name;
    script.category = it->category;
    script.description = d->description + " Generated: scene seed " + std::to_string(scene_seed) +
                         ", draw " + std::to_string(draw) + ".";
    for (const Vector3d& p : d->via) script.via.push_back(rounded(p));
    for (const Action& a : d->waypoints) {
      script.waypoints.push_back({{rounded(a.grippers[0]), rounded(a.grippers[1])}});
    }
    last = scriptProblem(script, parts);
    if (last.empty()) return script;
  }
  if (problem != nullptr) *problem = last;
  return std::nullopt;
}

nlohmann::ordered_json scriptJson(const RecordingScript& script, const std::string& scene_ref) {
  auto xyz = [](const Vector3d& p) { return nlohmann::ordered_json::array({p.x(), p.y(), p.z()}); };
  nlohmann::ordered_json rope = nlohmann::ordered_json::array();
  for (const Vector3d& p : script.via) rope.push_back(xyz(p));
  nlohmann::ordered_json waypoints = nlohmann::ordered_json::array();
  for (const Action& a : script.waypoints) {
    waypoints.push_back({{"left", xyz(a.grippers[0])}, {"right", xyz(a.grippers[1])}});
  }
  nlohmann::ordered_json j;
  j["name"] = script.name;
  j["category"] = script.category;
  j["description"] = script.description;
  j["scene"] = scene_ref;
  j["seed"] = script.seed;
  j["jitter"] = script.jitter;
  j["rope"] = rope;
  j["waypoints"] = waypoints;
  return j;
}

}  // namespace augment
