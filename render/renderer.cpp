#include "render/renderer.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>

#include <opencv2/imgproc.hpp>

#include "render/fxaa.h"
#include "render/gl_programs.h"
#include "render/gl_shader.h"

namespace render {
namespace {

// PFX names the vertex stage's outputs: "v_" when the fragment stage reads them directly, "g_" when
// the line geometry stage sits in between.
const char* kVertexTemplate = R"(#version 330 core
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec4 a_color;
layout(location = 3) in vec2 a_uv;
uniform mat4 u_mvp;
uniform mat4 u_mv;
out vec3 PFXpos_C;
out vec3 PFXnormal_C;
out vec4 PFXcolor;
out vec2 PFXuv;
void main() {
  PFXpos_C = (u_mv * vec4(a_position, 1.0)).xyz;
  PFXnormal_C = mat3(u_mv) * a_normal;
  PFXcolor = a_color;
  PFXuv = a_uv;
  gl_Position = u_mvp * vec4(a_position, 1.0);
}
)";

// Expands each line into a screen-space quad u_width pixels wide, clipped against a plane just in
// front of the eye so that segments crossing behind the camera stay finite.
const char* kLineGeometry = R"(#version 330 core
layout(lines) in;
layout(triangle_strip, max_vertices = 4) out;
in vec3 g_pos_C[];
in vec3 g_normal_C[];
in vec4 g_color[];
in vec2 g_uv[];
out vec3 v_pos_C;
out vec3 v_normal_C;
out vec4 v_color;
out vec2 v_uv;
uniform vec2 u_viewport;
uniform float u_width;
void main() {
  vec4 c0 = gl_in[0].gl_Position, c1 = gl_in[1].gl_Position;
  float s0 = 0.0, s1 = 1.0;
  const float kEps = 1e-5;
  if (c0.w < kEps && c1.w < kEps) return;
  if (c0.w < kEps) s0 = (kEps - c0.w) / (c1.w - c0.w);
  if (c1.w < kEps) s1 = (kEps - c0.w) / (c1.w - c0.w);
  vec4 a = mix(c0, c1, s0), b = mix(c0, c1, s1);
  vec2 sa = a.xy / a.w * u_viewport, sb = b.xy / b.w * u_viewport;
  vec2 d = sb - sa;
  if (dot(d, d) < 1e-12) d = vec2(1.0, 0.0);
  d = normalize(d);
  vec2 offset = vec2(-d.y, d.x) * u_width / u_viewport;  // half width in NDC = width / viewport
  float s[2] = float[2](s0, s1);
  vec4 c[2] = vec4[2](a, b);
  for (int i = 0; i < 2; ++i) {
    for (int side = -1; side <= 1; side += 2) {
      v_pos_C = mix(g_pos_C[0], g_pos_C[1], s[i]);
      v_normal_C = mix(g_normal_C[0], g_normal_C[1], s[i]);
      v_color = mix(g_color[0], g_color[1], s[i]);
      v_uv = mix(g_uv[0], g_uv[1], s[i]);
      gl_Position = vec4(c[i].xy + float(side) * offset * c[i].w, c[i].zw);
      EmitVertex();
    }
  }
  EndPrimitive();
}
)";

const char* kColorFragment = R"(#version 330 core
in vec3 v_pos_C;
in vec3 v_normal_C;
in vec4 v_color;
in vec2 v_uv;
uniform bool u_lit;
uniform bool u_textured;
uniform sampler2D u_texture;
uniform float u_alpha;
uniform float u_ambient;
uniform float u_headlight;
uniform float u_key;
uniform vec3 u_key_dir;
uniform bool u_ortho;
layout(location = 0) out vec4 o_color;
void main() {
  vec4 c = v_color;
  if (u_textured) c *= texture(u_texture, v_uv);
  vec3 rgb = c.rgb;
  if (u_lit) {
    vec3 n = normalize(v_normal_C);
    vec3 view = u_ortho ? vec3(0.0, 0.0, 1.0) : v_pos_C;  // the ray through this fragment
    if (dot(n, view) > 0.0) n = -n;  // two-sided: face the viewer
    float i = u_ambient + u_headlight * max(0.0, -n.z) + u_key * max(0.0, dot(n, u_key_dir));
    rgb *= min(i, 1.0);
  }
  o_color = vec4(rgb, c.a * u_alpha);
}
)";

