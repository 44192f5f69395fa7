// GlContext: the thing that makes pixels, a current OpenGL >= 3.3 core context with no window. The
// renderer only needs "make it current" and a description for provenance; everything else goes
// through framebuffer objects, so a context never owns a visible default framebuffer. Today's
// implementation is OsmesaContext (Mesa's off-screen library, llvmpipe); Mesa 25.1 removed OSMesa,
// and an EGL surfaceless context is the intended successor behind this same interface.
//
// Determinism: the option below lets a caller pin llvmpipe's thread count (it sets LP_NUM_THREADS
// before the context exists, which is the only time llvmpipe reads it).
#pragma once

#include <memory>
#include <string>

namespace render {

class GlContext {
 public:
  virtual ~GlContext() = default;
  // Makes this context current on the calling thread.
  virtual void makeCurrent() = 0;
  // "OpenGL 4.5 (Core Profile) Mesa 22.3.6, llvmpipe (LLVM 15, 256 bits)"
  virtual std::string description() const = 0;
  // Each context gets a distinct serial; GPU objects remember the serial they were created under so
  // that they are never deleted through a different (later) context.
  virtual unsigned serial() const = 0;
};

struct ContextOptions {
  int lp_num_threads = -1;  // >= 0: set LP_NUM_THREADS before creating the context; -1: leave it
};

// An OSMesa context with a 3.3 core profile (llvmpipe gives 4.5 core). Throws std::runtime_error if
// OSMesa cannot create one. The context is current after construction.
std::unique_ptr<GlContext> createOsmesaContext(const ContextOptions& options = {});

// The serial of the context made current last by this library (0: none alive).
unsigned currentContextSerial();

}  // namespace render
