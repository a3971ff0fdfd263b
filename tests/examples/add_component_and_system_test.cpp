// The README's worked example, compiled and run: a game adds a component (Stamina) and a system
// (fear tires the character) between ExtremeFace's stages.
#include <gtest/gtest.h>

#include <components/emotion.hpp>
#include <xf/plugin/extreme_face.hpp>

#include "stamina.hpp"

namespace game {

// systems/stamina_system.cpp in your game — the README's worked example, verbatim.
void stamina_system(xf::World& world) {
  const float dt = xf::clock(world).dt();
  world.view<Stamina, const xf::Emotion>().each([dt](Stamina& s, const xf::Emotion& e) {
    s.current -= s.drain_per_s * e[xf::EmotionKind::fear] * dt;
    if (s.current < 0.0f) s.current = 0.0f;
  });
}

}  // namespace game

TEST(WorkedExample, CustomComponentAndSystemRunBetweenOurStages) {
  xf::World world;
  xf::Schedule schedule;
  xf::install_extreme_face(world, schedule, {.seed = 42});

  // The README's three lines: register, add to a stage, attach.
  world.register_component<game::Stamina>("Stamina");
  schedule.add_system(xf::stage::gameplay, "stamina", &game::stamina_system);
  const xf::Entity npc = world.create();
  world.add<game::Stamina>(npc);
  world.add<xf::Emotion>(npc).intensity[static_cast<std::size_t>(xf::EmotionKind::fear)] = 1.0f;

  const auto before = world.hash_state();
  for (int frame = 0; frame < 60; ++frame) xf::run_frame(world, schedule, 16'666'667);  // one second
  EXPECT_NEAR(world.get<game::Stamina>(npc).current, 1.0f - 0.05f, 1e-3f);
  EXPECT_NE(world.hash_state(), before) << "the new component's fields are in the state hash";

  // Snapshot/restore carries it too.
  const auto bytes = world.snapshot();
  world.get<game::Stamina>(npc).current = 0.0f;
  world.restore(bytes);
  EXPECT_NEAR(world.get<game::Stamina>(npc).current, 0.95f, 1e-3f);
}