const char* kIdsFragment = R"(#version 330 core
in vec3 v_pos_C;
in vec3 v_normal_C;
in vec4 v_color;
in vec2 v_uv;
uniform uint u_id;
layout(location = 0) out uint o_id;
layout(location = 1) out float o_depth;
void main() {
  o_id = u_id;
  o_depth = v_pos_C.z;
}
)";

std::string replaceAll(std::string s, const std::string& from, const std::string& to) {
  for (std::size_t i = s.find(from); i != std::string::npos; i = s.find(from, i + to.size())) {
    s.replace(i, from.size(), to);
  }
  return s;
}

GlProgram link(bool lines, bool ids) {
  std::vector<GLuint> shaders;
  shaders.push_back(
      compileShader(GL_VERTEX_SHADER, replaceAll(kVertexTemplate, "PFX", lines ? "g_" : "v_")));
  if (lines) shaders.push_back(compileShader(GL_GEOMETRY_SHADER, kLineGeometry));
  shaders.push_back(compileShader(GL_FRAGMENT_SHADER, ids ? kIdsFragment : kColorFragment));
  GlProgram p;
  p.id = linkProgram(shaders);
  const auto loc = [&](const char* name) { return glGetUniformLocation(p.id, name); };
  p.mvp = loc("u_mvp");
  p.mv = loc("u_mv");
  p.lit = loc("u_lit");
  p.textured = loc("u_textured");
  p.texture = loc("u_texture");
  p.alpha = loc("u_alpha");
  p.object_id = loc("u_id");
  p.ambient = loc("u_ambient");
  p.headlight = loc("u_headlight");
  p.key = loc("u_key");
  p.key_dir = loc("u_key_dir");
  p.ortho = loc("u_ortho");
  p.viewport = loc("u_viewport");
  p.width = loc("u_width");
  return p;
}

void checkFramebuffer(const char* what) {
  const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
  if (status != GL_FRAMEBUFFER_COMPLETE) {
    throw std::runtime_error(std::string(what) + " framebuffer incomplete (status " +
                             std::to_string(status) + ")");
  }
}

GLuint renderbuffer(GLsizei samples, GLenum format, int w, int h) {
  GLuint rb = 0;
  glGenRenderbuffers(1, &rb);
  glBindRenderbuffer(GL_RENDERBUFFER, rb);
  if (samples > 1) {
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, format, w, h);
  } else {
    glRenderbufferStorage(GL_RENDERBUFFER, format, w, h);
  }
  glBindRenderbuffer(GL_RENDERBUFFER, 0);
  return rb;
}

// The enabled layers by how they are drawn. Opaque layers front to back (by their box centres'
// camera depth; ties keep the given order): hidden fragments then fail the early depth test
// instead of being shaded and overwritten. Wireframes (Layer::linesOnly) after the surfaces.
// Translucent and on-top layers keep the caller's order.
struct SortedLayers {
  std::vector<Layer*> opaque, translucent, on_top;
};

}  // namespace

struct Renderer::Impl {
  unsigned serial = 0;
  GlPrograms programs;
  int max_samples = 1;
  int width = 0, height = 0, samples = 0;
  // Multisample colour pass, its single-sample resolve target, and the single-sample id pass.
  GLuint msaa_fbo = 0, msaa_color = 0, msaa_depth = 0;
  GLuint resolve_fbo = 0, resolve_color = 0;
  GLuint ids_fbo = 0, ids_id = 0, ids_z = 0, ids_depth = 0;
  // The cached background (Layer::cacheable): a multisample copy of the colour after the cacheable
  // opaque layers and the leading cacheable translucent ones were drawn, and of the depth before
  // the translucent ones (later opaque layers are tested against opaque depth only), and what it
  // was drawn from. The depth buffers carry a stencil: later opaque layers mark where they drew,
  // and the cached translucent layers are drawn again there only.
  GLuint bg_fbo = 0, bg_color = 0, bg_depth = 0;
  struct BackgroundKey {
    std::vector<double> numbers;  // camera, size, samples, clear colour, layer poses and alpha
    std::vector<const Layer*> layers;
    std::vector<unsigned> generations;
    bool operator==(const BackgroundKey&) const = default;
  };
  std::optional<BackgroundKey> bg_key;

