// Onset -> apex -> offset envelopes, tick-rate independence, the autonomic blink.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include <xf/ecs/clock.hpp>
#include <xf/facs/envelope.hpp>
#include <xf/facs/expression.hpp>

namespace xf::facs {
namespace {

constexpr std::int64_t kSecond = 1'000'000'000;

std::int64_t tick_ns_at(std::uint32_t rate) { return FixedClock::with_rate(rate).tick_ns; }

TEST(FacsEnvelope, EaseIsSmoothAndMonotonic) {
  EXPECT_EQ(ease(0.0f), 0.0f);
  EXPECT_EQ(ease(1.0f), 1.0f);
  EXPECT_FLOAT_EQ(ease(0.5f), 0.5f);
  EXPECT_EQ(ease(-1.0f), 0.0f);
  EXPECT_EQ(ease(2.0f), 1.0f);
  float last = 0.0f;
  for (int i = 1; i <= 100; ++i) {
    const float v = ease(static_cast<float>(i) / 100.0f);
    EXPECT_GE(v, last);
    last = v;
  }
  // Zero slope at both ends: the first 1% of the time moves well under 1% of the way.
  EXPECT_LT(ease(0.01f), 0.001f);
  EXPECT_GT(ease(0.99f), 0.999f);
}

TEST(FacsEnvelope, ReachesApexAtTheOnsetTimeAndHolds) {
  AuChannel c;
  retarget(c, 0.8f, 0, 0.3f, 0.6f);
  EXPECT_EQ(evaluate(c, 0), 0.0f);
  EXPECT_LT(evaluate(c, kSecond * 29 / 100), 0.8f);
  EXPECT_EQ(evaluate(c, kSecond * 3 / 10), 0.8f) << "apex exactly at the onset duration";
  EXPECT_EQ(evaluate(c, 10 * kSecond), 0.8f) << "apex holds";
  // Offset uses the offset duration.
  retarget(c, 0.0f, 2 * kSecond, 0.3f, 0.6f);
  EXPECT_FLOAT_EQ(evaluate(c, 2 * kSecond), 0.8f);
  EXPECT_FLOAT_EQ(evaluate(c, 2 * kSecond + kSecond * 3 / 10), 0.4f) << "halfway through the offset";
  EXPECT_EQ(evaluate(c, 2 * kSecond + kSecond * 6 / 10), 0.0f);
}

TEST(FacsEnvelope, RetargetMidSegmentIsContinuous) {
  AuChannel c;
  retarget(c, 1.0f, 0, 0.4f, 0.8f);
  const std::int64_t mid = kSecond / 10;
  const float before = evaluate(c, mid);
  ASSERT_GT(before, 0.1f);
  retarget(c, 0.1f, mid, 0.4f, 0.8f);
  EXPECT_EQ(evaluate(c, mid), before);
  EXPECT_EQ(c.duration_s, 0.8f) << "falling from 'before' to 0.1 is an offset";
  retarget(c, 0.1f, mid + 1, 0.4f, 0.8f);
  EXPECT_EQ(c.start_ns, mid) << "an unchanged target keeps its segment";
}

TEST(FacsEnvelope, BlinkPulseClosesHoldsAndReopens) {
  const BlinkShape b{};
  EXPECT_EQ(blink_value(b, -0.01), 0.0f);
  EXPECT_EQ(blink_value(b, 0.0), 0.0f);
  EXPECT_EQ(blink_value(b, b.close_s + 0.5 * b.hold_s), 1.0f);
  EXPECT_GT(blink_value(b, b.close_s + b.hold_s + 0.5 * b.open_s), 0.0f);
  EXPECT_EQ(blink_value(b, b.total_s() + 0.001), 0.0f);
}

// --- step_pose at several tick rates --------------------------------------------------------------

struct Sample {
  double t;
  float value;
};

// Runs an emotion from rest for `seconds` at `ticks_per_second` and records one AU slot at the end
// of every tick. The emotion changes to `later` at 0.5 s.
std::vector<Sample> run(std::int64_t tick_ns, double seconds, std::size_t slot, bool blinking) {
  const FacsLibrary lib;
  AuPose pose;
  pose.blink_enabled = blinking;
  Emotion e;
  e[EmotionKind::happiness] = 1.0f;
  Pcg32 rng = Pcg32::seeded(7);
  std::vector<Sample> out;
  const auto ticks = static_cast<std::int64_t>(std::llround(seconds * 1e9 / static_cast<double>(tick_ns)));
  for (std::int64_t i = 0; i < ticks; ++i) {
    const std::int64_t t0 = i * tick_ns, t1 = t0 + tick_ns;
    // The emotion changes at the tick that starts at 0.5 s (within the nanosecond rounding of the
    // tick lengths), the same moment at every rate.
    if (t0 >= kSecond / 2 - 1000) {
      e[EmotionKind::happiness] = 0.0f;
      e[EmotionKind::sadness] = 0.7f;
    }
    step_pose(lib, pose, &e, t0, t1, rng);
    out.push_back({static_cast<double>(t1) * 1e-9, pose.intensity[slot]});
  }
  return out;
}

TEST(FacsEnvelope, SameCurveAt30_60And120TicksPerSecond) {
  const std::size_t au12 = au_slot(au_index("AU12"), 0), au15 = au_slot(au_index("AU15"), 1);
  // 1/30, 1/60 and 1/120 s rounded to the nanosecond, as FixedClock::with_rate does; the runs are
  // compared at the end times of the 1/30 s ticks (the others' sample times differ from those by a
  // few nanoseconds of rounding).
  for (std::size_t slot : {au12, au15}) {
    const auto a = run(tick_ns_at(30), 1.5, slot, false);
    const auto b = run(tick_ns_at(60), 1.5, slot, false);
    const auto c = run(tick_ns_at(120), 1.5, slot, false);
    ASSERT_EQ(b.size(), 2 * a.size());
    ASSERT_EQ(c.size(), 4 * a.size());
    double worst = 0.0;
    for (std::size_t i = 0; i < a.size(); ++i) {
      worst = std::max(worst, std::abs(static_cast<double>(a[i].value - b[2 * i + 1].value)));
      worst = std::max(worst, std::abs(static_cast<double>(a[i].value - c[4 * i + 3].value)));
    }
    // Stated tolerance: 1e-5 (float rounding of the segment times; the curve itself is the same).
    EXPECT_LT(worst, 1e-5) << "slot " << slot;
  }
}

TEST(FacsEnvelope, HappinessReachesApexAtTheAuOnset) {
  const std::size_t au12 = au_slot(au_index("AU12"), 0);
  const auto s = run(tick_ns_at(120), 0.45, au12, false);
  const float onset = catalogue()[au_index("AU12")].onset_s;
  for (const Sample& x : s) {
    if (x.t < onset - 1e-6) {
      EXPECT_LT(x.value, 1.0f) << x.t;
    } else if (x.t >= onset) {
      EXPECT_EQ(x.value, 1.0f) << x.t;
    }
  }
}

TEST(FacsEnvelope, BlinkSequenceIsTheSameAtAnyTickRate) {
  const std::size_t au45 = au_slot(au_index("AU45"), 0);
  const auto a = run(tick_ns_at(30), 20.0, au45, true);
  const auto c = run(tick_ns_at(120), 20.0, au45, true);
  int blinks_a = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_NEAR(a[i].value, c[4 * i + 3].value, 1e-5) << a[i].t;
    if (i > 0 && a[i].value > 0.0f && a[i - 1].value == 0.0f) ++blinks_a;
  }
  EXPECT_GT(blinks_a, 0);
}

TEST(FacsEnvelope, BlinkRateIsHumanAndWideEyedFearSuppressesIt) {
  const FacsLibrary lib;
  const std::size_t au45 = au_slot(au_index("AU45"), 0);
  auto count_blinks = [&](EmotionKind k, float x) {
    AuPose pose;
    Emotion e;
    e[k] = x;
    Pcg32 rng = Pcg32::seeded(99);
    const std::int64_t dt = tick_ns_at(60);
    int blinks = 0;
    float last = 0.0f;
    for (std::int64_t i = 0; i < 60 * 600; ++i) {  // ten minutes
      step_pose(lib, pose, &e, i * dt, (i + 1) * dt, rng);
      const float v = pose.intensity[au45];
      if (v > 0.5f && last <= 0.5f) ++blinks;
      last = v;
    }
    return blinks / 10.0;  // per minute
  };
  const double neutral = count_blinks(EmotionKind::happiness, 0.0f);
  EXPECT_GT(neutral, 12.0);
  EXPECT_LT(neutral, 22.0);
  EXPECT_EQ(count_blinks(EmotionKind::fear, 1.0f), 0.0) << "wide-eyed fear stares";
  EXPECT_GT(count_blinks(EmotionKind::fear, 0.2f), 10.0) << "mild fear does not raise the lids past the threshold";
}

TEST(FacsEnvelope, HandSetAusLayerOnTopOfOrReplaceTheEmotion) {
  const FacsLibrary lib;
  Pcg32 rng;
  const std::size_t r12 = au_slot(au_index("AU12"), 1), l12 = au_slot(au_index("AU12"), 0);
  AuPose pose;
  pose.blink_enabled = false;
  set_au(pose, "12R", 0.8f);
  Emotion e;
  e[EmotionKind::happiness] = 0.1f;
  step_pose(lib, pose, &e, 0, 10 * kSecond, rng);
  EXPECT_FLOAT_EQ(pose.intensity[r12], 0.9f) << "add: on top of the emotion";
  EXPECT_FLOAT_EQ(pose.intensity[l12], 0.1f);
  pose.manual_blend = ManualBlend::replace;
  step_pose(lib, pose, &e, 10 * kSecond, 20 * kSecond, rng);
  EXPECT_FLOAT_EQ(pose.intensity[r12], 0.8f);
  pose.use_emotion = false;
  step_pose(lib, pose, &e, 20 * kSecond, 30 * kSecond, rng);
  EXPECT_EQ(pose.intensity[l12], 0.0f) << "instead of the emotion";
  EXPECT_THROW(set_au(pose, "12R", 1.5f), FacsError);
  EXPECT_THROW(set_au(pose, "AU99", 0.5f), FacsError);
  pose.family = "nonexistent";
  pose.use_emotion = true;
  EXPECT_THROW(step_pose(lib, pose, &e, 30 * kSecond, 31 * kSecond, rng), FacsError);
}

}  // namespace
}  // namespace xf::facs
