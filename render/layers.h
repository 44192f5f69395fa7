// The concrete layers (see layer.h for what a layer is). Each takes plain arrays in metres and RGB
// colours in [0, 1]; setters drop the GPU buffers so the next draw rebuilds them. Triangle counts
// stay small on purpose, since llvmpipe's frame time grows with them (docs/benchmarks.md): tubes
// are continuous 12-sided tubes with 12x6 spheres at the ends, glyphs 10-sided.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "render/colormap.h"
#include "render/layer.h"

namespace render {

using Points = std::vector<Eigen::Vector3d>;
using Colors = std::vector<Eigen::Vector3f>;

// A triangle mesh in one colour (or one colour per vertex), flat or smooth shaded, lit by default.
class MeshLayer : public Layer {
 public:
  MeshLayer(std::string name, Points vertices, std::vector<Eigen::Vector3i> triangles,
            Eigen::Vector3f color);
  void setVertices(Points vertices);
  void setVertexColors(Colors colors);  // one per vertex (empty: the single colour)
  bool smooth = false;                  // false: flat faces (crisp boxes); true: averaged normals
  bool lit = true;
  std::vector<Batch> build() const override;

 private:
  Points vertices_;
  std::vector<Eigen::Vector3i> triangles_;
  Eigen::Vector3f color_;
  Colors vertex_colors_;
};

// Tubes of a real radius through polylines: one continuous 12-sided tube per polyline (a ring of
// vertices at every point, normal to the averaged direction, frames parallel-transported), spheres
// at both ends and at bends sharper than 30 degrees. 24 triangles per segment, so a 25-point rope
// costs about 800. One colour per polyline, or one per point (interpolated along the tube).
class TubeLayer : public Layer {
 public:
  TubeLayer(std::string name, std::vector<Points> polylines, double radius, Colors polyline_colors);
  void setPolylines(std::vector<Points> polylines);
  void setPolylineColors(Colors colors);            // one per polyline
  void setPointColors(std::vector<Colors> colors);  // one per point of each polyline
  int sides = 12;
  std::vector<Batch> build() const override;

 private:
  std::vector<Points> polylines_;
  double radius_;
  Colors polyline_colors_;
  std::vector<Colors> point_colors_;
};

// Spheres of a metric radius at points, one colour for all or one per point.
class PointsLayer : public Layer {
 public:
  PointsLayer(std::string name, Points points, double radius, Colors colors);
  // Each point's sphere: `slices` around its axis, `stacks` from pole to pole. Points a few
  // pixels wide (a depth camera's cloud) look the same with far fewer.
  int slices = 12, stacks = 6;
  std::vector<Batch> build() const override;

 private:
  Points points_;
  double radius_;
  Colors colors_;
};

// Line segments (points[2k], points[2k+1]) of a width in pixels (screen-space quads) or, with
// tube_radius > 0, thin 8-sided cylinders of that metric radius. One colour or one per segment.
class LinesLayer : public Layer {
 public:
  LinesLayer(std::string name, Points segment_points, Colors colors, float width_px = 2.0f);
  double tube_radius = 0.0;
  std::vector<Batch> build() const override;

 private:
  Points points_;
  Colors colors_;
  float width_px_;
};

// Arrows from origins along scale * vectors: a cylinder shaft of shaft_radius and a cone head
// (radius 2.5 shaft_radius, length min(0.45 |v|, 7 shaft_radius)). Zero vectors draw nothing.
class ArrowsLayer : public Layer {
 public:
  ArrowsLayer(std::string name, Points origins, Points vectors, Colors colors, double scale = 1.0,
              double shaft_radius = 0.003);
  void setVectors(Points origins, Points vectors);
  int sides = 10;
  std::vector<Batch> build() const override;

 private:
  Points origins_, vectors_;
  Colors colors_;
  double scale_, shaft_radius_;
};

// The 12 edges of an axis-aligned box as screen-space lines.
class BoxWireframeLayer : public Layer {
 public:
  BoxWireframeLayer(std::string name, Eigen::Vector3d min, Eigen::Vector3d max,
                    Eigen::Vector3f color, float width_px = 2.0f);
  std::vector<Batch> build() const override;

 private:
  Eigen::Vector3d min_, max_;
  Eigen::Vector3f color_;
  float width_px_;
};

// A scalar field on an axis-aligned rectangle, coloured through a colormap, with its level-set
// (default: zero) contour drawn on top. The plane is normal to world axis `axis` (0 x, 1 y, 2 z) at
// coordinate `offset`; its in-plane axes are a = (axis+1)%3 and b = (axis+2)%3. values has rows x
// cols samples, row-major, rows along b and cols along a: sample (r, c) sits at
// a = a_min + c (a_max - a_min) / (cols - 1), b = b_min + r (b_max - b_min) / (rows - 1), so the
// corners of the rectangle are the corner samples. Drawn unlit.
class HeatmapPlaneLayer : public Layer {
 public:
  HeatmapPlaneLayer(std::string name, int axis, double offset, Eigen::Vector2d ab_min,
                    Eigen::Vector2d ab_max, int rows, int cols, std::vector<double> values,
                    Colormap colormap);
  double contour_level = 0.0;
  bool draw_contour = true;
  Eigen::Vector3f contour_color{0.05f, 0.05f, 0.05f};
  float contour_width_px = 2.0f;
  const Colormap& colormap() const { return colormap_; }
  // The contour as segments (pairs of world points), by marching squares with linear interpolation.
  Points contourSegments() const;
  std::vector<Batch> build() const override;

 private:
  Eigen::Vector3d pointAt(double a, double b) const;
  int axis_;
  double offset_;
  Eigen::Vector2d ab_min_, ab_max_;
  int rows_, cols_;
  std::vector<double> values_;
  Colormap colormap_;
};

// Geometry helpers shared by the layers (appended to a triangle batch).
void appendCylinder(Batch& batch, const Eigen::Vector3d& p0, const Eigen::Vector3d& p1,
                    double radius, const Eigen::Vector3f& c0, const Eigen::Vector3f& c1, int sides);
void appendSphere(Batch& batch, const Eigen::Vector3d& center, double radius,
                  const Eigen::Vector3f& color, int slices, int stacks);
void appendCone(Batch& batch, const Eigen::Vector3d& base, const Eigen::Vector3d& apex,
                double radius, const Eigen::Vector3f& color, int sides);

}  // namespace render
