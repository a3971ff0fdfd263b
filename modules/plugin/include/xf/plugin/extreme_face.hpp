#pragma once
// The ExtremeFace plugin: one call installs everything into a world and its schedule, in stage
// order (expression → emit → sph_step → surface_constraint → blush, and render when linked).
//
//   xf::World world;
//   xf::Schedule schedule;
//   xf::install_extreme_face(world, schedule, {.seed = 42});
//   auto head = xf::load_face("heads/ict.glb");                 // xf/assets/loader.hpp
//   xf::FaceMeshId mesh = xf::add_face_mesh(world, head.face);
//   xf::Entity npc = xf::spawn_character(world, mesh);           // Face, Emotion, AU pose, skin, emitters
//   world.get<xf::Emotion>(npc)[xf::EmotionKind::fear] = 0.9f;   // gameplay
//   xf::run_frame(world, schedule, frame_delta_ns);
#include <cstdint>
#include <memory>

#include <glm/glm.hpp>

#include <components/face.hpp>
#include <xf/ecs/clock.hpp>
#include <xf/ecs/schedule.hpp>
#include <xf/ecs/world.hpp>

namespace xf {

struct FaceMesh;

struct ExtremeFaceConfig {
  std::uint64_t seed = 0x5eed;  // the simulation RNG's seed (kept in the world state)
  FixedClock clock{};           // tick length and frame clamp
};

void install_extreme_face(World& world, Schedule& schedule, const ExtremeFaceConfig& config = {});

// Adds a loaded face mesh to the world's FaceLibrary and returns its id.
FaceMeshId add_face_mesh(World& world, std::shared_ptr<const FaceMesh> mesh);

struct CharacterOptions {
  glm::mat4 face_to_world{1.0f};  // where the head stands
};

// Creates a character wearing `mesh`, with every component the installed stages need, at rest.
Entity spawn_character(World& world, FaceMeshId mesh, const CharacterOptions& options = {});

}  // namespace xf
