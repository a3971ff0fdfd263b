#include "xf/plugin/extreme_face.hpp"

#include <stdexcept>

#include <components/detail.hpp>
#include <components/emotion.hpp>
#include <components/eyes.hpp>
#include <components/face.hpp>
#include <systems/blush/blush_system.hpp>
#include <systems/expression/expression_system.hpp>
#include <systems/eyes/eyes_system.hpp>
#include <xf/assets/face_mesh.hpp>
#include <xf/ecs/workers.hpp>

namespace xf {

void install_extreme_face(World& world, Schedule& schedule, const ExtremeFaceConfig& config) {
  install_core(world, config.seed, config.clock);
  world.set_resource<FaceLibrary>("face_library", {}, Persistence::transient);
  // Shared components first, in a fixed order, so every world hashes its storages alike.
  world.register_component<Emotion>("Emotion");
  world.register_component<Face>("Face");
  world.register_component<Character>("Character");
  world.register_component<Detail>("Detail");
  // The worker threads every stage shares, then each stage's part, in stage order.
  install_workers(world, config.threads);
  install_expression(world, schedule);
  install_fluid(world, schedule, config.fluid, config.threads);
  install_blush(world, schedule);
  install_eyes(world, schedule);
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
  world.add<Eyes>(e);
  world.add<Detail>(e);  // near; the game sets it from its camera
  ensure_au_pose(world, e);
  world.add<SkinTone>(e, skin_tone_preset(options.skin));

  Character parts;
  if (options.sweat) {
    parts.sweat = world.create();
    FluidEmitter sweat = make_sweat_emitter(e, options.sweat_pattern);
    sweat.mode = options.sweat_mode;
    world.add<FluidEmitter>(parts.sweat, std::move(sweat));
  }
  if (options.tears) {
    parts.tears_left = world.create();
    world.add<FluidEmitter>(parts.tears_left, make_tear_emitter(e, FaceSide::left));
    parts.tears_right = world.create();
    world.add<FluidEmitter>(parts.tears_right, make_tear_emitter(e, FaceSide::right));
  }
  world.add<Character>(e, parts);
  return e;
}

}  // namespace xf
