#pragma once
// components/stamina.hpp in your game — the README's worked example, verbatim.
#include <tuple>

namespace game {

struct Stamina {
  float current = 1.0f;       // 0..1
  float drain_per_s = 0.05f;  // how fast fear tires the character
};
// Listed once: drives the state hash and snapshot/restore.
constexpr auto xf_fields(const Stamina*) { return std::tuple{&Stamina::current, &Stamina::drain_per_s}; }

}  // namespace game
