#pragma once
// FluidEmitter: a source of sweat or tears on one face, its own entity (a face may have several:
// forehead sweat, left tears, right tears). Everything is settable at run time; `drive` and the
// pores are state (hashed, snapshotted).
//
// Arousal (docs/design.md, "What each emotion does to the body"): the target drive is the strongest of
// max(0, (I_e − threshold_e) / (1 − threshold_e)) over the emotions (defaults: fear ≥ 0.6 and anger
// ≥ 0.9 sweat; sadness ≥ 0.5 and happiness ≥ 0.9 tears); `drive` follows it with first-order lags,
// `rise_time` when it grows (sweat and tears take seconds to come) and `fall_time` when it falls
// (tears keep running for a while after the crying stops). The particle rate is
// rate × drive^rate_exponent, so it comes "more and faster as it rises".
//
// Default rates. Physiology: resting tear secretion is about 1–2 µL/min per eye (Mishima et al.
// 1966: ~1.2 µL/min) and is drained by the puncta, so it never overflows; crying multiplies the
// secretion (reflex/emotional tearing is many times basal) and the lacrimal lake (~7–10 µL) spills
// over. Emotional sweating on the forehead runs at roughly 0.1–1 mg/cm²/min (≈ 0.1–1 µL/s over a
// 60 cm² forehead). A 1 mm particle is 1 µL (see FluidSettings), so at those rates a face would show
// a drop every few seconds; the defaults are dramatised for games — sweat 90 µL/s at full drive (the
// bead field holds up to 3 µL a pore before a bead runs: at 30 µL/s nothing ran in the first 20 s),
// tears 6 µL/s per eye at full crying (≈ 360 µL/min: far above physiology, visible at once) — and a
// game wanting physiological figures sets `rate` to them.
#include <algorithm>
#include <array>
#include <cstdint>
#include <glm/glm.hpp>
#include <string>
#include <tuple>
#include <vector>

#include <components/emotion.hpp>
#include <xf/assets/sweat_pattern.hpp>
#include <xf/ecs/entity.hpp>

namespace xf {

enum class FluidKind : std::uint8_t { sweat, tears };
enum class FaceSide : std::uint8_t { left, right };  // the character's own left (+X)
enum class EmitMode : std::uint8_t {
  surface,   // drops form on the skin and run along it
  dropping,  // "dropping sweat": particles fall from the region without the surface
  beads,     // sweat: beads grow at the pores and merge; a bead holding a particle's volume runs (xf::beads)
};

struct FluidEmitter {
  Entity face{};  // the Face entity it emits on
  FluidKind kind = FluidKind::sweat;
  SweatPattern pattern = SweatPattern::forehead;  // sweat
  FaceSide side = FaceSide::left;                 // tears: which eye
  std::string region;                             // non-empty: emit over this region instead of the default
  EmitMode mode = EmitMode::surface;

  float rate = 30.0f;                // µL/s at full drive (see above)
  float rate_exponent = 1.5f;        // rate × drive^exponent
  glm::vec3 initial_velocity{0.0f};  // face space, m/s, added to every new particle
  float lifetime = 30.0f;            // s a particle lives at most
  float fade_out = 2.0f;             // s of fading at the end of its life (particle_opacity)
  std::uint32_t pore_count = 48;     // sweat: pores sampled over the region's area
  std::uint32_t bead_pores = 1800;   // sweat in bead mode: pores (one bead each) over the region

  std::array<float, emotion_count> threshold{};  // per EmotionKind; >= 1 means "does not respond"
  float rise_time = 3.0f;                        // s, lag while the drive grows
  float fall_time = 8.0f;                        // s, lag while it falls
  float manual_drive = -1.0f;                    // >= 0: use this target instead of the emotions (tools, tests)

