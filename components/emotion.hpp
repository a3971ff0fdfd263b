#pragma once
// Emotion: what a character feels and how strongly. Gameplay writes it; the expression, emit and
// blush systems read it. Several emotions may be active at once (blended by intensity).
#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>
#include <tuple>

namespace xf {

enum class EmotionKind : std::uint8_t {
  anger,
  fear,
  happiness,
  sadness,
  surprise,
  disgust,
  contempt,
  embarrassment,  // no FACS prototype of its own; drives the cheek blush
  count
};

inline constexpr std::size_t emotion_count = static_cast<std::size_t>(EmotionKind::count);

constexpr std::string_view emotion_name(EmotionKind k) {
  constexpr std::array<std::string_view, emotion_count> names{"anger",    "fear",    "happiness", "sadness",
                                                              "surprise", "disgust", "contempt",  "embarrassment"};
  return names[static_cast<std::size_t>(k)];
}

struct Emotion {
  // Felt intensity per emotion, 0..1, indexed by EmotionKind. Gameplay sets these; the body's
  // responses (face, sweat, tears, blush) follow with their own lags.
  std::array<float, emotion_count> intensity{};

  [[nodiscard]] float operator[](EmotionKind k) const { return intensity[static_cast<std::size_t>(k)]; }
  float& operator[](EmotionKind k) { return intensity[static_cast<std::size_t>(k)]; }
};

constexpr auto xf_fields(const Emotion*) { return std::tuple{&Emotion::intensity}; }

}  // namespace xf