  void drawBackground(const std::vector<Layer*>& cached, const std::vector<Layer*>& translucent,
                      const Camera& camera, const DrawTarget& target,
                      const Eigen::Vector3f& clear_colour, bool transparent);
  void copyBackground(bool to_background, GLbitfield buffers);
  cv::Mat colorPass(const SortedLayers& sorted, const Camera& camera, DrawTarget& target,
                    const RenderSettings& settings);
  void idsPass(const std::vector<Layer*>& opaque, const Camera& camera, DrawTarget& target,
               unsigned parts, Frame& frame);

  void releaseTargets() {
    const GLuint fbos[] = {msaa_fbo, resolve_fbo, ids_fbo, bg_fbo};
    const GLuint rbs[] = {msaa_color, msaa_depth, resolve_color, ids_id,
                          ids_z,      ids_depth,  bg_color,      bg_depth};
    glDeleteFramebuffers(4, fbos);
    glDeleteRenderbuffers(8, rbs);
    msaa_fbo = msaa_color = msaa_depth = resolve_fbo = resolve_color = 0;
    ids_fbo = ids_id = ids_z = ids_depth = 0;
    bg_fbo = bg_color = bg_depth = 0;
    bg_key.reset();
    width = height = 0;
  }

  void ensureTargets(int w, int h, int wanted_samples) {
    const int s = std::clamp(wanted_samples, 1, max_samples);
    if (w == width && h == height && s == samples) return;
    releaseTargets();
    width = w;
    height = h;
    samples = s;
    msaa_color = renderbuffer(s, GL_RGBA8, w, h);
    msaa_depth = renderbuffer(s, GL_DEPTH24_STENCIL8, w, h);
    glGenFramebuffers(1, &msaa_fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, msaa_fbo);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, msaa_color);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_STENCIL_ATTACHMENT, GL_RENDERBUFFER,
                              msaa_depth);
    checkFramebuffer("colour");

    bg_color = renderbuffer(s, GL_RGBA8, w, h);
    bg_depth = renderbuffer(s, GL_DEPTH24_STENCIL8, w, h);
    glGenFramebuffers(1, &bg_fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, bg_fbo);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, bg_color);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_STENCIL_ATTACHMENT, GL_RENDERBUFFER,
                              bg_depth);
    checkFramebuffer("background");

    resolve_color = renderbuffer(1, GL_RGBA8, w, h);
    glGenFramebuffers(1, &resolve_fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, resolve_fbo);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, resolve_color);
    checkFramebuffer("resolve");

    ids_id = renderbuffer(1, GL_R32UI, w, h);
    ids_z = renderbuffer(1, GL_R32F, w, h);
    ids_depth = renderbuffer(1, GL_DEPTH_COMPONENT24, w, h);
    glGenFramebuffers(1, &ids_fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, ids_fbo);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, ids_id);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT1, GL_RENDERBUFFER, ids_z);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, ids_depth);
    const GLenum buffers[] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1};
    glDrawBuffers(2, buffers);
    checkFramebuffer("id");
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
  }
};

Renderer::Renderer(GlContext& context, RenderSettings settings)
    : context_(context), settings_(std::move(settings)), impl_(std::make_unique<Impl>()) {
  context_.makeCurrent();
  impl_->serial = context_.serial();
  impl_->programs.triangles_color = link(false, false);
  impl_->programs.triangles_ids = link(false, true);
  impl_->programs.lines_color = link(true, false);
  impl_->programs.lines_ids = link(true, true);
  glGetIntegerv(GL_MAX_SAMPLES, &impl_->max_samples);
  impl_->max_samples = std::max(1, impl_->max_samples);
}

Renderer::~Renderer() {
  if (impl_->serial != currentContextSerial()) return;  // the context (and its objects) is gone
  impl_->releaseTargets();
  for (const GlProgram* p : {&impl_->programs.triangles_color, &impl_->programs.triangles_ids,
                             &impl_->programs.lines_color, &impl_->programs.lines_ids}) {
    glDeleteProgram(p->id);
  }
}

