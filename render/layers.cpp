#include "render/layers.h"

#include <cmath>
#include <stdexcept>

namespace render {
namespace {

Vertex makeVertex(const Eigen::Vector3d& p, const Eigen::Vector3d& n, const Eigen::Vector3f& c,
                  float u = 0, float v = 0) {
  return Vertex{{static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())},
                {static_cast<float>(n.x()), static_cast<float>(n.y()), static_cast<float>(n.z())},
                {c.x(), c.y(), c.z(), 1.0f},
                {u, v}};
}

std::uint32_t base(const Batch& b) {
  return static_cast<std::uint32_t>(b.vertices.size());
}

// Two unit vectors orthogonal to unit d and to each other.
void perpendiculars(const Eigen::Vector3d& d, Eigen::Vector3d* e1, Eigen::Vector3d* e2) {
  const Eigen::Vector3d ref =
      std::abs(d.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  *e1 = d.cross(ref).normalized();
  *e2 = d.cross(*e1);
}

void checkColors(const std::string& layer, std::size_t colors, std::size_t items,
                 const char* what) {
  if (colors != 1 && colors != items) {
    throw std::invalid_argument(layer + ": " + std::to_string(colors) + " colours for " +
                                std::to_string(items) + " " + what + ", expected 1 or " +
                                std::to_string(items));
  }
}

const Eigen::Vector3f& pick(const Colors& colors, std::size_t i) {
  return colors.size() == 1 ? colors[0] : colors[i];
}

}  // namespace

void appendCylinder(Batch& batch, const Eigen::Vector3d& p0, const Eigen::Vector3d& p1,
                    double radius, const Eigen::Vector3f& c0, const Eigen::Vector3f& c1,
                    int sides) {
  const Eigen::Vector3d axis = p1 - p0;
  const double length = axis.norm();
  if (length < 1e-12) return;
  Eigen::Vector3d e1, e2;
  perpendiculars(axis / length, &e1, &e2);
  const std::uint32_t b0 = base(batch);
  for (int i = 0; i < sides; ++i) {
    const double t = 2 * M_PI * i / sides;
    const Eigen::Vector3d n = std::cos(t) * e1 + std::sin(t) * e2;
    batch.vertices.push_back(makeVertex(p0 + radius * n, n, c0));
    batch.vertices.push_back(makeVertex(p1 + radius * n, n, c1));
  }
  for (int i = 0; i < sides; ++i) {
    const std::uint32_t a = b0 + 2 * i, b = b0 + 2 * ((i + 1) % sides);
    batch.indices.insert(batch.indices.end(), {a, a + 1, b + 1, a, b + 1, b});
  }
}

void appendSphere(Batch& batch, const Eigen::Vector3d& center, double radius,
                  const Eigen::Vector3f& color, int slices, int stacks) {
  const std::uint32_t b0 = base(batch);
  for (int j = 0; j <= stacks; ++j) {
    const double phi = M_PI * j / stacks;
    for (int i = 0; i < slices; ++i) {
      const double theta = 2 * M_PI * i / slices;
      const Eigen::Vector3d n(std::sin(phi) * std::cos(theta), std::sin(phi) * std::sin(theta),
                              std::cos(phi));
      batch.vertices.push_back(makeVertex(center + radius * n, n, color));
    }
  }
  for (int j = 0; j < stacks; ++j) {
    for (int i = 0; i < slices; ++i) {
      const std::uint32_t a = b0 + j * slices + i, b = b0 + j * slices + (i + 1) % slices;
      const std::uint32_t c = a + slices, d = b + slices;
      if (j > 0) batch.indices.insert(batch.indices.end(), {a, c, b});
      if (j < stacks - 1) batch.indices.insert(batch.indices.end(), {b, c, d});
    }
  }
}

void appendCone(Batch& batch, const Eigen::Vector3d& base_center, const Eigen::Vector3d& apex,
                double radius, const Eigen::Vector3f& color, int sides) {
  const Eigen::Vector3d axis = apex - base_center;
  const double h = axis.norm();
  if (h < 1e-12) return;
  const Eigen::Vector3d d = axis / h;
  Eigen::Vector3d e1, e2;
  perpendiculars(d, &e1, &e2);
  const std::uint32_t b0 = base(batch);
  for (int i = 0; i < sides; ++i) {
    const double t = 2 * M_PI * i / sides;
    const Eigen::Vector3d r = std::cos(t) * e1 + std::sin(t) * e2;
    const Eigen::Vector3d n = (h * r + radius * d).normalized();  // slanted side normal
    batch.vertices.push_back(makeVertex(base_center + radius * r, n, color));
    batch.vertices.push_back(makeVertex(apex, n, color));
    batch.vertices.push_back(makeVertex(base_center + radius * r, -d, color));
  }
  const std::uint32_t centre = base(batch);
  batch.vertices.push_back(makeVertex(base_center, -d, color));
  for (int i = 0; i < sides; ++i) {
    const std::uint32_t a = b0 + 3 * i, b = b0 + 3 * ((i + 1) % sides);
    batch.indices.insert(batch.indices.end(), {a, a + 1, b});
    batch.indices.insert(batch.indices.end(), {centre, b + 2, a + 2});
  }
}

// ---- MeshLayer
MeshLayer::MeshLayer(std::string name, Points vertices, std::vector<Eigen::Vector3i> triangles,
                     Eigen::Vector3f color)
    : Layer(std::move(name)),
      vertices_(std::move(vertices)),
      triangles_(std::move(triangles)),
      color_(color) {
  for (const Eigen::Vector3i& t : triangles_) {
    for (int k = 0; k < 3; ++k) {
      if (t[k] < 0 || t[k] >= static_cast<int>(vertices_.size())) {
        throw std::invalid_argument(this->name() + ": triangle index " + std::to_string(t[k]) +
                                    " out of range for " + std::to_string(vertices_.size()) +
                                    " vertices");
      }
    }
  }
}

void MeshLayer::setVertices(Points vertices) {
  if (vertices.size() != vertices_.size()) {
    throw std::invalid_argument(name() + ": setVertices changes the vertex count");
  }
  vertices_ = std::move(vertices);
  refresh();
}

void MeshLayer::setVertexColors(Colors colors) {
  if (!colors.empty() && colors.size() != vertices_.size()) {
    throw std::invalid_argument(name() + ": " + std::to_string(colors.size()) +
                                " vertex colours for " + std::to_string(vertices_.size()) +
                                " vertices");
  }
  vertex_colors_ = std::move(colors);
  refresh();
}

std::vector<Batch> MeshLayer::build() const {
  Batch batch;
  batch.lit = lit;
  const auto colorOf = [&](int v) { return vertex_colors_.empty() ? color_ : vertex_colors_[v]; };
  if (smooth) {
    std::vector<Eigen::Vector3d> normals(vertices_.size(), Eigen::Vector3d::Zero());
    for (const Eigen::Vector3i& t : triangles_) {
      // Area-weighted: the unnormalized cross product.
      const Eigen::Vector3d n =
          (vertices_[t[1]] - vertices_[t[0]]).cross(vertices_[t[2]] - vertices_[t[0]]);
      for (int k = 0; k < 3; ++k) normals[t[k]] += n;
    }
    for (std::size_t i = 0; i < vertices_.size(); ++i) {
      const double len = normals[i].norm();
      batch.vertices.push_back(makeVertex(
          vertices_[i], len > 0 ? Eigen::Vector3d(normals[i] / len) : Eigen::Vector3d::UnitZ(),
          colorOf(static_cast<int>(i))));
    }
    for (const Eigen::Vector3i& t : triangles_) {
      for (int k = 0; k < 3; ++k) batch.indices.push_back(static_cast<std::uint32_t>(t[k]));
    }
  } else {
    for (const Eigen::Vector3i& t : triangles_) {
      Eigen::Vector3d n =
          (vertices_[t[1]] - vertices_[t[0]]).cross(vertices_[t[2]] - vertices_[t[0]]);
      const double len = n.norm();
      if (len <= 0) continue;  // degenerate: nothing to draw
      n /= len;
      for (int k = 0; k < 3; ++k) {
        batch.indices.push_back(base(batch));
        batch.vertices.push_back(makeVertex(vertices_[t[k]], n, colorOf(t[k])));
      }
    }
  }
  return {std::move(batch)};
}

// ---- TubeLayer
TubeLayer::TubeLayer(std::string name, std::vector<Points> polylines, double radius,
                     Colors polyline_colors)
    : Layer(std::move(name)), polylines_(std::move(polylines)), radius_(radius) {
  if (!(radius > 0)) throw std::invalid_argument(this->name() + ": tube radius must be positive");
  setPolylineColors(std::move(polyline_colors));
}

void TubeLayer::setPolylines(std::vector<Points> polylines) {
  polylines_ = std::move(polylines);
  if (polyline_colors_.size() != 1 && polyline_colors_.size() != polylines_.size()) {
    throw std::invalid_argument(name() + ": polyline count changed but colours did not");
  }
  point_colors_.clear();
  refresh();
}

void TubeLayer::setPolylineColors(Colors colors) {
  checkColors(name(), colors.size(), polylines_.size(), "polylines");
  polyline_colors_ = std::move(colors);
  point_colors_.clear();
  refresh();
}

void TubeLayer::setPointColors(std::vector<Colors> colors) {
  if (colors.size() != polylines_.size()) {
    throw std::invalid_argument(name() + ": point colours for " + std::to_string(colors.size()) +
                                " polylines, expected " + std::to_string(polylines_.size()));
  }
  for (std::size_t i = 0; i < colors.size(); ++i) {
    if (colors[i].size() != polylines_[i].size()) {
      throw std::invalid_argument(name() + ": polyline " + std::to_string(i) + " has " +
                                  std::to_string(polylines_[i].size()) + " points but " +
                                  std::to_string(colors[i].size()) + " colours");
    }
  }
  point_colors_ = std::move(colors);
  refresh();
}

std::vector<Batch> TubeLayer::build() const {
  Batch batch;
  for (std::size_t k = 0; k < polylines_.size(); ++k) {
    // Drop repeated points: they have no direction.
    Points line;
    std::vector<std::size_t> source;  // index into the original polyline (for point colours)
    for (std::size_t i = 0; i < polylines_[k].size(); ++i) {
      if (line.empty() || (polylines_[k][i] - line.back()).norm() > 1e-9) {
        line.push_back(polylines_[k][i]);
        source.push_back(i);
      }
    }
    const auto colorAt = [&](std::size_t i) {
      return point_colors_.empty() ? pick(polyline_colors_, k) : point_colors_[k][source[i]];
    };
    if (line.empty()) continue;
    appendSphere(batch, line.front(), radius_, colorAt(0), sides, sides / 2);
    if (line.size() == 1) continue;
    appendSphere(batch, line.back(), radius_, colorAt(line.size() - 1), sides, sides / 2);
    // One continuous tube: a ring of `sides` vertices at every point, in the plane normal to the
    // averaged direction there, its frame carried along by parallel transport (no twisting).
    const std::size_t n = line.size();
    Eigen::Vector3d e1, e2;
    std::uint32_t prev_ring = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const Eigen::Vector3d in =
          i > 0 ? Eigen::Vector3d((line[i] - line[i - 1]).normalized()) : Eigen::Vector3d::Zero();
      const Eigen::Vector3d out = i + 1 < n ? (line[i + 1] - line[i]).normalized() : in;
      Eigen::Vector3d tangent = i > 0 ? Eigen::Vector3d(in + out) : out;
      if (tangent.norm() < 1e-6) tangent = out;  // a full reversal
      tangent.normalize();
      if (i == 0) {
        perpendiculars(tangent, &e1, &e2);
      } else {
        e1 -= e1.dot(tangent) * tangent;
        if (e1.norm() < 1e-6) {
          perpendiculars(tangent, &e1, &e2);
        } else {
          e1.normalize();
          e2 = tangent.cross(e1);
        }
      }
      // A sharp bend would pinch the tube at the joint ring: cover it with a sphere.
      if (i > 0 && i + 1 < n && in.dot(out) < std::cos(M_PI / 6)) {
        appendSphere(batch, line[i], radius_, colorAt(i), sides, sides / 2);
      }
      const std::uint32_t ring = base(batch);
      for (int j = 0; j < sides; ++j) {
        const double t = 2 * M_PI * j / sides;
        const Eigen::Vector3d radial = std::cos(t) * e1 + std::sin(t) * e2;
        batch.vertices.push_back(makeVertex(line[i] + radius_ * radial, radial, colorAt(i)));
      }
      if (i > 0) {
        for (int j = 0; j < sides; ++j) {
          const std::uint32_t a = prev_ring + j, b = prev_ring + (j + 1) % sides;
          const std::uint32_t c = ring + j, d = ring + (j + 1) % sides;
          batch.indices.insert(batch.indices.end(), {a, c, d, a, d, b});
        }
      }
      prev_ring = ring;
    }
  }
  return {std::move(batch)};
}

