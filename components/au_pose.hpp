#pragma once
// AuPose: one character's FACS action-unit pose — per AU and side, the intensity the face shows
// now, where it is heading, and the envelope segment that gets it there. The expression system
// (systems/expression) writes it from the character's Emotion and from AUs set by hand; the AU
// catalogue (modules/facs, xf/facs/catalogue.hpp) gives each slot its code, name and timing.
//
// Slots are indexed `au_slot(au_index, side)` with au_index the catalogue order (0 = AU1 ... see
// xf::facs::catalogue()) and side 0 = the character's left (+X), 1 = right.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <tuple>

namespace xf {

// Number of catalogue entries (AUs, ADs and eye codes); the catalogue static_asserts it.
inline constexpr std::size_t au_catalogue_size = 41;
inline constexpr std::size_t au_slot_count = au_catalogue_size * 2;

constexpr std::size_t au_slot(std::size_t au_index, std::size_t side) { return au_index * 2 + side; }

// One envelope segment per slot: the intensity eases from `from` (at start_ns) to `target` over
// duration_s. Evaluated from elapsed time, never integrated per tick, so any tick rate gives the
// same curve (xf/facs/envelope.hpp).
struct AuChannel {
  float from = 0.0f;
  float target = 0.0f;
  std::int64_t start_ns = 0;  // world time the segment began (clock tick * tick_ns)
  float duration_s = 0.0f;    // onset duration when rising, offset duration when falling
  float value = 0.0f;         // envelope value at the end of the last tick
};

constexpr auto xf_fields(const AuChannel*) {
  return std::tuple{&AuChannel::from, &AuChannel::target, &AuChannel::start_ns, &AuChannel::duration_s,
                    &AuChannel::value};
}

// How AUs set by hand combine with the ones the Emotion asks for.
enum class ManualBlend : std::uint8_t {
  add,      // on top of the emotion: sum, clamped to 1
  max,      // the stronger of the two
  replace,  // a hand-set slot replaces the emotion's value for that slot
};

struct AuPose {
  std::array<AuChannel, au_slot_count> channels{};
  // Final per-slot intensity this tick, 0..1: envelopes + autonomic blink, after the combination
  // rules. This is what drives the rig.
  std::array<float, au_slot_count> intensity{};
  // Hand-set AUs (xf::facs::set_au): value and whether the slot is set.
  std::array<float, au_slot_count> manual{};
  std::array<std::uint8_t, au_slot_count> manual_active{};
  ManualBlend manual_blend = ManualBlend::add;
  bool use_emotion = true;        // false: only hand-set AUs drive the face
  std::string family = "emfacs";  // preset family for Emotion -> AUs ("emfacs", "seed", or a game's)
  float emotion_gain = 1.0f;      // scales every emotion-driven AU target

  // Autonomic blinking (AU45), scheduled from the world RNG.
  bool blink_enabled = true;
  std::int64_t next_blink_ns = -1;   // -1: not scheduled yet
  std::int64_t blink_start_ns = -1;  // start of the current/last blink, -1: none yet
};

constexpr auto xf_fields(const AuPose*) {
  return std::tuple{&AuPose::channels,      &AuPose::intensity,     &AuPose::manual,        &AuPose::manual_active,
                    &AuPose::manual_blend,  &AuPose::use_emotion,   &AuPose::family,        &AuPose::emotion_gain,
                    &AuPose::blink_enabled, &AuPose::next_blink_ns, &AuPose::blink_start_ns};
}

}  // namespace xf
