// The eyes' autonomic response without a world (eye_dynamics), then the system in a world.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include <components/emotion.hpp>
#include <components/eyes.hpp>
#include <systems/eyes/eyes_system.hpp>
#include <xf/ecs/clock.hpp>

namespace xf {
namespace {

Eyes run(const Emotion& emotion, float seconds, Eyes eyes = {}) {
  constexpr float dt = 1.0f / 60.0f;
  for (int t = 0; t < static_cast<int>(std::lround(seconds / dt)); ++t) step_eyes(eyes, eye_target(emotion), dt);
  return eyes;
}

TEST(EyeDynamics, FearDilatesThePupilWithinAboutASecond) {
  Emotion fear;
  fear[EmotionKind::fear] = 1.0f;
  const Eyes calm;
  const Eyes after_1s = run(fear, 1.0f), after_5s = run(fear, 5.0f);
  EXPECT_GT(after_1s.pupil_dilation,
            calm.pupil_dilation + 0.6f * (eye_target(fear).pupil_dilation - calm.pupil_dilation));
  EXPECT_NEAR(after_5s.pupil_dilation, eye_target(fear).pupil_dilation, 0.01f);
  // Calm again: back to rest within a few seconds.
  EXPECT_NEAR(run(Emotion{}, 6.0f, after_5s).pupil_dilation, calm.pupil_dilation, 0.02f);
}

TEST(EyeDynamics, CryingReddensTheScleraWhichFadesOverMinutes) {
  Emotion sad;
  sad[EmotionKind::sadness] = 1.0f;
  const Eyes cried = run(sad, 20.0f);
  EXPECT_GT(cried.redness, 0.6f);
  EXPECT_GT(cried.tear_film, 0.95f);
  const Eyes a_minute_later = run(Emotion{}, 60.0f, cried);
  EXPECT_GT(a_minute_later.redness, 0.7f * cried.redness) << "redness fades over minutes, not seconds";
  EXPECT_GT(a_minute_later.tear_film, 0.4f);
  EXPECT_LT(run(Emotion{}, 900.0f, cried).redness, 0.05f);
  // Below the tear threshold nothing reddens.
  Emotion mild;
  mild[EmotionKind::sadness] = 0.4f;
  EXPECT_EQ(run(mild, 20.0f).redness, 0.0f);
}

TEST(EyeDynamics, HostileInputNeverLeavesTheStateNonFinite) {
  Emotion bad;
  bad[EmotionKind::fear] = std::numeric_limits<float>::quiet_NaN();
  bad[EmotionKind::sadness] = std::numeric_limits<float>::infinity();
  bad[EmotionKind::anger] = -5.0f;
  Eyes eyes{std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(), -3.0f};
  step_eyes(eyes, eye_target(bad), 1.0f / 60.0f);
  for (float v : {eyes.pupil_dilation, eyes.redness, eyes.tear_film}) {
    EXPECT_TRUE(std::isfinite(v));
    EXPECT_GE(v, 0.0f);
    EXPECT_LE(v, 1.0f);
  }
  step_eyes(eyes, eye_target(bad), std::numeric_limits<float>::quiet_NaN());
  EXPECT_TRUE(std::isfinite(eyes.pupil_dilation));
}

TEST(EyesSystem, MovesEachFacesEyesAndIsInTheStateHash) {
  World world;
  Schedule schedule;
  install_core(world, 3);
  world.register_component<Emotion>("Emotion");
  install_eyes(world, schedule);
  const Entity a = world.create(), b = world.create();
  world.add<Emotion>(a).intensity[static_cast<std::size_t>(EmotionKind::fear)] = 1.0f;
  world.add<Eyes>(a);
  world.add<Emotion>(b);
  world.add<Eyes>(b);
  const std::uint64_t before = world.hash_state();
  for (int t = 0; t < 120; ++t) run_fixed_tick(world, schedule);
  EXPECT_GT(world.get<Eyes>(a).pupil_dilation, 0.8f);
  EXPECT_FLOAT_EQ(world.get<Eyes>(b).pupil_dilation, Eyes{}.pupil_dilation);
  EXPECT_NE(world.hash_state(), before);
}

}  // namespace
}  // namespace xf
