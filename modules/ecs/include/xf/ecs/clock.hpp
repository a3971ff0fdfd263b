#pragma once
// Fixed-step clock (Gaffer on Games' "Fix Your Timestep!", as Bevy's FixedTime does it): the frame
// delta, clamped, goes into an integer-nanosecond accumulator; each whole tick in it runs one fixed
// tick. Integers, so the number of ticks for a sequence of frame deltas is exact and reproducible.
#include <cstdint>
#include <tuple>

namespace xf {

class Schedule;
class World;

struct FixedClock {
  std::int64_t tick_ns = 16'666'667;        // 1/60 s, rounded to the nanosecond
  std::int64_t max_frame_ns = 250'000'000;  // frame deltas are clamped here (spiral-of-death guard)
  std::int64_t accumulator_ns = 0;
  std::uint64_t tick = 0;  // fixed ticks run so far

  [[nodiscard]] float dt() const { return static_cast<float>(static_cast<double>(tick_ns) * 1e-9); }
  [[nodiscard]] double seconds() const { return static_cast<double>(tick) * static_cast<double>(tick_ns) * 1e-9; }
  // Fraction of a tick left in the accumulator, for interpolating the rendered state.
  [[nodiscard]] float alpha() const {
    return static_cast<float>(static_cast<double>(accumulator_ns) / static_cast<double>(tick_ns));
  }
  // Adds a (clamped, non-negative) frame delta; returns how many ticks are now due and consumes them.
  std::uint32_t advance(std::int64_t frame_ns);

  static FixedClock with_rate(std::uint32_t ticks_per_second);
};

constexpr auto xf_fields(const FixedClock*) {
  return std::tuple{&FixedClock::tick_ns, &FixedClock::max_frame_ns, &FixedClock::accumulator_ns, &FixedClock::tick};
}

// The world's clock resource (a state resource named "clock"); created by install_core().
FixedClock& clock(World& world);
const FixedClock& clock(const World& world);

// Installs the core state resources: the clock ("clock") and the simulation RNG ("rng", PCG32).
void install_core(World& world, std::uint64_t seed, FixedClock clock = {});

// Runs one fixed tick (and bumps the tick count).
void run_fixed_tick(World& world, const Schedule& schedule);

// Runs one frame: advances the clock by frame_ns, runs the due fixed ticks, then the render stage.
// Returns the number of ticks run.
std::uint32_t run_frame(World& world, const Schedule& schedule, std::int64_t frame_ns);

}  // namespace xf
