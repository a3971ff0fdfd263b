#pragma once
// A three-point light rig (key, fill, rim) of directional lights plus a sky/ground hemisphere for
// ambient light and glossy reflections. Directions point from the face towards the light, in face
// space; the renderer carries them into world space with the face's transform.
#include <array>

#include <glm/glm.hpp>

namespace xf::render {

struct DirectionalLight {
  glm::vec3 direction{0.0f, 0.0f, 1.0f};  // unit, towards the light
  glm::vec3 radiance{1.0f};               // linear RGB (colour × intensity)
};

struct LightRig {
  std::array<DirectionalLight, 3> lights{};  // key, fill, rim
  glm::vec3 sky{0.20f, 0.22f, 0.26f};        // hemisphere ambient from above
  glm::vec3 ground{0.08f, 0.07f, 0.06f};     // and from below
};

// Key: warm, above and to the character's left, in front; fill: cool, low on the right, weaker
// (about a third of the key, the classic 3:1 portrait ratio); rim: behind and above, picks out the
// silhouette and the wet highlights on the brow.
LightRig three_point_rig();

}  // namespace xf::render