// ---- PointsLayer
PointsLayer::PointsLayer(std::string name, Points points, double radius, Colors colors)
    : Layer(std::move(name)),
      points_(std::move(points)),
      radius_(radius),
      colors_(std::move(colors)) {
  checkColors(this->name(), colors_.size(), points_.size(), "points");
}

std::vector<Batch> PointsLayer::build() const {
  Batch batch;
  for (std::size_t i = 0; i < points_.size(); ++i) {
    appendSphere(batch, points_[i], radius_, pick(colors_, i), slices, stacks);
  }
  return {std::move(batch)};
}

// ---- LinesLayer
LinesLayer::LinesLayer(std::string name, Points segment_points, Colors colors, float width_px)
    : Layer(std::move(name)),
      points_(std::move(segment_points)),
      colors_(std::move(colors)),
      width_px_(width_px) {
  if (points_.size() % 2 != 0) {
    throw std::invalid_argument(this->name() + ": odd number of segment end points");
  }
  checkColors(this->name(), colors_.size(), points_.size() / 2, "segments");
}

std::vector<Batch> LinesLayer::build() const {
  Batch batch;
  if (tube_radius > 0) {
    for (std::size_t s = 0; s < points_.size() / 2; ++s) {
      const Eigen::Vector3f& c = pick(colors_, s);
      appendCylinder(batch, points_[2 * s], points_[2 * s + 1], tube_radius, c, c, 8);
    }
    return {std::move(batch)};
  }
  batch.primitive = Primitive::kLines;
  batch.lit = false;
  batch.line_width_px = width_px_;
  for (std::size_t s = 0; s < points_.size() / 2; ++s) {
    for (int k = 0; k < 2; ++k) {
      batch.indices.push_back(base(batch));
      batch.vertices.push_back(
          makeVertex(points_[2 * s + k], Eigen::Vector3d::Zero(), pick(colors_, s)));
    }
  }
  return {std::move(batch)};
}

