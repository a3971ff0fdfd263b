#include "xf/ecs/clock.hpp"

#include <algorithm>
#include <stdexcept>

#include "xf/ecs/schedule.hpp"
#include "xf/ecs/world.hpp"
#include "xf/math/rng.hpp"

namespace xf {

std::uint32_t FixedClock::advance(std::int64_t frame_ns) {
  if (tick_ns <= 0) throw std::invalid_argument("xf::FixedClock: tick length must be positive");
  accumulator_ns += std::clamp<std::int64_t>(frame_ns, 0, max_frame_ns);
  const std::int64_t due = accumulator_ns / tick_ns;
  accumulator_ns -= due * tick_ns;
  return static_cast<std::uint32_t>(due);
}

FixedClock FixedClock::with_rate(std::uint32_t ticks_per_second) {
  if (ticks_per_second == 0) throw std::invalid_argument("xf::FixedClock: ticks per second must be positive");
  FixedClock c;
  c.tick_ns = (1'000'000'000LL + ticks_per_second / 2) / ticks_per_second;
  return c;
}

FixedClock& clock(World& world) { return world.resource<FixedClock>(); }
const FixedClock& clock(const World& world) { return world.resource<FixedClock>(); }

void install_core(World& world, std::uint64_t seed, FixedClock c) {
  world.set_resource<FixedClock>("clock", c, Persistence::state);
  world.set_resource<Pcg32>("rng", Pcg32::seeded(seed), Persistence::state);
}

void run_fixed_tick(World& world, const Schedule& schedule) {
  schedule.run_tick(world);
  ++clock(world).tick;
}

std::uint32_t run_frame(World& world, const Schedule& schedule, std::int64_t frame_ns) {
  const std::uint32_t ticks = clock(world).advance(frame_ns);
  for (std::uint32_t i = 0; i < ticks; ++i) run_fixed_tick(world, schedule);
  schedule.run_render(world);
  return ticks;
}

}  // namespace xf
