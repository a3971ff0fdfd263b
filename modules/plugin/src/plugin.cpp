#include "xf/plugin/extreme_face.hpp"

#include <stdexcept>

#include <components/emotion.hpp>
#include <components/face.hpp>
#include <xf/assets/face_mesh.hpp>

namespace xf {

void install_extreme_face(World& world, Schedule& schedule, const ExtremeFaceConfig& config) {
  (void)schedule;
  install_core(world, config.seed, config.clock);
  world.set_resource<FaceLibrary>("face_library", {}, Persistence::transient);
  world.register_component<Emotion>("Emotion");
  world.register_component<Face>("Face");
}

FaceMeshId add_face_mesh(World& world, std::shared_ptr<const FaceMesh> mesh) {
  if (!mesh) throw std::invalid_argument("xf::add_face_mesh: no mesh (did loading fail? check LoadResult::error)");
  return world.resource<FaceLibrary>().add(std::move(mesh));
}

Entity spawn_character(World& world, FaceMeshId mesh_id, const CharacterOptions& options) {
  const FaceMesh& mesh = world.resource<FaceLibrary>().get(mesh_id);
  const Entity e = world.create();
  Face face = make_face(mesh, mesh_id);
  face.face_to_world = options.face_to_world;
  world.add<Face>(e, std::move(face));
  world.add<Emotion>(e);
  return e;
}

}  // namespace xf