// ---- ArrowsLayer
ArrowsLayer::ArrowsLayer(std::string name, Points origins, Points vectors, Colors colors,
                         double scale, double shaft_radius)
    : Layer(std::move(name)),
      colors_(std::move(colors)),
      scale_(scale),
      shaft_radius_(shaft_radius) {
  setVectors(std::move(origins), std::move(vectors));
}

void ArrowsLayer::setVectors(Points origins, Points vectors) {
  if (origins.size() != vectors.size()) {
    throw std::invalid_argument(name() + ": " + std::to_string(origins.size()) + " origins but " +
                                std::to_string(vectors.size()) + " vectors");
  }
  checkColors(name(), colors_.size(), origins.size(), "arrows");
  origins_ = std::move(origins);
  vectors_ = std::move(vectors);
  refresh();
}

std::vector<Batch> ArrowsLayer::build() const {
  Batch batch;
  for (std::size_t i = 0; i < origins_.size(); ++i) {
    const Eigen::Vector3d v = scale_ * vectors_[i];
    const double length = v.norm();
    if (!(length > 1e-9) || !std::isfinite(length)) continue;
    const Eigen::Vector3d d = v / length;
    const double head = std::min(0.45 * length, 7.0 * shaft_radius_);
    const Eigen::Vector3d neck = origins_[i] + (length - head) * d;
    const Eigen::Vector3f& c = pick(colors_, i);
    appendCylinder(batch, origins_[i], neck, shaft_radius_, c, c, sides);
    appendCone(batch, neck, origins_[i] + v, 2.5 * shaft_radius_, c, sides);
  }
  return {std::move(batch)};
}

