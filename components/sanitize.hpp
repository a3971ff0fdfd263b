#pragma once
// What a game may write into the components it drives (Emotion, AuPose, SkinTone, FluidEmitter) is
// made sane here, in one place, by the stage that reads it before anything is computed from it:
// NaN and infinities are replaced (by the field's default or a neutral value) and values outside a
// field's range are clamped into it, in place, so nothing non-finite or out of range reaches the
// simulation state. Values already in range are left bit for bit as they are (state hashes of sane
// worlds do not change). Called by the expression stage (Emotion, AuPose), the emit stage (Emotion,
// FluidEmitter) and the blush stage (Emotion, SkinTone).
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include <components/au_pose.hpp>
#include <components/emotion.hpp>
#include <components/fluid_emitter.hpp>
#include <components/skin_tone.hpp>

namespace xf {

namespace sanitize_detail {
// v if finite, else `fallback`; then clamped to [lo, hi].
inline float clamp_finite(float v, float lo, float hi, float fallback) {
  return std::clamp(std::isfinite(v) ? v : fallback, lo, hi);
}
inline constexpr float huge = 1e30f;  // "no upper bound" for clamp_finite
}  // namespace sanitize_detail

// Intensities 0..1; NaN → 0.
inline void sanitize(Emotion& e) {
  for (float& x : e.intensity) x = sanitize_detail::clamp_finite(x, 0.0f, 1.0f, 0.0f);
}

// Intensities, manual values and envelope ends 0..1 (NaN → 0), durations ≥ 0, the gain ≥ 0 and
// finite (NaN → 0: no emotion-driven AUs), segment and blink times never before the world began
// (-1, "none", for the blink times), an unknown blend mode → add.
inline void sanitize(AuPose& p) {
  using sanitize_detail::clamp_finite;
  for (AuChannel& c : p.channels) {
    c.from = clamp_finite(c.from, 0.0f, 1.0f, 0.0f);
    c.target = clamp_finite(c.target, 0.0f, 1.0f, 0.0f);
    c.value = clamp_finite(c.value, 0.0f, 1.0f, 0.0f);
    c.duration_s = clamp_finite(c.duration_s, 0.0f, sanitize_detail::huge, 0.0f);
    c.start_ns = std::max<std::int64_t>(c.start_ns, 0);
  }
  for (float& x : p.intensity) x = clamp_finite(x, 0.0f, 1.0f, 0.0f);
  for (float& x : p.manual) x = clamp_finite(x, 0.0f, 1.0f, 0.0f);
  for (std::uint8_t& a : p.manual_active) a = a != 0 ? 1 : 0;
  if (p.manual_blend > ManualBlend::replace) p.manual_blend = ManualBlend::add;
  p.emotion_gain = clamp_finite(p.emotion_gain, 0.0f, sanitize_detail::huge, 0.0f);
  p.next_blink_ns = std::max<std::int64_t>(p.next_blink_ns, -1);
  p.blink_start_ns = std::max<std::int64_t>(p.blink_start_ns, -1);
}

// Melanin, eumelanin share, oxygenation and oiliness 0..1, hemoglobin 0..max_hemoglobin (NaN → the
// default), dynamics finite and ≥ 0 (NaN → the default; the falloff > 0), each region's blood in
// range (a region with NaN → the rest state).
inline void sanitize(SkinTone& tone) {
  using sanitize_detail::clamp_finite;
  const SkinTone d;
  tone.melanin = clamp_finite(tone.melanin, 0.0f, 1.0f, d.melanin);
  tone.eumelanin_ratio = clamp_finite(tone.eumelanin_ratio, 0.0f, 1.0f, d.eumelanin_ratio);
  tone.rest.hemoglobin = clamp_finite(tone.rest.hemoglobin, 0.0f, max_hemoglobin, d.rest.hemoglobin);
  tone.rest.oxygenation = clamp_finite(tone.rest.oxygenation, 0.0f, 1.0f, d.rest.oxygenation);
  tone.oiliness = clamp_finite(tone.oiliness, 0.0f, 1.0f, d.oiliness);
  BlushDynamics& b = tone.blush;
  for (auto [field, fallback] :
       {std::pair{&b.flush_onset_s, d.blush.flush_onset_s}, std::pair{&b.flush_decay_s, d.blush.flush_decay_s},
        std::pair{&b.pallor_onset_s, d.blush.pallor_onset_s}, std::pair{&b.pallor_decay_s, d.blush.pallor_decay_s},
        std::pair{&b.anger_flush, d.blush.anger_flush}, std::pair{&b.happiness_flush, d.blush.happiness_flush},
        std::pair{&b.embarrassment_flush, d.blush.embarrassment_flush},
        std::pair{&b.sadness_flush, d.blush.sadness_flush},
        std::pair{&b.fear_deoxygenation, d.blush.fear_deoxygenation}})
    *field = clamp_finite(*field, 0.0f, sanitize_detail::huge, fallback);
  b.fear_pallor = clamp_finite(b.fear_pallor, 0.0f, 1.0f, d.blush.fear_pallor);
  b.flush_oxygenation = clamp_finite(b.flush_oxygenation, 0.0f, 1.0f, d.blush.flush_oxygenation);
  if (!(b.blend_radius_m > 0.0f) || !std::isfinite(b.blend_radius_m)) b.blend_radius_m = d.blush.blend_radius_m;
  b.blend_radius_m = std::min(b.blend_radius_m, max_blend_radius_m);
  b.exaggeration = clamp_finite(b.exaggeration, 0.0f, max_exaggeration, d.blush.exaggeration);
  for (BloodState& r : tone.regions) {
    if (!std::isfinite(r.hemoglobin) || !std::isfinite(r.oxygenation)) r = tone.rest;
    r.hemoglobin = std::clamp(r.hemoglobin, 0.0f, max_hemoglobin);
    r.oxygenation = std::clamp(r.oxygenation, 0.0f, 1.0f);
  }
}

// Pores sampled at most this many (a game may ask for more: it gets this many).
inline constexpr std::uint32_t max_emitter_pores = 1u << 16;

// Rates, times and the exponent finite and ≥ 0 (NaN → 0: nothing emitted; the exponent NaN → the
// default), thresholds finite (NaN → 2, "does not respond"), manual drive NaN → -1 (the emotions
// drive), drive 0..1, owed and swept finite ≥ 0, initial velocity finite (NaN → 0), pores capped and the
// pore lists dropped (resampled) when they disagree or name a triangle past `triangle_count`.
inline void sanitize(FluidEmitter& em, std::size_t triangle_count) {
  using sanitize_detail::clamp_finite;
  using sanitize_detail::huge;
  const FluidEmitter d;
  em.rate = clamp_finite(em.rate, 0.0f, huge, 0.0f);
  em.rate_exponent = clamp_finite(em.rate_exponent, 0.0f, huge, d.rate_exponent);
  for (int k = 0; k < 3; ++k) em.initial_velocity[k] = clamp_finite(em.initial_velocity[k], -huge, huge, 0.0f);
  em.lifetime = clamp_finite(em.lifetime, 0.0f, huge, 0.0f);
  em.fade_out = clamp_finite(em.fade_out, 0.0f, huge, 0.0f);
  em.pore_count = std::min(em.pore_count, max_emitter_pores);
  em.bead_pores = std::min(em.bead_pores, max_emitter_pores);
  for (float& t : em.threshold) t = clamp_finite(t, -huge, huge, 2.0f);
  em.rise_time = clamp_finite(em.rise_time, 0.0f, huge, 0.0f);
  em.fall_time = clamp_finite(em.fall_time, 0.0f, huge, 0.0f);
  if (std::isnan(em.manual_drive)) em.manual_drive = -1.0f;
  em.manual_drive = std::clamp(em.manual_drive, -1.0f, 1.0f);
  em.drive = clamp_finite(em.drive, 0.0f, 1.0f, 0.0f);
  em.owed = clamp_finite(em.owed, 0.0f, huge, 0.0f);
  em.swept = clamp_finite(em.swept, 0.0f, huge, 0.0f);
  bool pores_ok =
      em.pore_triangles.size() == em.pore_barycentrics.size() && em.pore_triangles.size() <= max_emitter_pores;
  for (std::size_t i = 0; pores_ok && i < em.pore_triangles.size(); ++i) {
    const glm::vec2 b = em.pore_barycentrics[i];
    pores_ok = em.pore_triangles[i] < triangle_count && std::isfinite(b.x) && std::isfinite(b.y);
  }
  if (!pores_ok) {
    em.pore_triangles.clear();
    em.pore_barycentrics.clear();
    em.bead_volumes.clear();
    em.bead_pairs.clear();
    em.bead_pair_distances.clear();
  }
}

}  // namespace xf
