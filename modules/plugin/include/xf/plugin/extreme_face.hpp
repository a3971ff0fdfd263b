#pragma once
// The ExtremeFace plugin: one call installs everything into a world and its schedule, in stage
// order — expression → emit → sph_step → surface_constraint → blush — after the game's own
// gameplay stage. Rendering needs a GL context and is installed separately (xf::install_render in
// systems/render), by games that draw.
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

#include <components/character.hpp>
#include <components/detail.hpp>
#include <components/face.hpp>
#include <components/fluid_emitter.hpp>
#include <components/skin_tone.hpp>
#include <systems/fluid/fluid.hpp>
#include <xf/ecs/clock.hpp>
#include <xf/ecs/schedule.hpp>
#include <xf/ecs/world.hpp>

namespace xf {

struct FaceMesh;

struct ExtremeFaceConfig {
  std::uint64_t seed = 0x5eed;  // the simulation RNG's seed (kept in the world state)
  FixedClock clock{};           // tick length and frame clamp
  FluidSettings fluid{};        // SPH and skin-contact parameters, particle cap
  // The world's worker threads in all, the caller's included (xf/ecs/workers.hpp): the expression
  // stage deforms faces on them and the fluid stages simulate them there (results identical for
  // any count).
  unsigned threads = 2;
};

void install_extreme_face(World& world, Schedule& schedule, const ExtremeFaceConfig& config = {});

// Adds a loaded face mesh to the world's FaceLibrary and returns its id.
FaceMeshId add_face_mesh(World& world, std::shared_ptr<const FaceMesh> mesh);

struct CharacterOptions {
  glm::mat4 face_to_world{1.0f};        // where the head stands
  Fitzpatrick skin = Fitzpatrick::III;  // base skin (melanin, blood) preset
  bool sweat = true;                    // a forehead sweat emitter
  SweatPattern sweat_pattern = SweatPattern::forehead;
  EmitMode sweat_mode = EmitMode::beads;  // beads that grow, merge and run; or surface; or dropping sweat
  bool tears = true;                      // tear emitters at both eyes
};

// Creates a character wearing `mesh`, at rest, with every component the installed stages need:
// Face, Emotion, AuPose, SkinTone, Eyes, Detail (near), Character, and its emitters as entities of their own (the
// fluid stages give the face its Wetness on the first tick).
Entity spawn_character(World& world, FaceMeshId mesh, const CharacterOptions& options = {});

}  // namespace xf
