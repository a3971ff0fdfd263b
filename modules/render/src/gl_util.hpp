#pragma once
// Small RAII and error helpers over raw OpenGL objects (internal to xf::render).
#include <epoxy/gl.h>

#include <string>
#include <string_view>

#include "xf/render/lights.hpp"

namespace xf::render::gl {

// Compiles and links a program from vertex + fragment sources; throws RenderError{"shader", log}.
GLuint make_program(std::string_view name, const char* vertex_source, const char* fragment_source);

// Throws RenderError{"gl_error", ...} if glGetError reports anything, naming `where`.
void check(std::string_view where);

// Throws RenderError{"framebuffer", ...} unless the bound draw framebuffer is complete.
void check_framebuffer(std::string_view where);

GLint uniform(GLuint program, const char* name);

// Sets a program's u_light_dir[3] (unit), u_light_radiance[3], u_sky and u_ground from the rig.
void set_lights(GLuint program, const LightRig& rig);

}  // namespace xf::render::gl
