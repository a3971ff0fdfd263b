#pragma once
// Face: one character's face mesh instance. The immutable mesh (rest geometry, morph targets,
// topology, regions) is shared through the FaceLibrary resource and referenced by id, so eight NPCs
// with the same head hold one copy; the component itself holds only what changes per character.
#include <cstdint>
#include <glm/glm.hpp>
#include <tuple>
#include <vector>

namespace xf {

using FaceMeshId = std::uint32_t;
inline constexpr FaceMeshId invalid_face_mesh = 0xffffffffu;

struct Face {
  FaceMeshId mesh = invalid_face_mesh;  // index into FaceLibrary (xf/assets/face_mesh.hpp)
  glm::mat4 face_to_world{1.0f};        // where the head stands in the world (face space: metres, +Y up, facing +Z)
  std::vector<float> morph_weights;     // current weight per morph target of the mesh
  std::vector<glm::vec3> positions;     // current deformed positions, face space, metres
  std::vector<glm::vec3> normals;       // current normals (unit), face space
  std::vector<glm::vec3> previous_positions;  // positions at the start of this tick (the skin carries drops from here)
  std::uint64_t revision = 0;                 // bumped whenever positions change
};

constexpr auto xf_fields(const Face*) {
  return std::tuple{&Face::mesh,    &Face::face_to_world,      &Face::morph_weights, &Face::positions,
                    &Face::normals, &Face::previous_positions, &Face::revision};
}

}  // namespace xf