// ---- BoxWireframeLayer
BoxWireframeLayer::BoxWireframeLayer(std::string name, Eigen::Vector3d min, Eigen::Vector3d max,
                                     Eigen::Vector3f color, float width_px)
    : Layer(std::move(name)), min_(min), max_(max), color_(color), width_px_(width_px) {}

std::vector<Batch> BoxWireframeLayer::build() const {
  Batch batch;
  batch.primitive = Primitive::kLines;
  batch.lit = false;
  batch.line_width_px = width_px_;
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d p((i & 1) ? max_.x() : min_.x(), (i & 2) ? max_.y() : min_.y(),
                            (i & 4) ? max_.z() : min_.z());
    batch.vertices.push_back(makeVertex(p, Eigen::Vector3d::Zero(), color_));
  }
  // Corners i and i ^ bit differ along one axis: the 12 edges.
  for (std::uint32_t i = 0; i < 8; ++i) {
    for (std::uint32_t bit : {1u, 2u, 4u}) {
      if (!(i & bit)) batch.indices.insert(batch.indices.end(), {i, i | bit});
    }
  }
  return {std::move(batch)};
}

// ---- HeatmapPlaneLayer
HeatmapPlaneLayer::HeatmapPlaneLayer(std::string name, int axis, double offset,
                                     Eigen::Vector2d ab_min, Eigen::Vector2d ab_max, int rows,
                                     int cols, std::vector<double> values, Colormap colormap)
    : Layer(std::move(name)),
      axis_(axis),
      offset_(offset),
      ab_min_(ab_min),
      ab_max_(ab_max),
      rows_(rows),
      cols_(cols),
      values_(std::move(values)),
      colormap_(colormap) {
  depth_prepass = false;  // a plane never covers itself
  if (axis < 0 || axis > 2) throw std::invalid_argument(this->name() + ": axis must be 0, 1 or 2");
  if (rows < 2 || cols < 2)
    throw std::invalid_argument(this->name() + ": needs at least 2x2 samples");
  if (values_.size() != static_cast<std::size_t>(rows) * cols) {
    throw std::invalid_argument(this->name() + ": " + std::to_string(values_.size()) +
                                " values, expected rows x cols = " + std::to_string(rows * cols));
  }
}

