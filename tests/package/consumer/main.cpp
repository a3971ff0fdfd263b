// A game outside the ExtremeFace tree, built against the installed package.
#include <components/emotion.hpp>
#include <cstdio>
#include <xf/plugin/extreme_face.hpp>

int main() {
  xf::World world;
  xf::Schedule schedule;
  xf::install_extreme_face(world, schedule, {.seed = 7});
  const xf::Entity npc = world.create();
  world.add<xf::Emotion>(npc)[xf::EmotionKind::happiness] = 0.8f;
  for (int i = 0; i < 30; ++i) xf::run_frame(world, schedule, 16'666'667);
  std::printf("consumer: tick %llu, state hash %016llx\n", static_cast<unsigned long long>(xf::clock(world).tick),
              static_cast<unsigned long long>(world.hash_state()));
  return xf::clock(world).tick == 30 ? 0 : 1;
}
