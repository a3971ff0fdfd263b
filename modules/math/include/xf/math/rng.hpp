#pragma once
// Deterministic random numbers for simulation: PCG32 (O'Neill 2014, "PCG: A Family of Simple Fast
// Space-Efficient Statistically Good Algorithms for Random Number Generation"), XSH-RR variant.
// The generator state is plain data so it can live in the world, be hashed and be snapshotted.
// Float mapping is ours (top 24 bits -> [0,1)), never std::uniform_real_distribution, whose output
// is implementation-defined.
#include <cmath>
#include <cstdint>
#include <tuple>

namespace xf {

struct Pcg32 {
  std::uint64_t state = 0x853c49e6748fea9bULL;
  std::uint64_t increment = 0xda3e39cb94b95bdbULL;  // must be odd

  static constexpr Pcg32 seeded(std::uint64_t seed, std::uint64_t stream = 0xda3e39cb94b95bdbULL) {
    Pcg32 rng{0, (stream << 1u) | 1u};
    rng.next_u32();
    rng.state += seed;
    rng.next_u32();
    return rng;
  }

  constexpr std::uint32_t next_u32() {
    const std::uint64_t old = state;
    state = old * 6364136223846793005ULL + increment;
    const auto xorshifted = static_cast<std::uint32_t>(((old >> 18u) ^ old) >> 27u);
    const auto rot = static_cast<std::uint32_t>(old >> 59u);
    return (xorshifted >> rot) | (xorshifted << ((~rot + 1u) & 31u));
  }

  // Uniform in [0, 1): the top 24 bits scaled by 2^-24, exactly representable in float.
  constexpr float uniform01() { return static_cast<float>(next_u32() >> 8u) * (1.0f / 16777216.0f); }

  constexpr float uniform(float lo, float hi) { return lo + (hi - lo) * uniform01(); }

  // Uniform integer in [0, bound) without modulo bias (Lemire's method with rejection).
  constexpr std::uint32_t below(std::uint32_t bound) {
    if (bound == 0) return 0;
    std::uint64_t m = std::uint64_t{next_u32()} * bound;
    auto low = static_cast<std::uint32_t>(m);
    if (low < bound) {
      const std::uint32_t threshold = (~bound + 1u) % bound;
      while (low < threshold) {
        m = std::uint64_t{next_u32()} * bound;
        low = static_cast<std::uint32_t>(m);
      }
    }
    return static_cast<std::uint32_t>(m >> 32u);
  }

  // Standard normal by Box–Muller on our own uniforms (one value per call; the pair's twin is
  // dropped so the generator state is the only state).
  float normal() {
    float u1 = uniform01();
    if (u1 < 1e-7f) u1 = 1e-7f;
    const float u2 = uniform01();
    return std::sqrt(-2.0f * std::log(u1)) * std::cos(6.28318530717958647692f * u2);
  }
};

// State listing for hashing and snapshots (see xf/ecs/reflect.hpp).
constexpr auto xf_fields(const Pcg32*) { return std::tuple{&Pcg32::state, &Pcg32::increment}; }

}  // namespace xf
