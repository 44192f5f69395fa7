// EngineBayLayout: the numbers that define one engine bay like the bundled one
// (tools/gen_engine_bay.cpp, assets/meshes/README.md): a platform whose top is z = 0, a front panel
// of several boxes along its front edge, an engine block on two mount rails (a tunnel under it)
// with four lift tabs, a coolant tank with a filler tube on the left, an alternator on the right,
// a pulley on a bracket plate at the right front, and optionally an open hood at the back. World
// frame, metres, z up; the robot stands at y = -0.15 facing +y (scenes/engine_bay.json).
//
// drawLayout() jitters sizes, positions and yaws around the bundled layout (ranges in
// docs/generated_scenes.md) and redraws until the layout keeps the gaps the recording scripts
// need (layoutProblem()); bayParts() turns a layout into parts, each a union of boxes and
// cylinders (augment/mesh_shapes.h) with its mesh. Parts standing on the platform sink kSink into
// it so no two faces are coplanar.
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "augment/mesh.h"
#include "augment/mesh_shapes.h"
#include "augment/seeds.h"

namespace augment {

constexpr double kSink = 0.01;  // depth by which parts standing on the platform enter it

// A box standing on the platform (bottom at -kSink).
struct StandingBox {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();  // footprint centre (x, y)
  double yaw = 0;                                    // about z
  Eigen::Vector2d half = Eigen::Vector2d::Zero();    // footprint half extents, box frame
  double top = 0;                                    // z of the top face
};

struct EngineBayLayout {
  struct Platform {
    double half_width = 0.5;  // x in [-half_width, half_width]
    double y_min = 0.075, y_max = 1.825;
    double thickness = 0.09;  // thin enough to stay inside the SDF grid (z >= -0.1)
  } platform;
  struct Front {
    double y = 0.085;                   // front face
    std::vector<double> depth, height;  // per box, boxes equally wide across the platform
  } front;
  struct Engine {
    Eigen::Vector2d centre{0.0, 0.75};
    double yaw = 0.2;
    Eigen::Vector3d body{0.29, 0.34, 0.30};  // full size in the engine frame
    double tunnel = 0.06;                    // clear height under the body
    double tab_height = 0.04;                // how far the lift tabs stand above the top
    Eigen::Vector2d tab{0.10, 0.09};         // lift tab footprint
  } engine;
  struct Tank {
    StandingBox box;
    Eigen::Vector2d tube_offset = Eigen::Vector2d::Zero();  // tube axis in the tank frame
    double tube_radius = 0.035;
    double tube_height = 0.08;  // above the tank top
  } tank;
  StandingBox alternator;
  struct Pulley {
    double plate_x = 0.37;      // bracket plate centre x (plate 4 cm thick, along y and z)
    double y = 0.55, z = 0.22;  // pulley axis (along x, on the plate's -x side)
    double radius = 0.07;
    double length = 0.065;
  } pulley;
  struct Hood {
    bool present = true;
    double lower_y = 1.30, lower_z = 0.10;  // front (lower) edge of the plate's mid-plane
    double upper_y = 1.80;                  // back edge
    double angle = 0.733;                   // rise, radians
  } hood;

  // Derived numbers the scripts place ropes by.
  double engineTop() const { return engine.tunnel + engine.body.z(); }
  double tabTop() const { return engineTop() + engine.tab_height; }
  double railHalfLength() const { return 0.5 * engine.body.x() + 0.015; }
  double railCentreY() const { return 0.5 * engine.body.y() - 0.03; }  // rails 5 cm wide
  Eigen::Vector2d tabOffset() const;  // lift tab centres at (±x, ±y) in the engine frame
  double frontBack() const;           // largest y of the front panel
  double pulleyFaceX() const { return pulley.plate_x - 0.02 + 0.005; }  // cylinder's +x end
  double pulleyMidX() const { return pulleyFaceX() - 0.5 * pulley.length; }
  double hoodZ(double y) const;  // z of the hood plate's mid-plane at y
};

// A 2-D convex quadrilateral (counter-clockwise) in the xy plane.
using Footprint = std::array<Eigen::Vector2d, 4>;
Footprint engineFootprint(const EngineBayLayout& layout);
Footprint boxFootprint(const StandingBox& box);
Footprint pulleyFootprint(const EngineBayLayout& layout);
Footprint frontFootprint(const EngineBayLayout& layout);
// Smallest distance between two footprints; <= 0 when they overlap.
double footprintGap(const Footprint& a, const Footprint& b);

// Points of a part's frame in the world: x, y in the part's yawed frame about `centre`, z as is.
Eigen::Vector3d boxFrameToWorld(const StandingBox& box, const Eigen::Vector3d& p);
Eigen::Vector3d engineFrameToWorld(const EngineBayLayout& layout, const Eigen::Vector3d& p);

// The bundled engine bay's layout (hood included), for reference and tests.
EngineBayLayout bundledLayout();
// Empty when the layout keeps every gap the scripts need, else what it breaks.
std::string layoutProblem(const EngineBayLayout& layout);
// A layout jittered around the bundled one; redraws (bounded) until layoutProblem() is empty.
EngineBayLayout drawLayout(Rng& rng);

// One environment part: a union of solids and their closed mesh, world frame.
struct BayPart {
  std::string name;   // platform, front, engine, tank, alternator, pulley, hood
  std::string color;  // "#rrggbb", as in scenes/engine_bay.json
  std::vector<BoxSolid> boxes;
  std::vector<CylinderSolid> cylinders;
  TriangleMesh mesh;
};
std::vector<BayPart> bayParts(const EngineBayLayout& layout);
// Signed distance from p to the nearest part (negative inside one).
double bayDistance(const std::vector<BayPart>& parts, const Eigen::Vector3d& p);

}  // namespace augment
