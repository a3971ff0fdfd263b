#include <gtest/gtest.h>

#include <cmath>

#include "xf/math/hash.hpp"
#include "xf/math/rng.hpp"

TEST(Pcg32, MatchesTheReferenceSequence) {
  // pcg32-global demo reference: seed 42, stream 54 -> first outputs (O'Neill's pcg-c-basic).
  xf::Pcg32 rng = xf::Pcg32::seeded(42u, 54u);
  const std::uint32_t expected[] = {0xa15c02b7u, 0x7b47f409u, 0xba1d3330u, 0x83d2f293u, 0xbfa4784bu, 0xcbed606eu};
  for (std::uint32_t e : expected) EXPECT_EQ(rng.next_u32(), e);
}

TEST(Pcg32, UniformFloatsStayInRangeAndCoverIt) {
  xf::Pcg32 rng = xf::Pcg32::seeded(1);
  float lo = 1, hi = 0;
  double sum = 0;
  for (int i = 0; i < 100000; ++i) {
    const float u = rng.uniform01();
    ASSERT_GE(u, 0.0f);
    ASSERT_LT(u, 1.0f);
    lo = std::min(lo, u);
    hi = std::max(hi, u);
    sum += u;
  }
  EXPECT_LT(lo, 0.001f);
  EXPECT_GT(hi, 0.999f);
  EXPECT_NEAR(sum / 100000.0, 0.5, 0.01);
}

TEST(Pcg32, BelowIsUnbiasedAndBounded) {
  xf::Pcg32 rng = xf::Pcg32::seeded(9);
  std::array<int, 6> counts{};
  for (int i = 0; i < 60000; ++i) {
    const auto v = rng.below(6);
    ASSERT_LT(v, 6u);
    ++counts[v];
  }
  for (int c : counts) EXPECT_NEAR(c, 10000, 500);
}

TEST(Pcg32, NormalHasUnitVarianceAndIsFinite) {
  xf::Pcg32 rng = xf::Pcg32::seeded(5);
  double sum = 0, sq = 0;
  for (int i = 0; i < 50000; ++i) {
    const float n = rng.normal();
    ASSERT_TRUE(std::isfinite(n));
    sum += n;
    sq += double(n) * n;
  }
  EXPECT_NEAR(sum / 50000, 0.0, 0.03);
  EXPECT_NEAR(sq / 50000, 1.0, 0.05);
}

TEST(Hasher64, IsStableAndSensitiveToEveryByte) {
  const char data[] = "extreme face";
  const std::uint64_t h = xf::hash64(data, sizeof data - 1);
  EXPECT_EQ(h, xf::hash64(data, sizeof data - 1));
  for (std::size_t i = 0; i < sizeof data - 1; ++i) {
    char copy[sizeof data];
    std::memcpy(copy, data, sizeof data);
    copy[i] = static_cast<char>(copy[i] ^ 1);
    EXPECT_NE(xf::hash64(copy, sizeof data - 1), h) << "byte " << i;
  }
  EXPECT_NE(xf::hash64(data, 4), xf::hash64(data, 5)) << "length matters";
}
