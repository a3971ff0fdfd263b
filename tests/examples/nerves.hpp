// components/nerves.hpp in your game — the README's second worked example, verbatim.
#pragma once
#include <tuple>

struct Nerves {
  float nervous = 0.0f;             // 0 calm .. 1 visibly sweating: how on edge the character looks
  float sweat_for_full_ul = 20.0f;  // µL of sweat on the skin that makes a character fully nervous
};
constexpr auto xf_fields(const Nerves*) { return std::tuple{&Nerves::nervous, &Nerves::sweat_for_full_ul}; }
