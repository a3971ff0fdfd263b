#include "breathing.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <components/au_pose.hpp>
#include <xf/ecs/clock.hpp>
#include <xf/facs/catalogue.hpp>
#include <xf/facs/expression.hpp>
#include <xf/math/rng.hpp>

#include "npc.hpp"

namespace game {

const char* breathing_mode_name(BreathMode mode) {
  switch (mode) {
    case BreathMode::calm:
      return "calm";
    case BreathMode::panting:
      return "panting";
    case BreathMode::sobbing:
      return "sobbing";
    case BreathMode::laughing:
      return "laughing";
  }
  return "?";
}

const char* breathing_mode_word(BreathMode mode) {
  return mode == BreathMode::calm ? nullptr : breathing_mode_name(mode);
}

BreathMode breathing_mode(const xf::Emotion& e) {
  const auto v = [&](xf::EmotionKind k) { return std::isfinite(e[k]) ? e[k] : 0.0f; };
  BreathMode mode = BreathMode::calm;
  float best = 0.0f;
  const std::pair<float, BreathMode> asks[] = {
      {v(xf::EmotionKind::fear) >= 0.4f ? v(xf::EmotionKind::fear) : 0.0f, BreathMode::panting},
      {v(xf::EmotionKind::sadness) >= 0.5f ? v(xf::EmotionKind::sadness) : 0.0f, BreathMode::sobbing},
      {v(xf::EmotionKind::happiness) >= 0.6f ? v(xf::EmotionKind::happiness) : 0.0f, BreathMode::laughing}};
  for (const auto& [score, m] : asks)
    if (score > best) {
      best = score;
      mode = m;
    }
  return mode;
}

float breathing_rate_bpm(const BreathingTuning& t, BreathMode mode, const xf::Emotion& e) {
  const auto v = [&](xf::EmotionKind k) { return std::isfinite(e[k]) ? std::clamp(e[k], 0.0f, 1.0f) : 0.0f; };
  switch (mode) {
    case BreathMode::calm:
      return t.calm_bpm + t.anger_bpm * v(xf::EmotionKind::anger);
    case BreathMode::panting: {
      const float f = std::clamp((v(xf::EmotionKind::fear) - 0.4f) / 0.6f, 0.0f, 1.0f);
      return t.panting_bpm_low + (t.panting_bpm_high - t.panting_bpm_low) * f;
    }
    case BreathMode::sobbing:
      return t.sobbing_bpm;
    case BreathMode::laughing:
      return t.laughing_bpm;
  }
  return t.calm_bpm;
}

namespace {

float smooth(float x) {
  x = std::clamp(x, 0.0f, 1.0f);
  return x * x * (3.0f - 2.0f * x);
}
float half_cos(float x) { return 0.5f - 0.5f * std::cos(std::numbers::pi_v<float> * std::clamp(x, 0.0f, 1.0f)); }

struct Wave {
  float volume = 0.0f;  // 0..1 of this breath's depth
  float mouth = 0.0f;   // 0..1
  float inflow = 0.0f;  // 0..1 while air is drawn in
};

// One breath's shape at `phase`.
Wave wave(BreathMode mode, float phase, std::uint32_t gasps) {
  Wave w;
  const auto n = static_cast<float>(std::max<std::uint32_t>(gasps, 1));
  switch (mode) {
    case BreathMode::calm: {  // inhale 40 %, exhale 60 %, through the nose
      w.volume = phase < 0.4f ? half_cos(phase / 0.4f) : 1.0f - half_cos((phase - 0.4f) / 0.6f);
      w.inflow = phase < 0.4f ? std::sin(std::numbers::pi_v<float> * phase / 0.4f) : 0.0f;
      w.mouth = 0.0f;
      break;
    }
    case BreathMode::panting: {  // short and even, the mouth held open and opening more on each breath
      w.volume = phase < 0.45f ? half_cos(phase / 0.45f) : 1.0f - half_cos((phase - 0.45f) / 0.55f);
      w.inflow = phase < 0.45f ? std::sin(std::numbers::pi_v<float> * phase / 0.45f) : 0.0f;
      w.mouth = 0.35f + 0.35f * w.volume;
      break;
    }
    case BreathMode::sobbing: {  // inhalation in `gasps` convulsive steps (45 %), then a long shaky exhalation
      if (phase < 0.45f) {
        const float q = phase / 0.45f * n;
        const float k = std::floor(q), f = q - k;
        w.volume = (k + smooth(f / 0.3f)) / n;
        w.inflow = f < 0.3f ? 1.0f : 0.0f;
        w.mouth = 0.25f + (f < 0.3f ? 0.45f : 0.1f);
      } else {
        const float q = (phase - 0.45f) / 0.55f;
        w.volume = 1.0f - half_cos(q);
        w.volume *= 1.0f + 0.06f * std::sin(2.0f * std::numbers::pi_v<float> * 7.0f * q);  // the shake
        w.mouth = 0.35f * (1.0f - q) + 0.1f;
      }
      break;
    }
    case BreathMode::laughing: {  // a quick inhalation (20 %), then `gasps` rhythmic exhalation pulses
      if (phase < 0.2f) {
        w.volume = half_cos(phase / 0.2f);
        w.inflow = 1.0f;
        w.mouth = 0.3f;
      } else {
        const float q = (phase - 0.2f) / 0.8f * n;
        const float k = std::floor(q), f = q - k;
        w.volume = 1.0f - (k + smooth(f / 0.45f)) / n;
        w.mouth = 0.3f + 0.5f * std::sin(std::numbers::pi_v<float> * std::clamp(f / 0.6f, 0.0f, 1.0f));  // ha!
      }
      break;
    }
  }
  return w;
}

float jitter_of(const BreathingTuning& t, BreathMode mode) {
  switch (mode) {
    case BreathMode::calm:
      return t.calm_jitter;
    case BreathMode::panting:
      return t.panting_jitter;
    case BreathMode::sobbing:
      return t.sobbing_jitter;
    case BreathMode::laughing:
      return t.laughing_jitter;
  }
  return 0.0f;
}

float depth_of(const BreathingTuning& t, BreathMode mode) {
  switch (mode) {
    case BreathMode::calm:
      return t.calm_depth;
    case BreathMode::panting:
      return t.panting_depth;
    case BreathMode::sobbing:
      return t.sobbing_depth;
    case BreathMode::laughing:
      return t.laughing_depth;
  }
  return t.calm_depth;
}

// Sobbing: 2–4 convulsive gasps per inhalation; laughing: 4–6 "ha" pulses per exhalation.
std::uint32_t gasps_for(BreathMode mode, xf::Pcg32& rng) {
  if (mode == BreathMode::sobbing) return 2u + rng.below(3u);
  if (mode == BreathMode::laughing) return 4u + rng.below(3u);
  return 1u;
}

// Draws the next breath: length (the mode's mean ± jitter), depth, gasps.
void begin_breath(Breathing& b, const BreathingTuning& t, const xf::Emotion& e, xf::Pcg32& rng) {
  const float bpm = std::clamp(breathing_rate_bpm(t, b.mode, e), 4.0f, 60.0f);
  const float jitter = std::clamp(jitter_of(t, b.mode), 0.0f, 0.9f);
  const float u = rng.uniform01() * 2.0f - 1.0f;  // -1..1
  b.period_s = 60.0f / bpm * (1.0f + jitter * u);
  b.depth = depth_of(t, b.mode) * (0.85f + 0.3f * rng.uniform01());
  b.gasps = gasps_for(b.mode, rng);
  ++b.breaths;
}

}  // namespace

void install_breathing(xf::World& world) {
  world.register_component<Breathing>("game.Breathing");
  world.set_resource<BreathingTuning>("game.breathing_tuning", {}, xf::Persistence::state);
}

void breathing_system(xf::World& world) {
  const auto& clk = xf::clock(world);
  const float dt = clk.dt();
  const auto& tuning = world.resource<BreathingTuning>();
  auto& rng = world.resource<xf::Pcg32>();
  const std::uint64_t tick = clk.tick;
  const bool npcs = world.is_registered<Npc>();
  const bool details = world.is_registered<xf::Detail>();
  static const std::size_t au25 = xf::facs::au_index("25"), au26 = xf::facs::au_index("26"),
                           au38 = xf::facs::au_index("38");
  const bool faces = world.is_registered<xf::AuPose>();
  world.view<Breathing, const xf::Emotion>().each([&](xf::Entity e, Breathing& b, const xf::Emotion& emotion) {
    // Level of detail: a far NPC breathes in steps of far_update_stride ticks.
    const xf::Detail* detail = details ? world.try_get<xf::Detail>(e) : nullptr;
    if (const Npc* npc = npcs ? world.try_get<Npc>(e) : nullptr;
        npc != nullptr && !game_systems_run(detail, *npc, tick))
      return;
    const float step = game_step(detail, dt);
    const float keep = std::exp(-step / 0.08f);
    const BreathMode mode = breathing_mode(emotion);
    if (mode != b.mode) {
      // A new way of breathing takes over at once: this breath keeps its phase, takes the new
      // mode's mean length and its gasps (the volume's lag smooths the change of shape).
      b.mode = mode;
      b.period_s = 60.0f / std::clamp(breathing_rate_bpm(tuning, mode, emotion), 4.0f, 60.0f);
      b.gasps = gasps_for(mode, rng);
    }
    if (!(b.period_s > 0.0f) || !std::isfinite(b.phase)) begin_breath(b, tuning, emotion, rng);
    b.phase += step / b.period_s;
    while (b.phase >= 1.0f) {
      b.phase -= 1.0f;
      b.last_period_s = b.period_s;
      begin_breath(b, tuning, emotion, rng);
    }
    const Wave w = wave(b.mode, b.phase, b.gasps);
    const float target = std::clamp(w.volume * b.depth, 0.0f, 1.2f);
    b.volume = target + (b.volume - target) * keep;
    const float gain = std::isfinite(tuning.mouth_gain) ? std::clamp(tuning.mouth_gain, 0.0f, 2.0f) : 0.0f;
    b.mouth = std::clamp(w.mouth * gain, 0.0f, 1.0f);
    b.nostrils = std::clamp(w.inflow * (b.mode == BreathMode::calm ? 0.15f : 0.7f), 0.0f, 1.0f);
    if (auto* pose = faces ? world.try_get<xf::AuPose>(e) : nullptr) {
      xf::facs::set_au(*pose, au25, xf::facs::Side::both,
                       std::min(1.0f, 0.6f * b.mouth + (b.mouth > 0.0f ? 0.1f : 0.0f)));
      xf::facs::set_au(*pose, au26, xf::facs::Side::both, 0.5f * b.mouth);
      xf::facs::set_au(*pose, au38, xf::facs::Side::both, b.nostrils);
    }
  });
}

}  // namespace game