Eigen::Vector3d HeatmapPlaneLayer::pointAt(double a, double b) const {
  Eigen::Vector3d p;
  p[axis_] = offset_;
  p[(axis_ + 1) % 3] = a;
  p[(axis_ + 2) % 3] = b;
  return p;
}

Points HeatmapPlaneLayer::contourSegments() const {
  Points out;
  const double da = (ab_max_.x() - ab_min_.x()) / (cols_ - 1);
  const double db = (ab_max_.y() - ab_min_.y()) / (rows_ - 1);
  const auto value = [&](int r, int c) { return values_[r * cols_ + c] - contour_level; };
  const auto node = [&](int r, int c) {
    return Eigen::Vector2d(ab_min_.x() + c * da, ab_min_.y() + r * db);
  };
  for (int r = 0; r + 1 < rows_; ++r) {
    for (int c = 0; c + 1 < cols_; ++c) {
      // Corners counter-clockwise: (r,c) (r,c+1) (r+1,c+1) (r+1,c); edge k joins corner k, k+1.
      const int rr[4] = {r, r, r + 1, r + 1}, cc[4] = {c, c + 1, c + 1, c};
      double v[4];
      for (int k = 0; k < 4; ++k) v[k] = value(rr[k], cc[k]);
      if (!(std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]) &&
            std::isfinite(v[3]))) {
        continue;
      }
      Eigen::Vector2d cross[4];
      bool has[4] = {false, false, false, false};
      int count = 0;
      for (int k = 0; k < 4; ++k) {
        const int k1 = (k + 1) % 4;
        if ((v[k] >= 0) != (v[k1] >= 0)) {
          const double t = v[k] / (v[k] - v[k1]);
          cross[k] = node(rr[k], cc[k]) + t * (node(rr[k1], cc[k1]) - node(rr[k], cc[k]));
          has[k] = true;
          ++count;
        }
      }
      const auto emit = [&](int e0, int e1) {
        out.push_back(pointAt(cross[e0].x(), cross[e0].y()));
        out.push_back(pointAt(cross[e1].x(), cross[e1].y()));
      };
      if (count == 2) {
        int e[2], n = 0;
        for (int k = 0; k < 4; ++k) {
          if (has[k]) e[n++] = k;
        }
        emit(e[0], e[1]);
      } else if (count == 4) {
        // Saddle: the cell centre's sign decides which corners are joined.
        const double centre = 0.25 * (v[0] + v[1] + v[2] + v[3]);
        if ((centre >= 0) == (v[0] >= 0)) {
          emit(0, 1);  // cut off corner 1
          emit(2, 3);  // cut off corner 3
        } else {
          emit(3, 0);  // cut off corner 0
          emit(1, 2);  // cut off corner 2
        }
      }
    }
  }
  return out;
}