int Renderer::samples() const {
  return std::clamp(settings_.samples, 1, impl_->max_samples);
}

namespace {

// Reads the bound read framebuffer's attachment. The projection renders image row 0 into GL row 0
// (see Camera::projectionMatrix), so memory order is already top-down: no flip.
cv::Mat readPixels(int w, int h, GLenum format, GLenum type, int cv_type) {
  cv::Mat image(h, w, cv_type);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, w, h, format, type, image.data);
  glPixelStorei(GL_PACK_ALIGNMENT, 4);
  return image;
}

// `smooth`: FXAA (render/fxaa.h) before un-premultiplying, over `background`.
cv::Mat readColor(int w, int h, bool transparent, bool smooth = false,
                  const Eigen::Vector3f& background = Eigen::Vector3f::Ones()) {
  cv::Mat bgra = readPixels(w, h, GL_BGRA, GL_UNSIGNED_BYTE, CV_8UC4);
  if (smooth) smoothEdges(bgra, background);
  if (transparent) {
    // Drawn over (0, 0, 0, 0) the buffer holds premultiplied colour; PNG wants straight alpha.
    bgra.forEach<cv::Vec4b>([](cv::Vec4b& p, const int*) {
      if (p[3] == 0 || p[3] == 255) return;
      for (int c = 0; c < 3; ++c) {
        p[c] = static_cast<uchar>(std::min(255, (p[c] * 255 + p[3] / 2) / p[3]));
      }
    });
  }
  return bgra;
}

}  // namespace

Frame Renderer::clearOnly(const Camera& camera) {
  context_.makeCurrent();
  Impl& m = *impl_;
  m.ensureTargets(camera.width(), camera.height(), settings_.samples);
  glBindFramebuffer(GL_FRAMEBUFFER, m.msaa_fbo);
  glViewport(0, 0, m.width, m.height);
  const Eigen::Vector3f bg =
      settings_.transparent_background ? Eigen::Vector3f::Zero() : settings_.background;
  glClearColor(bg.x(), bg.y(), bg.z(), settings_.transparent_background ? 0.0f : 1.0f);
  glClearDepth(1.0);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, m.msaa_fbo);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, m.resolve_fbo);
  glBlitFramebuffer(0, 0, m.width, m.height, 0, 0, m.width, m.height, GL_COLOR_BUFFER_BIT,
                    GL_NEAREST);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, m.resolve_fbo);
  Frame frame;
  frame.color = readColor(m.width, m.height, settings_.transparent_background);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  return frame;
}

