#include "gl_util.hpp"

#include <array>
#include <cstdio>
#include <vector>

#include <glm/gtc/type_ptr.hpp>

#include "xf/render/error.hpp"

namespace xf::render::gl {
namespace {

std::string shader_log(GLuint shader) {
  GLint length = 0;
  glGetShaderiv(shader, GL_INFO_LOG_LENGTH, &length);
  std::vector<char> log(static_cast<std::size_t>(length > 1 ? length : 1), '\0');
  glGetShaderInfoLog(shader, static_cast<GLsizei>(log.size()), nullptr, log.data());
  return log.data();
}

GLuint compile(std::string_view name, GLenum type, const char* source) {
  const GLuint shader = glCreateShader(type);
  glShaderSource(shader, 1, &source, nullptr);
  glCompileShader(shader);
  GLint ok = GL_FALSE;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (ok != GL_TRUE) {
    const std::string log = shader_log(shader);
    glDeleteShader(shader);
    throw RenderError("shader", std::string(name) + (type == GL_VERTEX_SHADER ? " vertex" : " fragment") +
                                    " shader does not compile: " + log);
  }
  return shader;
}

}  // namespace

GLuint make_program(std::string_view name, const char* vertex_source, const char* fragment_source) {
  const GLuint vs = compile(name, GL_VERTEX_SHADER, vertex_source);
  GLuint fs = 0;
  try {
    fs = compile(name, GL_FRAGMENT_SHADER, fragment_source);
  } catch (...) {
    glDeleteShader(vs);
    throw;
  }
  const GLuint program = glCreateProgram();
  glAttachShader(program, vs);
  glAttachShader(program, fs);
  glLinkProgram(program);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint ok = GL_FALSE;
  glGetProgramiv(program, GL_LINK_STATUS, &ok);
  if (ok != GL_TRUE) {
    GLint length = 0;
    glGetProgramiv(program, GL_INFO_LOG_LENGTH, &length);
    std::vector<char> log(static_cast<std::size_t>(length > 1 ? length : 1), '\0');
    glGetProgramInfoLog(program, static_cast<GLsizei>(log.size()), nullptr, log.data());
    glDeleteProgram(program);
    throw RenderError("shader", std::string(name) + " program does not link: " + log.data());
  }
  return program;
}

void check(std::string_view where) {
  const GLenum error = glGetError();
  if (error == GL_NO_ERROR) return;
  while (glGetError() != GL_NO_ERROR) {
  }
  throw RenderError(
      "gl_error", "OpenGL error 0x" + [&] {
        char buf[16];
        std::snprintf(buf, sizeof buf, "%04x", static_cast<unsigned>(error));
        return std::string(buf);
      }() + " in " + std::string(where));
}

void check_framebuffer(std::string_view where) {
  const GLenum status = glCheckFramebufferStatus(GL_DRAW_FRAMEBUFFER);
  if (status != GL_FRAMEBUFFER_COMPLETE)
    throw RenderError("framebuffer",
                      "framebuffer incomplete (status " + std::to_string(status) + ") in " + std::string(where));
}

GLint uniform(GLuint program, const char* name) { return glGetUniformLocation(program, name); }

void set_lights(GLuint program, const LightRig& rig) {
  std::array<glm::vec3, 3> dirs{}, radiance{};
  for (std::size_t i = 0; i < 3; ++i) {
    const float len = glm::length(rig.lights[i].direction);
    dirs[i] = len > 0.0f ? rig.lights[i].direction / len : glm::vec3(0, 0, 1);
    radiance[i] = rig.lights[i].radiance;
  }
  glUniform3fv(uniform(program, "u_light_dir"), 3, glm::value_ptr(dirs[0]));
  glUniform3fv(uniform(program, "u_light_radiance"), 3, glm::value_ptr(radiance[0]));
  glUniform3fv(uniform(program, "u_sky"), 1, glm::value_ptr(rig.sky));
  glUniform3fv(uniform(program, "u_ground"), 1, glm::value_ptr(rig.ground));
}

}  // namespace xf::render::gl
