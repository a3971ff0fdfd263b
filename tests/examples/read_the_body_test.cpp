// The README's second worked example, compiled and run: a game system reads what ExtremeFace made
// of a character (the sweat on its forehead) and feeds it back into play (a sweating character is
// nervous, and the next scare lands harder).
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include <components/character.hpp>
#include <components/emotion.hpp>
#include <components/fluid_emitter.hpp>
#include <components/particle.hpp>
#include <xf/assets/loader.hpp>
#include <xf/plugin/extreme_face.hpp>

#include "nerves.hpp"

namespace game {

// systems/nerves_system.cpp in your game — the README's example, verbatim.
// Sweat on the skin: the beads at the forehead's pores and the drops already running.
float sweat_on_skin_ul(const xf::World& world, xf::Entity npc) {
  const xf::Entity emitter = world.get<xf::Character>(npc).sweat;
  float ul = 0.0f;
  if (const auto* sweat = world.try_get<xf::FluidEmitter>(emitter)) {
    for (float v : sweat->bead_volumes) ul += v * 1e9f;  // m³ → µL
    ul += sweat->swept;                                  // µL the running drops took up, not yet a whole particle
  }
  world.view<const xf::Particle>().each([&](const xf::Particle& p) {
    if (p.emitter == emitter) ul += p.mass * 1e6f;  // kg of water → µL (a µL weighs a mg)
  });
  return ul;
}

void nerves_system(xf::World& world) {
  world.view<Nerves>().each([&](xf::Entity npc, Nerves& n) {
    n.nervous = std::min(1.0f, sweat_on_skin_ul(world, npc) / n.sweat_for_full_ul);
  });
}

// Gameplay: a scare lands harder on a character who already looks nervous.
void scare(xf::World& world, xf::Entity npc, float strength) {
  const float nervous = world.get<Nerves>(npc).nervous;
  float& fear = world.get<xf::Emotion>(npc)[xf::EmotionKind::fear];
  fear = std::min(1.0f, fear + strength * (1.0f + nervous));
}

}  // namespace game

TEST(WorkedExample, AGameReadsTheSweatAndAScareLandsHarderOnANervousCharacter) {
  xf::World world;
  xf::Schedule schedule;
  xf::install_extreme_face(world, schedule, {.seed = 7});
  world.register_component<Nerves>("Nerves");
  schedule.add_system(xf::stage::gameplay, "nerves", &game::nerves_system);

  auto head = xf::load_face(std::string(XF_TEST_ASSETS_DIR) + "/ict-facekit/ICTFaceModel_57targets_sparse.glb");
  ASSERT_TRUE(head.face);
  const xf::FaceMeshId mesh = xf::add_face_mesh(world, head.face);
  const xf::Entity scared = xf::spawn_character(world, mesh), calm = xf::spawn_character(world, mesh);
  world.add<Nerves>(scared);
  world.add<Nerves>(calm);

  world.get<xf::Emotion>(scared)[xf::EmotionKind::fear] = 1.0f;  // terrified for ten seconds: it sweats
  for (int frame = 0; frame < 600; ++frame) xf::run_frame(world, schedule, 16'666'667);
  EXPECT_GT(world.get<Nerves>(scared).nervous, 0.3f)
      << "sweat on the skin: " << game::sweat_on_skin_ul(world, scared) << " µL";
  EXPECT_EQ(world.get<Nerves>(calm).nervous, 0.0f);

  // Both calm down, then the same scare: it lands harder on the one still beaded with sweat.
  world.get<xf::Emotion>(scared)[xf::EmotionKind::fear] = 0.0f;
  xf::run_frame(world, schedule, 16'666'667);
  game::scare(world, scared, 0.3f);
  game::scare(world, calm, 0.3f);
  EXPECT_GT(world.get<xf::Emotion>(scared)[xf::EmotionKind::fear], world.get<xf::Emotion>(calm)[xf::EmotionKind::fear]);
}
