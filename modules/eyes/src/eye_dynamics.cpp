#include "xf/eyes/eye_dynamics.hpp"

#include <algorithm>
#include <cmath>

#include <components/fluid_emitter.hpp>

namespace xf {
namespace {

float intensity(const Emotion& emotion, EmotionKind kind) {
  const float v = emotion[kind];
  return v > 0.0f ? std::min(v, 1.0f) : 0.0f;  // NaN and negatives count as 0
}

// x ← target + (x − target) e^(−dt/τ), τ by whether x rises or falls; a non-finite x restarts.
float approach(float x, float target, float dt, float rise_s, float fall_s) {
  if (!std::isfinite(x)) return target;
  const float tau = target > x ? rise_s : fall_s;
  return target + (x - target) * std::exp(-dt / tau);
}

}  // namespace

float crying_drive(const Emotion& emotion) { return emotion_drive(tear_thresholds(), emotion); }

Eyes eye_target(const Emotion& emotion) {
  Eyes target;
  // Sympathetic arousal dilates the pupil (fear most; anger and surprise less; laughter a little).
  const float arousal =
      std::max({intensity(emotion, EmotionKind::fear), 0.7f * intensity(emotion, EmotionKind::anger),
                0.6f * intensity(emotion, EmotionKind::surprise), 0.25f * intensity(emotion, EmotionKind::happiness)});
  target.pupil_dilation = 0.35f + 0.6f * arousal;
  const float crying = crying_drive(emotion);
  target.redness = crying;
  target.tear_film = crying;
  return target;
}

void step_eyes(Eyes& eyes, const Eyes& target, float dt, const EyeTimeConstants& tau) {
  if (!(dt > 0.0f) || !std::isfinite(dt)) return;
  eyes.pupil_dilation =
      approach(eyes.pupil_dilation, target.pupil_dilation, dt, tau.pupil_dilate_s, tau.pupil_constrict_s);
  eyes.redness = approach(eyes.redness, target.redness, dt, tau.redness_onset_s, tau.redness_decay_s);
  eyes.tear_film = approach(eyes.tear_film, target.tear_film, dt, tau.tear_film_onset_s, tau.tear_film_decay_s);
  eyes.pupil_dilation = std::clamp(eyes.pupil_dilation, 0.0f, 1.0f);
  eyes.redness = std::clamp(eyes.redness, 0.0f, 1.0f);
  eyes.tear_film = std::clamp(eyes.tear_film, 0.0f, 1.0f);
}

}  // namespace xf
