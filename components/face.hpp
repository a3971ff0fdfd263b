#pragma once
// Face: one character's face mesh instance. The immutable mesh (rest geometry, morph targets,
// topology, regions) is shared through the FaceLibrary resource and referenced by id, so eight NPCs
// with the same head hold one copy; the component itself holds only what changes per character.
#include <cstdint>
#include <glm/glm.hpp>
#include <memory>
#include <tuple>
#include <vector>

#include <xf/assets/face_mesh.hpp>

namespace xf {

using FaceMeshId = std::uint32_t;
inline constexpr FaceMeshId invalid_face_mesh = 0xffffffffu;

struct Face {
  FaceMeshId mesh = invalid_face_mesh;  // index into FaceLibrary (below)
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

// World resource holding every loaded face mesh; Face::mesh indexes it. Transient (assets are
// loaded again, not snapshotted): restore a snapshot into a world that has the same library.
struct FaceLibrary {
  std::vector<std::shared_ptr<const FaceMesh>> meshes;

  FaceMeshId add(std::shared_ptr<const FaceMesh> mesh) {
    meshes.push_back(std::move(mesh));
    return static_cast<FaceMeshId>(meshes.size() - 1);
  }
  [[nodiscard]] const FaceMesh& get(FaceMeshId id) const { return *meshes.at(id); }
};

// A Face component at rest for `mesh` (positions/normals copied from the rest pose, weights zero).
inline Face make_face(const FaceMesh& mesh, FaceMeshId id) {
  Face face;
  face.mesh = id;
  face.positions = mesh.rest_positions;
  face.previous_positions = mesh.rest_positions;
  face.normals = mesh.rest_normals;
  face.morph_weights.assign(mesh.morph_targets.size(), 0.0f);
  return face;
}

}  // namespace xf