namespace {

SortedLayers sortLayers(const Camera& camera, const std::vector<Layer*>& layers) {
  SortedLayers sorted;
  for (Layer* layer : layers) {
    if (!layer || !layer->enabled) continue;
    layer->upload();
    (layer->on_top         ? sorted.on_top
     : layer->alpha < 1.0f ? sorted.translucent
                           : sorted.opaque)
        .push_back(layer);
  }
  std::vector<std::pair<double, Layer*>> by_depth;
  for (Layer* layer : sorted.opaque) {
    by_depth.emplace_back((camera.X_CW() * layer->centre_W()).z(), layer);
  }
  std::stable_sort(by_depth.begin(), by_depth.end(), [](const auto& a, const auto& b) {
    if (a.second->linesOnly() != b.second->linesOnly()) return b.second->linesOnly();
    return a.first < b.first;
  });
  for (std::size_t i = 0; i < sorted.opaque.size(); ++i) sorted.opaque[i] = by_depth[i].second;
  return sorted;
}

// A rectangle of pixels [x0, x1) x [y0, y1) in image (and GL window) coordinates; empty when
// x0 >= x1.
struct PixelBox {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  bool empty() const { return x0 >= x1 || y0 >= y1; }
  void extend(const PixelBox& b) {
    if (b.empty()) return;
    if (empty()) {
      *this = b;
      return;
    }
    x0 = std::min(x0, b.x0), y0 = std::min(y0, b.y0);
    x1 = std::max(x1, b.x1), y1 = std::max(y1, b.y1);
  }
  bool meets(const PixelBox& b) const {
    return !empty() && !b.empty() && x0 < b.x1 && b.x0 < x1 && y0 < b.y1 && b.y0 < y1;
  }
};

// Pixels a layer can draw into: its box's projected corners, widened by its widest line and two
// pixels (pixel centres are at integers, multisamples within a pixel); the whole image when a
// corner is not in front of the camera (the projection of a clipped box is not bounded by its
// corners).
PixelBox screenBounds(const Camera& camera, const Layer& layer) {
  const Eigen::AlignedBox3d& box = layer.box_L();
  if (box.isEmpty()) return {};
  const PixelBox whole{0, 0, camera.width(), camera.height()};
  Eigen::AlignedBox2d pixels;
  for (int corner = 0; corner < 8; ++corner) {
    const std::optional<Eigen::Vector2d> uv = camera.project(
        layer.X_WL * box.corner(static_cast<Eigen::AlignedBox3d::CornerType>(corner)));
    if (!uv) return whole;
    pixels.extend(*uv);
  }
  const double pad = 2.0 + layer.lineWidthPx();
  PixelBox b;
  b.x0 = static_cast<int>(std::clamp(std::floor(pixels.min().x() - pad), 0.0, double(whole.x1)));
  b.y0 = static_cast<int>(std::clamp(std::floor(pixels.min().y() - pad), 0.0, double(whole.y1)));
  b.x1 = static_cast<int>(std::clamp(std::ceil(pixels.max().x() + pad), 0.0, double(whole.x1)));
  b.y1 = static_cast<int>(std::clamp(std::ceil(pixels.max().y() + pad), 0.0, double(whole.y1)));
  return b;
}

// Depth pre-pass, then colour where the layer is front-most: one clean translucent surface.
void drawTranslucent(const std::vector<Layer*>& layers, const Camera& camera,
                     const DrawTarget& target) {
  for (Layer* layer : layers) {
    if (layer->depth_prepass) {
      glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
      layer->draw(camera, target);
      glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    }
    layer->draw(camera, target);
  }
}

// X-ray: the hidden parts of opaque layers (back faces culled), where their depth is behind what
// was drawn, at the layer's x-ray alpha.
void drawXray(const std::vector<Layer*>& opaque, const Camera& camera, const DrawTarget& target) {
  glDepthMask(GL_FALSE);
  glDepthFunc(GL_GREATER);
  glEnable(GL_CULL_FACE);
  glCullFace(GL_BACK);
  for (Layer* layer : opaque) {
    if (layer->xray_alpha <= 0) continue;
    const float alpha = layer->alpha;
    layer->alpha = layer->xray_alpha;
    layer->draw(camera, target);
    layer->alpha = alpha;
  }
  glDisable(GL_CULL_FACE);
  glDepthFunc(GL_LEQUAL);
  glDepthMask(GL_TRUE);
}

// On-top layers over everything: drawn after clearing the depth.
void drawOnTop(const std::vector<Layer*>& on_top, const Camera& camera, const DrawTarget& target) {
  if (on_top.empty()) return;
  glClear(GL_DEPTH_BUFFER_BIT);
  for (Layer* layer : on_top) layer->draw(camera, target);
}

}  // namespace

