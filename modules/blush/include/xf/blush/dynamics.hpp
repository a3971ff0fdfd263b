#pragma once
// Blush dynamics as pure functions, shared by the blush system and `xf skin --emotion`: which
// emotions act on a face region, the blood state an emotion asks of it, and one exact exponential
// step towards that state.
//
//   emotion        regions (response 1 unless noted)                         effect
//   anger          whole face: forehead, brows 0.8, cheeks, nose, lids 0.5,   flush
//                  lips/chin/jaw 0.7, ears and neck where present
//   happiness      cheeks                                                     flush
//   embarrassment  cheeks, ears 0.6                                           flush
//   sadness        lids, inner eye corners, lid margins, nose                 slight flush
//   fear           every region                                               pallor, γ falls
//   (surround)     the rest of the head's skin (scalp, ears, neck): anger 0.7  flush
// Regions with other names get anger 0.7 and fear 1 (the face-wide effects only).
#include <string_view>

#include <components/emotion.hpp>
#include <components/skin_tone.hpp>

namespace xf {

struct RegionResponse {
  float anger = 0.0f, happiness = 0.0f, embarrassment = 0.0f, sadness = 0.0f, fear = 0.0f;
};

RegionResponse region_response(std::string_view region_name);

// The skin outside every named region; its blood state is kept after the regions' in SkinTone.
inline constexpr std::string_view surround_region = "surround";

// Hemoglobin range the skin table covers: max_hemoglobin (components/skin_tone.hpp); targets are
// kept inside it. The caps on what gameplay may set (max_blend_radius_m, max_exaggeration) are there too.

// The blood state the current emotion asks of a region:
//   flush  = Σ response_e · intensity_e · gain_e   over anger, happiness, embarrassment, sadness
//   pallor = fear_pallor · response_fear · intensity_fear
//   C_h    = rest C_h · (1 + flush) · (1 − pallor)                           (clamped to 0–0.1)
//   γ      = rest γ + (flush_oxygenation − rest γ)(1 − e^−flush) − fear_deoxygenation · response · fear
// Intensities are clamped to 0–1 and NaN counts as 0, so bad gameplay input cannot poison the state.
BloodState blush_target(const Emotion& emotion, const RegionResponse& response, const SkinTone& tone);

// One step of dt seconds towards `target`: x ← target + (x − target) e^(−dt/τ), exact for a target
// held over the step (so any tick length gives the same curve). τ is the onset constant while C_h
// moves away from rest, the decay one while it returns; flush or pallor by the side of rest it is on.
BloodState blush_step(BloodState current, BloodState target, const SkinTone& tone, float dt);

}  // namespace xf
