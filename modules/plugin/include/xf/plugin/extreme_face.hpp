#pragma once
// The ExtremeFace plugin: one call installs everything into a world and its schedule.
//
//   xf::World world;
//   xf::Schedule schedule;
//   xf::install_extreme_face(world, schedule, {.seed = 42});
//   // ... your own components and systems, in any stage ...
//   xf::run_frame(world, schedule, frame_delta_ns);
#include <cstdint>

#include "xf/ecs/clock.hpp"
#include "xf/ecs/schedule.hpp"
#include "xf/ecs/world.hpp"

namespace xf {

struct ExtremeFaceConfig {
  std::uint64_t seed = 0x5eed;      // the simulation RNG's seed (kept in the world state)
  FixedClock clock{};               // tick length and frame clamp
};

void install_extreme_face(World& world, Schedule& schedule, const ExtremeFaceConfig& config = {});

}  // namespace xf
