#include <gtest/gtest.h>

#include "xf/ecs/clock.hpp"

TEST(FixedClock, AwkwardFrameDeltasAccumulateExactly) {
  xf::FixedClock c;  // 16'666'667 ns ticks
  std::uint64_t ticks = 0;
  // 1000 frames of 7 ms, 1000 of 23 ms, 1000 of 16.6 ms: 46.6 s of frames.
  for (int i = 0; i < 1000; ++i) ticks += c.advance(7'000'000);
  for (int i = 0; i < 1000; ++i) ticks += c.advance(23'000'000);
  for (int i = 0; i < 1000; ++i) ticks += c.advance(16'600'000);
  const std::int64_t total = 1000LL * (7'000'000 + 23'000'000 + 16'600'000);
  EXPECT_EQ(ticks, static_cast<std::uint64_t>(total / c.tick_ns));
  EXPECT_EQ(c.accumulator_ns, total % c.tick_ns) << "integer accumulator loses nothing";
}

TEST(FixedClock, FrameDeltaIsClampedAndNegativeIgnored) {
  xf::FixedClock c;
  EXPECT_EQ(c.advance(10'000'000'000LL), 14u) << "a 10 s hitch is clamped to 250 ms = 14 whole ticks";
  EXPECT_EQ(c.advance(-5'000'000), 0u);
  EXPECT_GE(c.accumulator_ns, 0);
}

TEST(FixedClock, ZeroOrMoreTicksPerFrameAndInterpolationFactor) {
  xf::FixedClock c = xf::FixedClock::with_rate(100);  // 10 ms
  EXPECT_EQ(c.tick_ns, 10'000'000);
  EXPECT_EQ(c.advance(4'000'000), 0u);
  EXPECT_FLOAT_EQ(c.alpha(), 0.4f);
  EXPECT_EQ(c.advance(4'000'000), 0u);
  EXPECT_EQ(c.advance(4'000'000), 1u);
  EXPECT_FLOAT_EQ(c.alpha(), 0.2f);
  EXPECT_EQ(c.advance(35'000'000), 3u);
  EXPECT_FLOAT_EQ(c.alpha(), 0.7f);
}

TEST(FixedClock, BadRatesAreRejected) {
  EXPECT_THROW(xf::FixedClock::with_rate(0), std::invalid_argument);
  xf::FixedClock c;
  c.tick_ns = 0;
  EXPECT_THROW(c.advance(1), std::invalid_argument);
}
