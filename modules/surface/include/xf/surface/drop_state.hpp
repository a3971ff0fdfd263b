#pragma once
// Where a drop is (on the skin or falling) and what happened to it: the state the on-skin step and
// constraint (xf/surface/drops.hpp) keep per drop. Header only, no dependencies.
#include <cstdint>

namespace xf::surface {

enum class DropState : std::uint8_t {
  attached,   // on the skin and held there (beading: adhesion and friction win)
  sliding,    // on the skin and running along it
  free_fall,  // off the skin: detached, dripped, or emitted falling
};

namespace drop_flag {
inline constexpr std::uint8_t ever_inside = 1u;  // was once found below the skin (a bug if ever set)
inline constexpr std::uint8_t dropping = 2u;     // emitted falling ("dropping" sweat); cleared when it lands
inline constexpr std::uint8_t absorbed = 4u;     // hit the eyeball, tear film, lashes, teeth or mouth
}  // namespace drop_flag

}  // namespace xf::surface
