// The sample game's own systems on a bare world (no faces): emotions that spread round the table
// (contagion.hpp) and breathing with emotion (breathing.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <vector>

#include <components/emotion.hpp>
#include <xf/ecs/clock.hpp>
#include <xf/ecs/world.hpp>

#include "breathing.hpp"
#include "contagion.hpp"
#include "npc.hpp"

namespace {

using xf::EmotionKind;

struct Table {
  xf::World world;
  std::vector<xf::Entity> npcs;
  explicit Table(const std::vector<game::Temperament>& temperaments, std::uint64_t seed = 7) {
    xf::install_core(world, seed);
    world.register_component<xf::Emotion>("Emotion");
    world.register_component<game::Npc>("game.Npc");
    game::install_contagion(world);
    game::install_breathing(world);
    for (std::uint32_t seat = 0; seat < temperaments.size(); ++seat) {
      const xf::Entity e = world.create();
      world.add<xf::Emotion>(e);
      world.add<game::Npc>(e, game::Npc{"npc" + std::to_string(seat), seat, temperaments[seat]});
      world.add<game::Breathing>(e);
      npcs.push_back(e);
    }
  }
  xf::Emotion& emotion(std::size_t seat) { return world.get<xf::Emotion>(npcs.at(seat)); }
  // Runs `seconds` of ticks; `hold` runs first each tick (a source kept at its emotion).
  template <class Hold>
  void run(double seconds, Hold hold, bool breathe = false) {
    auto& clk = xf::clock(world);
    const auto ticks = static_cast<int>(std::llround(seconds * 1e9 / static_cast<double>(clk.tick_ns)));
    for (int i = 0; i < ticks; ++i) {
      hold();
      game::contagion_system(world);
      if (breathe) game::breathing_system(world);
      ++clk.tick;
    }
  }
};

const game::Temperament jumpy{0.95f, 0.5f, 0.5f, 0.3f}, steady{0.1f, 0.5f, 0.5f, 0.3f}, average{0.6f, 0.5f, 0.5f, 0.5f};

TEST(Contagion, AScaredNpcsNeighbourFearRises) {
  Table t({average, average, average, average});
  t.run(3.0, [&] { t.emotion(0)[EmotionKind::fear] = 0.95f; });
  const float next = t.emotion(1)[EmotionKind::fear], two_away = t.emotion(2)[EmotionKind::fear],
              far = t.emotion(3)[EmotionKind::fear];
  EXPECT_GT(next, 0.2f) << "the neighbour catches the fear";
  EXPECT_GT(two_away, 0.0f);
  EXPECT_LT(two_away, next) << "less two seats away";
  EXPECT_LE(far, two_away);
  EXPECT_LT(next, 0.95f) << "never past the source";

  Table off({average, average});
  off.world.resource<game::Contagion>().enabled = false;
  off.run(3.0, [&] { off.emotion(0)[EmotionKind::fear] = 0.95f; });
  EXPECT_EQ(off.emotion(1)[EmotionKind::fear], 0.0f) << "contagion off: nothing spreads";
}

TEST(Contagion, AnAngryOutburstFrightensTheJumpyOneMore) {
  Table t({jumpy, average, steady});
  t.run(3.0, [&] { t.emotion(1)[EmotionKind::anger] = 0.95f; });
  const float jumpy_fear = t.emotion(0)[EmotionKind::fear], steady_fear = t.emotion(2)[EmotionKind::fear];
  EXPECT_GT(jumpy_fear, 0.4f);
  EXPECT_GT(jumpy_fear, 3.0f * steady_fear);
  EXPECT_EQ(t.emotion(0)[EmotionKind::anger], 0.0f) << "anger itself does not spread";
}

TEST(Contagion, ACryingFriendSaddensTheTenderOne) {
  const game::Temperament tender{0.5f, 0.5f, 0.95f, 0.3f}, thick_skinned{0.5f, 0.5f, 0.1f, 0.3f};
  Table t({tender, average, thick_skinned});
  t.run(6.0, [&] { t.emotion(1)[EmotionKind::sadness] = 0.9f; });
  EXPECT_GT(t.emotion(0)[EmotionKind::sadness], 0.5f) << "over the tear threshold: the tender one cries too";
  EXPECT_LT(t.emotion(2)[EmotionKind::sadness], 0.1f);
}

TEST(Contagion, LaughterIsContagiousByHumour) {
  const game::Temperament merry{0.5f, 0.95f, 0.5f, 0.3f}, dour{0.5f, 0.05f, 0.5f, 0.3f};
  Table t({merry, average, dour});
  t.run(8.0, [&] { t.emotion(1)[EmotionKind::happiness] = 0.95f; });
  EXPECT_GT(t.emotion(0)[EmotionKind::happiness], 0.4f);
  EXPECT_LT(t.emotion(2)[EmotionKind::happiness], 0.06f);
}

TEST(Contagion, QuietTableStaysQuiet) {
  Table t({average, average, average});
  t.run(2.0, [&] { t.emotion(0)[EmotionKind::fear] = 0.2f; });  // under the threshold
  EXPECT_EQ(t.emotion(1)[EmotionKind::fear], 0.0f);
}

// Breath lengths of one NPC over `seconds` with its emotion held.
std::vector<float> breaths(xf::Emotion held, double seconds, std::uint64_t seed = 7) {
  Table t({average}, seed);
  t.world.resource<game::Contagion>().enabled = false;
  std::vector<float> periods;
  std::uint32_t seen = 0;
  auto& b = t.world.get<game::Breathing>(t.npcs[0]);
  auto& clk = xf::clock(t.world);
  const auto ticks = static_cast<int>(std::llround(seconds * 1e9 / static_cast<double>(clk.tick_ns)));
  for (int i = 0; i < ticks; ++i) {
    t.emotion(0) = held;
    game::breathing_system(t.world);
    ++clk.tick;
    if (b.breaths != seen) {
      if (seen >= 2) periods.push_back(b.last_period_s);  // skip the first (partial) breath
      seen = b.breaths;
    }
  }
  return periods;
}

float mean(const std::vector<float>& v) {
  return std::accumulate(v.begin(), v.end(), 0.0f) / static_cast<float>(v.size());
}
float variation(const std::vector<float>& v) {
  const float m = mean(v);
  float sq = 0.0f;
  for (float x : v) sq += (x - m) * (x - m);
  return std::sqrt(sq / static_cast<float>(v.size())) / m;
}

TEST(Breathing, FearAtLeastDoublesTheRateAgainstCalm) {
  xf::Emotion calm, fear;
  fear[EmotionKind::fear] = 0.9f;
  const auto c = breaths(calm, 60.0), f = breaths(fear, 60.0);
  ASSERT_GE(c.size(), 8u);
  ASSERT_GE(f.size(), 20u);
  const float calm_bpm = 60.0f / mean(c), fear_bpm = 60.0f / mean(f);
  EXPECT_GE(calm_bpm, 12.0f);
  EXPECT_LE(calm_bpm, 16.0f);
  EXPECT_GE(fear_bpm, 25.0f);
  EXPECT_LE(fear_bpm, 40.0f);
  EXPECT_GE(fear_bpm, 2.0f * calm_bpm);
  EXPECT_EQ(game::breathing_mode(fear), game::BreathMode::panting);
}

TEST(Breathing, SobbingIsIrregularAndConvulsive) {
  xf::Emotion calm, sobbing;
  sobbing[EmotionKind::sadness] = 0.9f;
  const auto c = breaths(calm, 90.0), s = breaths(sobbing, 90.0);
  ASSERT_GE(s.size(), 15u);
  EXPECT_GT(variation(s), 0.2f) << "sobs come irregularly";
  EXPECT_LT(variation(c), 0.1f) << "calm breathing is regular";
  EXPECT_GT(variation(s), 3.0f * variation(c));
  EXPECT_EQ(game::breathing_mode(sobbing), game::BreathMode::sobbing);
  // Each sobbing inhalation comes in 2-4 gasps: the lung volume rises in steps (it pauses).
  Table t({average});
  t.world.resource<game::Contagion>().enabled = false;
  auto& b = t.world.get<game::Breathing>(t.npcs[0]);
  int plateaus = 0;
  float prev = b.volume;
  bool climbing = false;
  for (int i = 0; i < 1200; ++i) {
    t.emotion(0) = sobbing;
    game::breathing_system(t.world);
    ++xf::clock(t.world).tick;
    EXPECT_GE(b.gasps, 2u);
    EXPECT_LE(b.gasps, 4u);
    // A gasp: the volume climbs, then holds (within a sobbing inhalation).
    const bool up = b.volume > prev + 2e-4f;
    if (climbing && !up && b.phase < 0.45f) ++plateaus;
    climbing = up;
    prev = b.volume;
  }
  EXPECT_GE(plateaus, 5) << "inhalations broken into convulsive gasps (about one pause per sob or more)";
}

TEST(Breathing, LaughterIsRhythmicExhalationsWithTheMouthOpen) {
  xf::Emotion laugh;
  laugh[EmotionKind::happiness] = 0.95f;
  EXPECT_EQ(game::breathing_mode(laugh), game::BreathMode::laughing);
  Table t({average});
  t.world.resource<game::Contagion>().enabled = false;
  auto& b = t.world.get<game::Breathing>(t.npcs[0]);
  float max_mouth = 0.0f;
  int rises = 0;
  float prev = 0.0f;
  bool rising = false;
  for (int i = 0; i < 600; ++i) {
    t.emotion(0) = laugh;
    game::breathing_system(t.world);
    ++xf::clock(t.world).tick;
    max_mouth = std::max(max_mouth, b.mouth);
    if (b.mouth > prev + 1e-4f && !rising) ++rises;
    rising = b.mouth > prev + 1e-4f;
    prev = b.mouth;
  }
  EXPECT_GT(max_mouth, 0.6f) << "ha!";
  EXPECT_GE(rises, 3 * 10 / 4) << "several 'ha' pulses per breath over 10 s";
}

TEST(Breathing, DeterministicAndInTheStateHash) {
  xf::Emotion sob;
  sob[EmotionKind::sadness] = 0.9f;
  EXPECT_EQ(breaths(sob, 30.0, 11), breaths(sob, 30.0, 11)) << "same seed, same breaths";
  EXPECT_NE(breaths(sob, 30.0, 11), breaths(sob, 30.0, 12)) << "the world's seeded RNG draws them";
  Table t({average});
  const std::uint64_t before = t.world.hash_state();
  t.world.get<game::Breathing>(t.npcs[0]).phase = 0.5f;
  EXPECT_NE(t.world.hash_state(), before) << "Breathing is listed for the hash";
  const std::uint64_t tuned = t.world.hash_state();
  t.world.resource<game::BreathingTuning>().calm_bpm = 13.0f;
  EXPECT_NE(t.world.hash_state(), tuned) << "so is its tuning";
}

}  // namespace
