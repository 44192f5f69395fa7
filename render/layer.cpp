#include "render/layer.h"

#include <atomic>

#include <Eigen/Geometry>
#include <algorithm>
#include <cstddef>

#include "render/gl_context.h"
#include "render/gl_programs.h"

namespace render {

struct Layer::Gpu {
  GLuint vao = 0, vbo = 0, ebo = 0, texture = 0;
  GLsizei count = 0;
  Primitive primitive = Primitive::kTriangles;
  bool lit = true, polygon_offset = false;
  float line_width_px = 1;
};

Eigen::Vector3f Lighting::shade(const Eigen::Vector3f& rgb, const Eigen::Vector3f& normal_C) const {
  const Eigen::Vector3f n = normal_C.normalized();
  const float i = std::min(1.0f, ambient + headlight * std::max(0.0f, -n.z()) +
                                     key * std::max(0.0f, n.dot(key_direction_C)));
  return rgb * i;
}

namespace {
// Generations are unique across layers, so a new layer at a dead one's address is never mistaken
// for it by the renderer's background cache.
std::atomic<unsigned> next_generation{1};
}  // namespace

Layer::Layer(std::string name) : name_(std::move(name)), generation_(next_generation++) {}

Layer::~Layer() {
  refresh();
}

void Layer::refresh() {
  // Buffers of a context that is gone died with it; never delete names through another context.
  if (serial_ != 0 && serial_ == currentContextSerial()) {
    for (auto& g : gpu_) {
      glDeleteVertexArrays(1, &g->vao);
      glDeleteBuffers(1, &g->vbo);
      glDeleteBuffers(1, &g->ebo);
      if (g->texture) glDeleteTextures(1, &g->texture);
    }
  }
  gpu_.clear();
  serial_ = 0;
  built_ = false;
  generation_ = next_generation++;
}

int Layer::triangleCount() const {
  int n = 0;
  for (const Batch& b : build()) n += b.triangleCount();
  return n;
}

void Layer::upload() {
  if (built_ && serial_ != currentContextSerial()) {
    gpu_.clear();  // stale names of another context: forget without deleting
    built_ = false;
  }
  if (!built_) {
    Eigen::AlignedBox3d box;
    line_width_px_ = 0;
    bool lines = false, triangles = false;
    for (const Batch& batch : build()) {
      if (batch.primitive == Primitive::kLines) {
        line_width_px_ = std::max(line_width_px_, batch.line_width_px);
      }
      if (!batch.indices.empty()) (batch.primitive == Primitive::kLines ? lines : triangles) = true;
      for (const Vertex& v : batch.vertices) {
        box.extend(Eigen::Vector3d(v.position[0], v.position[1], v.position[2]));
      }
      if (batch.indices.empty()) continue;
      auto g = std::make_unique<Gpu>();
      g->primitive = batch.primitive;
      g->lit = batch.lit;
      g->polygon_offset = batch.polygon_offset;
      g->line_width_px = batch.line_width_px;
      g->count = static_cast<GLsizei>(batch.indices.size());
      glGenVertexArrays(1, &g->vao);
      glBindVertexArray(g->vao);
      glGenBuffers(1, &g->vbo);
      glBindBuffer(GL_ARRAY_BUFFER, g->vbo);
      glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(batch.vertices.size() * sizeof(Vertex)),
                   batch.vertices.data(), GL_STATIC_DRAW);
      glGenBuffers(1, &g->ebo);
      glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, g->ebo);
      glBufferData(GL_ELEMENT_ARRAY_BUFFER,
                   static_cast<GLsizeiptr>(batch.indices.size() * sizeof(std::uint32_t)),
                   batch.indices.data(), GL_STATIC_DRAW);
      const auto attrib = [](GLuint index, GLint size, std::size_t offset) {
        glEnableVertexAttribArray(index);
        glVertexAttribPointer(index, size, GL_FLOAT, GL_FALSE, sizeof(Vertex),
                              reinterpret_cast<const void*>(offset));
      };
      attrib(0, 3, offsetof(Vertex, position));
      attrib(1, 3, offsetof(Vertex, normal));
      attrib(2, 4, offsetof(Vertex, color));
      attrib(3, 2, offsetof(Vertex, uv));
      glBindVertexArray(0);
      if (!batch.texture_rgba.empty()) {
        glGenTextures(1, &g->texture);
        glBindTexture(GL_TEXTURE_2D, g->texture);
        glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
        glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, batch.texture_width, batch.texture_height, 0,
                     GL_RGBA, GL_UNSIGNED_BYTE, batch.texture_rgba.data());
        glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
        glBindTexture(GL_TEXTURE_2D, 0);
      }
      gpu_.push_back(std::move(g));
    }
    centre_L_ =
        box.isEmpty() ? Eigen::Vector3d(Eigen::Vector3d::Zero()) : Eigen::Vector3d(box.center());
    box_L_ = box;
    lines_only_ = lines && !triangles;
    serial_ = currentContextSerial();
    built_ = true;
  }
}

void Layer::draw(const Camera& camera, const DrawTarget& target) {
  upload();
  const Eigen::Matrix4f mv = camera.viewMatrix() * X_WL.matrix().cast<float>();
  const Eigen::Matrix4f mvp = camera.projectionMatrix() * mv;
  for (const auto& g : gpu_) {
    const GlProgram& p = target.programs->get(g->primitive, target.pass);
    glUseProgram(p.id);
    glUniformMatrix4fv(p.mvp, 1, GL_FALSE, mvp.data());
    glUniformMatrix4fv(p.mv, 1, GL_FALSE, mv.data());
    if (target.pass == Pass::kColor) {
      glUniform1i(p.lit, g->lit ? 1 : 0);
      glUniform1i(p.textured, g->texture ? 1 : 0);
      glUniform1i(p.texture, 0);
      glUniform1f(p.alpha, alpha);
      glUniform1f(p.ambient, target.lighting.ambient);
      glUniform1f(p.headlight, target.lighting.headlight);
      glUniform1f(p.key, target.lighting.key);
      glUniform3fv(p.key_dir, 1, target.lighting.key_direction_C.data());
      glUniform1i(p.ortho, camera.orthographic() ? 1 : 0);
    } else {
      glUniform1ui(p.object_id, id);
    }
    if (g->primitive == Primitive::kLines) {
      glUniform2f(p.viewport, static_cast<float>(target.width), static_cast<float>(target.height));
      glUniform1f(p.width, g->line_width_px);
    }
    if (g->texture) {
      glActiveTexture(GL_TEXTURE0);
      glBindTexture(GL_TEXTURE_2D, g->texture);
    }
    if (g->polygon_offset) {
      glEnable(GL_POLYGON_OFFSET_FILL);
      glPolygonOffset(1.0f, 2.0f);
    }
    glBindVertexArray(g->vao);
    glDrawElements(g->primitive == Primitive::kTriangles ? GL_TRIANGLES : GL_LINES, g->count,
                   GL_UNSIGNED_INT, nullptr);
    glBindVertexArray(0);
    if (g->polygon_offset) glDisable(GL_POLYGON_OFFSET_FILL);
    if (g->texture) glBindTexture(GL_TEXTURE_2D, 0);
  }
  glUseProgram(0);
}

}  // namespace render