  // State.
  float drive = 0.0f;  // 0..1, lagged arousal
  float owed =
      0.0f;  // particles owed (fraction carried between ticks); bead mode, far: µL secreted since the last step
  float swept = 0.0f;  // bead mode: µL of beads the drops took up, not yet a whole particle (xf::beads::sweep)
  std::uint64_t emitted = 0;
  std::vector<std::uint32_t> pore_triangles;  // sampled on first use (deterministic, world RNG)
  std::vector<glm::vec2> pore_barycentrics;
  std::vector<float> bead_volumes;                       // bead mode: m³ of sweat on each pore
  std::vector<std::array<std::uint32_t, 2>> bead_pairs;  // bead mode: pores close enough to coalesce
  std::vector<float> bead_pair_distances;                // bead mode: each pair's distance at rest (m)
};

constexpr auto xf_fields(const FluidEmitter*) {
  return std::tuple{&FluidEmitter::face,
                    &FluidEmitter::kind,
                    &FluidEmitter::pattern,
                    &FluidEmitter::side,
                    &FluidEmitter::region,
                    &FluidEmitter::mode,
                    &FluidEmitter::rate,
                    &FluidEmitter::rate_exponent,
                    &FluidEmitter::initial_velocity,
                    &FluidEmitter::lifetime,
                    &FluidEmitter::fade_out,
                    &FluidEmitter::pore_count,
                    &FluidEmitter::bead_pores,
                    &FluidEmitter::bead_volumes,
                    &FluidEmitter::bead_pairs,
                    &FluidEmitter::bead_pair_distances,
                    &FluidEmitter::threshold,
                    &FluidEmitter::rise_time,
                    &FluidEmitter::fall_time,
                    &FluidEmitter::manual_drive,
                    &FluidEmitter::drive,
                    &FluidEmitter::owed,
                    &FluidEmitter::swept,
                    &FluidEmitter::emitted,
                    &FluidEmitter::pore_triangles,
                    &FluidEmitter::pore_barycentrics};
}

// The emotion thresholds at which sweat and tears start (docs/design.md's emotion table): the one
// table the emitters, the texture sweat, the tear film and the eyes all read.
using EmotionThresholds = std::array<float, emotion_count>;  // >= 1: does not respond
constexpr EmotionThresholds sweat_thresholds() {
  EmotionThresholds t{};
  t.fill(2.0f);
  t[static_cast<std::size_t>(EmotionKind::fear)] = 0.6f;
  t[static_cast<std::size_t>(EmotionKind::anger)] = 0.9f;
  return t;
}
constexpr EmotionThresholds tear_thresholds() {
  EmotionThresholds t{};
  t.fill(2.0f);
  t[static_cast<std::size_t>(EmotionKind::sadness)] = 0.5f;
  t[static_cast<std::size_t>(EmotionKind::happiness)] = 0.9f;
  return t;
}

// The drive an emotion asks above thresholds: max over emotions of (I − thr) / (1 − thr), 0..1;
// intensities clamped to 0..1, NaN counts as 0.
inline float emotion_drive(const EmotionThresholds& threshold, const Emotion& emotion) {
  float drive = 0.0f;
  for (std::size_t k = 0; k < emotion_count; ++k) {
    const float thr = threshold[k];
    const float intensity = emotion.intensity[k];
    if (!(thr < 1.0f) || !(intensity > thr)) continue;
    drive = std::max(drive, (std::min(intensity, 1.0f) - thr) / (1.0f - thr));
  }
  return drive;
}

// Defaults per kind (thresholds, lags, rates).
inline FluidEmitter make_sweat_emitter(Entity face, SweatPattern pattern = SweatPattern::forehead) {
  FluidEmitter e;
  e.face = face;
  e.kind = FluidKind::sweat;
  e.pattern = pattern;
  e.threshold = sweat_thresholds();
  e.rate = 90.0f;
  e.rise_time = 4.0f;
  e.fall_time = 12.0f;
  e.lifetime = 40.0f;
  return e;
}

inline FluidEmitter make_tear_emitter(Entity face, FaceSide side) {
  FluidEmitter e;
  e.face = face;
  e.kind = FluidKind::tears;
  e.side = side;
  e.threshold = tear_thresholds();
  e.rate = 10.0f;  // µL/s per eye at full drive: crying overflows the lid (rest secretion is ~1–2 µL/min)
  e.rise_time = 2.0f;
  e.fall_time = 6.0f;
  e.lifetime = 30.0f;
  return e;
}

}  // namespace xf