// The cacheable opaque layers and the leading cacheable translucent ones, from the cached
// background when it was drawn from the same camera, clear colour, layers, generations, poses and
// alphas (the depth test makes the result independent of the order opaque layers are drawn in, up
// to exact ties); else cleared and drawn, and cached. Leaves the opaque layers' depth and a zero
// stencil.
void Renderer::Impl::drawBackground(const std::vector<Layer*>& cached,
                                    const std::vector<Layer*>& translucent, const Camera& camera,
                                    const DrawTarget& target, const Eigen::Vector3f& clear_colour,
                                    bool transparent) {
  const GLbitfield all = GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT;
  if (cached.empty() && translucent.empty()) {
    glClear(all);
    return;
  }
  BackgroundKey key;
  const Eigen::Matrix4d X_CW = camera.X_CW().matrix();
  key.numbers.assign(camera.K().data(), camera.K().data() + 9);
  key.numbers.insert(key.numbers.end(), X_CW.data(), X_CW.data() + 16);
  key.numbers.insert(
      key.numbers.end(),
      {double(camera.orthographic()), camera.near(), camera.far(), double(width), double(height),
       double(samples), clear_colour.x(), clear_colour.y(), clear_colour.z(), double(transparent)});
  for (const std::vector<Layer*>* group : {&cached, &translucent}) {
    for (const Layer* layer : *group) {
      key.layers.push_back(layer);
      key.generations.push_back(layer->generation());
      const Eigen::Matrix4d X = layer->X_WL.matrix();
      key.numbers.insert(key.numbers.end(), X.data(), X.data() + 16);
      key.numbers.push_back(layer->alpha);
      key.numbers.push_back(layer->depth_prepass);
    }
    key.layers.push_back(nullptr);  // where the group ends
  }
  if (!bg_key || !(*bg_key == key)) {
    glClear(all);
    for (Layer* layer : cached) layer->draw(camera, target);
    copyBackground(/*to_background=*/true, GL_DEPTH_BUFFER_BIT);
    drawTranslucent(translucent, camera, target);
    copyBackground(/*to_background=*/true, GL_COLOR_BUFFER_BIT);
    bg_key = std::move(key);
  }
  copyBackground(/*to_background=*/false, GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
}

// A raw copy of the multisample colour or depth-stencil renderbuffer to or from the cached
// background (GL 4.3 glCopyImageSubData: a memcpy on llvmpipe, where a multisample depth blit
// costs more than redrawing the layers).
void Renderer::Impl::copyBackground(bool to_background, GLbitfield buffers) {
  const GLuint color[2] = {msaa_color, bg_color}, depth[2] = {msaa_depth, bg_depth};
  const int from = to_background ? 0 : 1, to = 1 - from;
  if (buffers & GL_COLOR_BUFFER_BIT) {
    glCopyImageSubData(color[from], GL_RENDERBUFFER, 0, 0, 0, 0, color[to], GL_RENDERBUFFER, 0, 0,
                       0, 0, width, height, 1);
  }
  if (buffers & GL_DEPTH_BUFFER_BIT) {
    glCopyImageSubData(depth[from], GL_RENDERBUFFER, 0, 0, 0, 0, depth[to], GL_RENDERBUFFER, 0, 0,
                       0, 0, width, height, 1);
  }
}

// The colour pass: multisampled, blended; background, the other opaque layers, the translucent
// ones, x-ray, on-top; then resolved and read back.
cv::Mat Renderer::Impl::colorPass(const SortedLayers& sorted, const Camera& camera,
                                  DrawTarget& target, const RenderSettings& settings) {
  glBindFramebuffer(GL_FRAMEBUFFER, msaa_fbo);
  if (samples > 1) glEnable(GL_MULTISAMPLE);
  const Eigen::Vector3f bg =
      settings.transparent_background ? Eigen::Vector3f::Zero() : settings.background;
  glClearColor(bg.x(), bg.y(), bg.z(), settings.transparent_background ? 0.0f : 1.0f);
  glClearDepth(1.0);
  glDepthMask(GL_TRUE);
  glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  glEnable(GL_BLEND);
  glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  target.pass = Pass::kColor;
  std::vector<Layer*> cached, rest;
  for (Layer* layer : sorted.opaque) (layer->cacheable ? cached : rest).push_back(layer);
  // The leading cacheable translucent layers are part of the cached background; the others are
  // drawn after them, as the caller ordered them.
  const auto first_uncached = std::find_if(sorted.translucent.begin(), sorted.translucent.end(),
                                           [](const Layer* layer) { return !layer->cacheable; });
  const std::vector<Layer*> cached_translucent(sorted.translucent.begin(), first_uncached),
      translucent(first_uncached, sorted.translucent.end());
  drawBackground(cached, cached_translucent, camera, target, bg, settings.transparent_background);
  if (cached_translucent.empty()) {
    for (Layer* layer : rest) layer->draw(camera, target);
  } else {
    // Where a later opaque layer drew (stencil 1) the cached translucent colour is stale: draw
    // those layers again there only. Elsewhere the cached colour is what drawing them gives.
    // Only layers whose screen bounds meet those of the later opaque ones can cover a marked
    // pixel, and only inside those bounds (a scissor).
    glEnable(GL_STENCIL_TEST);
    glStencilFunc(GL_ALWAYS, 1, 0xff);
    glStencilOp(GL_KEEP, GL_KEEP, GL_REPLACE);
    PixelBox marked;
    for (Layer* layer : rest) {
      layer->draw(camera, target);
      marked.extend(screenBounds(camera, *layer));
    }
    std::vector<Layer*> redrawn;
    for (Layer* layer : cached_translucent) {
      if (marked.meets(screenBounds(camera, *layer))) redrawn.push_back(layer);
    }
    if (!redrawn.empty()) {
      glStencilFunc(GL_EQUAL, 1, 0xff);
      glStencilOp(GL_KEEP, GL_KEEP, GL_KEEP);
      glEnable(GL_SCISSOR_TEST);
      glScissor(marked.x0, marked.y0, marked.x1 - marked.x0, marked.y1 - marked.y0);
      drawTranslucent(redrawn, camera, target);
      glDisable(GL_SCISSOR_TEST);
    }
    glDisable(GL_STENCIL_TEST);
    // Later passes test against the translucent layers' depth too (their pre-pass writes it),
    // which the cache does not hold: write it everywhere when a later pass could see it.
    const bool depth_read = !translucent.empty() ||
                            std::any_of(cached.begin(), cached.end(),
                                        [](const Layer* layer) { return layer->xray_alpha > 0; });
    if (depth_read) {
      glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
      for (Layer* layer : cached_translucent) layer->draw(camera, target);
      glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    }
  }
  drawTranslucent(translucent, camera, target);
  drawXray(sorted.opaque, camera, target);
  drawOnTop(sorted.on_top, camera, target);
  glDisable(GL_BLEND);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, msaa_fbo);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, resolve_fbo);
  glBlitFramebuffer(0, 0, width, height, 0, 0, width, height, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, resolve_fbo);
  return readColor(width, height, settings.transparent_background, samples == 1 && settings.fxaa,
                   settings.background);
}

