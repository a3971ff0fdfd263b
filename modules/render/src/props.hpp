#pragma once
// The props pass (internal): unit meshes for the three shapes and one small shader, drawn into the
// renderer's MSAA target before the faces. See xf/render/props.hpp.
#include <epoxy/gl.h>

#include <array>
#include <span>

#include <glm/glm.hpp>

#include "xf/render/lights.hpp"
#include "xf/render/props.hpp"

namespace xf::render {

class PropPass {
 public:
  PropPass();
  ~PropPass();
  PropPass(const PropPass&) = delete;
  PropPass& operator=(const PropPass&) = delete;

  // Draws every prop with depth test and write; leaves the program unbound. `ids`: writes the
  // material id (PixelMaterial::other) instead of colour.
  void draw(std::span<const Prop> props, const PropLamp& lamp, const LightRig& rig, const glm::mat4& view_proj,
            const glm::vec3& eye, bool ids) const;

 private:
  struct Mesh {
    GLuint vao = 0, vbo = 0, ebo = 0;
    GLsizei index_count = 0;
  };
  GLuint program_ = 0;
  std::array<Mesh, 3> meshes_{};
};

}  // namespace xf::render
