#include "xf/blush/dynamics.hpp"

#include <algorithm>
#include <cmath>

namespace xf {

namespace {

bool starts_with(std::string_view s, std::string_view prefix) { return s.substr(0, prefix.size()) == prefix; }

float clean01(float v) { return v > 0.0f ? (v < 1.0f ? v : 1.0f) : 0.0f; }  // NaN → 0

}  // namespace

RegionResponse region_response(std::string_view name) {
  RegionResponse r;
  r.fear = 1.0f;  // pallor is face-wide
  if (starts_with(name, "forehead") || starts_with(name, "nose") || starts_with(name, "neck")) {
    r.anger = 1.0f;
  } else if (starts_with(name, "cheek")) {
    r.anger = r.happiness = r.embarrassment = 1.0f;
  } else if (starts_with(name, "ear")) {
    r.anger = 1.0f;
    r.embarrassment = 0.6f;
  } else if (starts_with(name, "brow")) {
    r.anger = 0.8f;
  } else if (starts_with(name, "upper_lid") || starts_with(name, "lower_lid") ||
             starts_with(name, "inner_eye_corner")) {
    r.anger = 0.5f;
  } else {
    r.anger = 0.7f;  // lips, chin, jaw line, the surround and anything else
  }
  // The periocular skin and the nose redden in sadness (crying).
  if (starts_with(name, "upper_lid") || starts_with(name, "lower_lid") || starts_with(name, "inner_eye_corner") ||
      starts_with(name, "nose"))
    r.sadness = 1.0f;
  return r;
}

BloodState blush_target(const Emotion& emotion, const RegionResponse& response, const SkinTone& tone) {
  const BlushDynamics& d = tone.blush;
  const float flush = response.anger * clean01(emotion[EmotionKind::anger]) * d.anger_flush +
                      response.happiness * clean01(emotion[EmotionKind::happiness]) * d.happiness_flush +
                      response.embarrassment * clean01(emotion[EmotionKind::embarrassment]) * d.embarrassment_flush +
                      response.sadness * clean01(emotion[EmotionKind::sadness]) * d.sadness_flush;
  const float fear = response.fear * clean01(emotion[EmotionKind::fear]);
  const float pallor = clean01(d.fear_pallor * fear);
  BloodState t;
  t.hemoglobin = std::clamp(tone.rest.hemoglobin * (1.0f + flush) * (1.0f - pallor), 0.0f, max_hemoglobin);
  t.oxygenation = tone.rest.oxygenation + (d.flush_oxygenation - tone.rest.oxygenation) * (1.0f - std::exp(-flush)) -
                  d.fear_deoxygenation * fear;
  t.oxygenation = std::clamp(t.oxygenation, 0.0f, 1.0f);
  if (!std::isfinite(t.hemoglobin)) t.hemoglobin = tone.rest.hemoglobin;
  if (!std::isfinite(t.oxygenation)) t.oxygenation = tone.rest.oxygenation;
  return t;
}

BloodState blush_step(BloodState current, BloodState target, const SkinTone& tone, float dt) {
  const BlushDynamics& d = tone.blush;
  const float rest = tone.rest.hemoglobin;
  const bool onset = std::fabs(target.hemoglobin - rest) > std::fabs(current.hemoglobin - rest);
  const bool flush = (onset ? target.hemoglobin : current.hemoglobin) >= rest;
  const float tau = onset ? (flush ? d.flush_onset_s : d.pallor_onset_s) : (flush ? d.flush_decay_s : d.pallor_decay_s);
  // τ ≤ 0 means "follow at once"; a non-finite dt is treated as no time passing.
  const float keep = !(dt > 0.0f) || !std::isfinite(dt) ? 1.0f : (tau > 0.0f ? std::exp(-dt / tau) : 0.0f);
  BloodState next;
  next.hemoglobin = target.hemoglobin + (current.hemoglobin - target.hemoglobin) * keep;
  next.oxygenation = target.oxygenation + (current.oxygenation - target.oxygenation) * keep;
  if (!std::isfinite(next.hemoglobin) || !std::isfinite(next.oxygenation)) return target;
  return next;
}

}  // namespace xf
