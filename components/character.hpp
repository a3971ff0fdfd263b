#pragma once
// Character: the parts spawn_character made for one face, so gameplay can reach them (turn tears
// off, switch the sweat pattern, retune a rate) without searching. Emitters are entities of their
// own (a face may have several), each pointing back at the face.
#include <tuple>

#include <xf/ecs/entity.hpp>

namespace xf {

struct Character {
  Entity sweat{};       // FluidEmitter on the forehead (null if the character was made without)
  Entity tears_left{};  // FluidEmitter at the left eye (the character's own left, +X)
  Entity tears_right{};
};

constexpr auto xf_fields(const Character*) {
  return std::tuple{&Character::sweat, &Character::tears_left, &Character::tears_right};
}

}  // namespace xf