std::vector<Batch> HeatmapPlaneLayer::build() const {
  Batch plane;
  plane.lit = false;
  plane.polygon_offset = draw_contour;
  plane.texture_width = cols_;
  plane.texture_height = rows_;
  plane.texture_rgba.resize(static_cast<std::size_t>(rows_) * cols_ * 4);
  for (int i = 0; i < rows_ * cols_; ++i) {
    const Eigen::Vector3f c = colormap_(values_[i]);
    for (int k = 0; k < 3; ++k) {
      plane.texture_rgba[4 * i + k] =
          static_cast<std::uint8_t>(std::lround(std::clamp(c[k], 0.0f, 1.0f) * 255));
    }
    plane.texture_rgba[4 * i + 3] = 255;
  }
  // Texel centres sit on the samples, so the quad's corners get exactly the corner samples.
  const float u0 = 0.5f / cols_, u1 = 1 - u0, v0 = 0.5f / rows_, v1 = 1 - v0;
  Eigen::Vector3d n = Eigen::Vector3d::Zero();
  n[axis_] = 1;
  const Eigen::Vector3f white(1, 1, 1);
  plane.vertices = {makeVertex(pointAt(ab_min_.x(), ab_min_.y()), n, white, u0, v0),
                    makeVertex(pointAt(ab_max_.x(), ab_min_.y()), n, white, u1, v0),
                    makeVertex(pointAt(ab_max_.x(), ab_max_.y()), n, white, u1, v1),
                    makeVertex(pointAt(ab_min_.x(), ab_max_.y()), n, white, u0, v1)};
  plane.indices = {0, 1, 2, 0, 2, 3};
  std::vector<Batch> out;
  out.push_back(std::move(plane));
  if (draw_contour) {
    const Points segments = contourSegments();
    if (!segments.empty()) {
      Batch lines;
      lines.primitive = Primitive::kLines;
      lines.lit = false;
      lines.line_width_px = contour_width_px;
      for (const Eigen::Vector3d& p : segments) {
        lines.indices.push_back(base(lines));
        lines.vertices.push_back(makeVertex(p, Eigen::Vector3d::Zero(), contour_color));
      }
      out.push_back(std::move(lines));
    }
  }
  return out;
}

}  // namespace render
