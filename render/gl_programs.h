// Internal to render/: the shader programs a renderer owns and the uniform locations layers set.
// Includes the GL headers; never include this outside render/.
#pragma once

#include <GL/gl.h>
#include <GL/glext.h>

#include "render/layer.h"

namespace render {

struct GlProgram {
  GLuint id = 0;
  GLint mvp = -1, mv = -1, lit = -1, textured = -1, texture = -1, alpha = -1, object_id = -1;
  GLint ambient = -1, headlight = -1, key = -1, key_dir = -1, viewport = -1, width = -1;
  GLint ortho = -1;
};

struct GlPrograms {
  GlProgram triangles_color, triangles_ids, lines_color, lines_ids;
  const GlProgram& get(Primitive primitive, Pass pass) const {
    if (primitive == Primitive::kTriangles) {
      return pass == Pass::kColor ? triangles_color : triangles_ids;
    }
    return pass == Pass::kColor ? lines_color : lines_ids;
  }
};

}  // namespace render
