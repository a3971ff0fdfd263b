#pragma once
// Breathing with emotion: a respiration model per character that drives the jaw, lips and
// nostrils through AU pose targets (AU25 lips part, AU26 jaw drop, AU38 nostril dilator where the
// rig has it) and the chest of the body drawn under the head (scene.cpp).
//
//   calm      12–16 breaths/min, through the nose, a slow sine-like tidal wave
//   panting   fear: 25–40 shallow breaths/min through the open mouth, nostrils flared
//   sobbing   crying (sadness over the tear threshold): irregular breaths, each inhalation 2–4
//             convulsive gasps, then a long shaky exhalation
//   laughing  happiness ≥ 0.6: a quick inhalation, then rhythmic "ha-ha-ha" exhalation pulses
//
// The mode is the strongest of fear ≥ 0.4, sadness ≥ 0.5 and happiness ≥ 0.6 (calm otherwise). A
// breath's length, depth and number of gasps are drawn when it starts, from the world's seeded
// PCG32 (the "rng" resource; no std distributions), so a run is deterministic for any thread
// count. A mode change takes effect at once with the breath's phase kept; the lung volume follows
// the waveform through a 80 ms first-order lag, so switching never pops.
#include <cstdint>
#include <tuple>

#include <components/emotion.hpp>
#include <xf/ecs/world.hpp>

namespace game {

enum class BreathMode : std::uint8_t { calm, panting, sobbing, laughing };
const char* breathing_mode_name(BreathMode mode);
// What the HUD says for the mode ("panting", "sobbing", "laughing"), null for calm.
const char* breathing_mode_word(BreathMode mode);

struct Breathing {
  BreathMode mode = BreathMode::calm;
  float phase = 0.0f;          // 0..1 through the current breath
  float period_s = 4.3f;       // this breath's length
  float depth = 0.5f;          // this breath's tidal depth, 0..1
  std::uint32_t gasps = 1;     // convulsive steps of this inhalation (sobbing), pulses (laughing)
  std::uint32_t breaths = 0;   // breaths begun since spawn
  float last_period_s = 0.0f;  // the length of the last whole breath
  float volume = 0.0f;         // lung volume above rest, 0..1 (lagged waveform): the chest
  float mouth = 0.0f;          // AU25/AU26 drive given to the face this tick
  float nostrils = 0.0f;       // AU38 drive
};
constexpr auto xf_fields(const Breathing*) {
  return std::tuple{&Breathing::mode,  &Breathing::phase,   &Breathing::period_s,      &Breathing::depth,
                    &Breathing::gasps, &Breathing::breaths, &Breathing::last_period_s, &Breathing::volume,
                    &Breathing::mouth, &Breathing::nostrils};
}

// The rates and shapes (a state resource "game.breathing_tuning": in the hash, a game may retune).
struct BreathingTuning {
  float calm_bpm = 14.0f;     // ± calm_jitter; anger adds up to anger_bpm
  float calm_jitter = 0.08f;  // relative spread of one breath's length
  float anger_bpm = 4.0f;
  float panting_bpm_low = 26.0f;   // at fear 0.4
  float panting_bpm_high = 38.0f;  // at fear 1
  float panting_jitter = 0.08f;
  float sobbing_bpm = 20.0f;
  float sobbing_jitter = 0.45f;  // sobs are irregular
  float laughing_bpm = 17.0f;
  float laughing_jitter = 0.10f;
  float calm_depth = 0.5f, panting_depth = 0.28f, sobbing_depth = 0.8f, laughing_depth = 0.7f;
  float mouth_gain = 1.0f;  // scales AU25/26; 0 leaves the face to the emotions alone
};
constexpr auto xf_fields(const BreathingTuning*) {
  return std::tuple{
      &BreathingTuning::calm_bpm,        &BreathingTuning::calm_jitter,      &BreathingTuning::anger_bpm,
      &BreathingTuning::panting_bpm_low, &BreathingTuning::panting_bpm_high, &BreathingTuning::panting_jitter,
      &BreathingTuning::sobbing_bpm,     &BreathingTuning::sobbing_jitter,   &BreathingTuning::laughing_bpm,
      &BreathingTuning::laughing_jitter, &BreathingTuning::calm_depth,       &BreathingTuning::panting_depth,
      &BreathingTuning::sobbing_depth,   &BreathingTuning::laughing_depth,   &BreathingTuning::mouth_gain};
}

// The mode an emotion asks for (pure).
BreathMode breathing_mode(const xf::Emotion& emotion);
// The mean breaths per minute of a mode for an emotion (pure; one breath varies by the jitter).
float breathing_rate_bpm(const BreathingTuning& tuning, BreathMode mode, const xf::Emotion& emotion);

// Registers Breathing and the tuning resource. (install_game calls it and adds the system.)
void install_breathing(xf::World& world);
// Gameplay stage, after the appraisal: advances every Breathing with an Emotion and sets the
// AU25/26/38 targets on its AuPose (hand-set AUs, added to the emotion's).
void breathing_system(xf::World& world);

}  // namespace game
