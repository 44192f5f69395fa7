#include "render/gl_context.h"

#include <GL/gl.h>
#include <GL/glext.h>
#include <GL/osmesa.h>

#include <cstdlib>
#include <stdexcept>
#include <vector>

namespace render {
namespace {

unsigned g_next_serial = 1;
unsigned g_current_serial = 0;

std::string glString(GLenum name) {
  const GLubyte* s = glGetString(name);
  return s ? reinterpret_cast<const char*>(s) : "(null)";
}

class OsmesaContext final : public GlContext {
 public:
  explicit OsmesaContext(const ContextOptions& options) {
    if (options.lp_num_threads >= 0) {
      setenv("LP_NUM_THREADS", std::to_string(options.lp_num_threads).c_str(), 1);
    }
    const int attribs[] = {OSMESA_FORMAT,
                           OSMESA_RGBA,
                           OSMESA_DEPTH_BITS,
                           24,
                           OSMESA_STENCIL_BITS,
                           0,
                           OSMESA_ACCUM_BITS,
                           0,
                           OSMESA_PROFILE,
                           OSMESA_CORE_PROFILE,
                           OSMESA_CONTEXT_MAJOR_VERSION,
                           3,
                           OSMESA_CONTEXT_MINOR_VERSION,
                           3,
                           0};
    context_ = OSMesaCreateContextAttribs(attribs, nullptr);
    if (!context_) throw std::runtime_error("OSMesaCreateContextAttribs failed (3.3 core profile)");
    // The default framebuffer is never drawn to (all rendering goes through FBOs); keep it tiny.
    buffer_.assign(kSide * kSide * 4, 0);
    serial_ = g_next_serial++;
    makeCurrent();
    if (!glGetString(GL_VERSION)) {
      OSMesaDestroyContext(context_);
      throw std::runtime_error(
          "OSMesa context has no GL_VERSION (is libGL linked before libOSMesa?)");
    }
    description_ = "OpenGL " + glString(GL_VERSION) + ", " + glString(GL_RENDERER);
  }
  ~OsmesaContext() override {
    if (g_current_serial == serial_) g_current_serial = 0;
    OSMesaMakeCurrent(nullptr, nullptr, GL_UNSIGNED_BYTE, 0, 0);
    OSMesaDestroyContext(context_);
  }
  OsmesaContext(const OsmesaContext&) = delete;
  OsmesaContext& operator=(const OsmesaContext&) = delete;

  void makeCurrent() override {
    if (!OSMesaMakeCurrent(context_, buffer_.data(), GL_UNSIGNED_BYTE, kSide, kSide)) {
      throw std::runtime_error("OSMesaMakeCurrent failed");
    }
    g_current_serial = serial_;
  }
  std::string description() const override { return description_; }
  unsigned serial() const override { return serial_; }

 private:
  static constexpr int kSide = 16;
  OSMesaContext context_ = nullptr;
  std::vector<unsigned char> buffer_;
  unsigned serial_ = 0;
  std::string description_;
};

}  // namespace

std::unique_ptr<GlContext> createOsmesaContext(const ContextOptions& options) {
  return std::make_unique<OsmesaContext>(options);
}

unsigned currentContextSerial() {
  return g_current_serial;
}

}  // namespace render