// The id pass: single-sample, opaque layers only, writing layer ids and camera-frame depth.
void Renderer::Impl::idsPass(const std::vector<Layer*>& opaque, const Camera& camera,
                             DrawTarget& target, unsigned parts, Frame& frame) {
  glBindFramebuffer(GL_FRAMEBUFFER, ids_fbo);
  const GLuint zero_id[4] = {0, 0, 0, 0};
  const GLfloat zero_z[4] = {0, 0, 0, 0};
  const GLfloat one = 1.0f;
  glDepthMask(GL_TRUE);
  glClearBufferuiv(GL_COLOR, 0, zero_id);
  glClearBufferfv(GL_COLOR, 1, zero_z);
  glClearBufferfv(GL_DEPTH, 0, &one);
  target.pass = Pass::kIds;
  for (Layer* layer : opaque) layer->draw(camera, target);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, ids_fbo);
  if (parts & kMask) {
    glReadBuffer(GL_COLOR_ATTACHMENT0);
    cv::Mat ids = readPixels(width, height, GL_RED_INTEGER, GL_UNSIGNED_INT, CV_32SC1);
    ids.convertTo(frame.mask, CV_16U);
  }
  if (parts & kDepth) {
    glReadBuffer(GL_COLOR_ATTACHMENT1);
    frame.depth = readPixels(width, height, GL_RED, GL_FLOAT, CV_32FC1);
  }
  glReadBuffer(GL_COLOR_ATTACHMENT0);
}

Frame Renderer::render(const Camera& camera, const std::vector<Layer*>& layers, unsigned parts) {
  context_.makeCurrent();
  Impl& m = *impl_;
  m.ensureTargets(camera.width(), camera.height(), settings_.samples);
  DrawTarget target;
  target.width = m.width;
  target.height = m.height;
  target.lighting = settings_.lighting;
  target.programs = &m.programs;
  const SortedLayers sorted = sortLayers(camera, layers);

  glViewport(0, 0, m.width, m.height);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LEQUAL);
  glDisable(GL_CULL_FACE);
  Frame frame;
  if (parts & kColor) frame.color = m.colorPass(sorted, camera, target, settings_);
  if (parts & (kDepth | kMask)) m.idsPass(sorted.opaque, camera, target, parts, frame);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glDisable(GL_DEPTH_TEST);
  return frame;
}

}  // namespace render
