#pragma once
// Eye dynamics as pure functions (no ECS): the state an emotion asks of the eyes and one exact
// exponential step towards it. Time constants (see docs/design.md, "Eyes"):
//   pupil     dilates with arousal (fear, anger, surprise) over ~1 s, returns over ~1.5 s
//   redness   conjunctival vessels dilate while crying (τ 15 s) and recover over minutes (τ 240 s)
//   tear film brims within seconds of crying (τ 3 s) and stays glossy a minute or more (τ 90 s)
#include <components/emotion.hpp>
#include <components/eyes.hpp>

namespace xf {

struct EyeTimeConstants {
  float pupil_dilate_s = 0.8f, pupil_constrict_s = 1.5f;
  float redness_onset_s = 15.0f, redness_decay_s = 240.0f;
  float tear_film_onset_s = 3.0f, tear_film_decay_s = 90.0f;
};

// How hard the character is crying, 0..1 (the tear emitters' emotion thresholds).
float crying_drive(const Emotion& emotion);

// What the emotion asks of the eyes. Intensities are clamped to 0..1 and NaN counts as 0.
Eyes eye_target(const Emotion& emotion);

// One step of dt seconds towards `target` (exact for a target held over the step). A state that is
// not finite restarts from the target.
void step_eyes(Eyes& eyes, const Eyes& target, float dt, const EyeTimeConstants& tau = {});

}  // namespace xf
