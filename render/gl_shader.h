// Internal to render/: compiling and linking GLSL programs. Includes the GL headers; never include
// this outside render/.
#pragma once

#include <GL/gl.h>
#include <GL/glext.h>

#include <string>
#include <vector>

namespace render {

// Throws std::runtime_error with the driver's log when the source does not compile.
GLuint compileShader(GLenum type, const std::string& source);
// Links the shaders into a program and deletes them; throws with the driver's log on failure.
GLuint linkProgram(const std::vector<GLuint>& shaders);

}  // namespace render
