#include "systems/eyes/eyes_system.hpp"

#include <components/emotion.hpp>
#include <components/eyes.hpp>
#include <xf/ecs/clock.hpp>

namespace xf {

void eyes_system(World& world) {
  const float dt = clock(world).dt();
  world.view<Eyes, const Emotion>().each(
      [dt](Eyes& eyes, const Emotion& emotion) { step_eyes(eyes, eye_target(emotion), dt); });
}

void install_eyes(World& world, Schedule& schedule) {
  world.register_component<Eyes>("Eyes", Persistence::state);
  schedule.add_system(stage::blush, "eyes", eyes_system);
}

}  // namespace xf
