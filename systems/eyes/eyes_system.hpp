#pragma once
// The eyes system (stage "blush", after the skin: both are the body's autonomic response): moves
// each Face entity's Eyes towards what its Emotion asks (eye_dynamics.hpp).
//   xf::install_eyes(world, schedule);   // registers Eyes (state) and adds "eyes" to stage "blush"
#include <xf/ecs/schedule.hpp>
#include <xf/ecs/world.hpp>

#include <xf/eyes/eye_dynamics.hpp>

namespace xf {

void eyes_system(World& world);
void install_eyes(World& world, Schedule& schedule);

}  // namespace xf
