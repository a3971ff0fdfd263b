#pragma once
// The three sweating patterns of Basori & Qasim 2014 (§4.2.3), as the forehead regions each sweats
// from: the sides only; the sides and a little of the middle; the whole forehead. One table for the
// sweat emitters (pores are sampled over these regions) and the texture sweat (the renderer's far
// level of detail).
#include <cstdint>
#include <span>
#include <string_view>

#include "xf/assets/face_mesh.hpp"

namespace xf {

enum class SweatPattern : std::uint8_t { sides, sides_middle, forehead };

struct PatternRegion {
  std::string_view name;
  float weight = 1.0f;  // sweat density relative to the sides
};

// The pattern's regions, in the order the emitters sample them.
inline std::span<const PatternRegion> sweat_pattern_regions(SweatPattern pattern) {
  using namespace region_names;
  static constexpr PatternRegion sides[] = {{forehead_left, 1.0f}, {forehead_right, 1.0f}};
  // "A little bit in the middle": a quarter of the sides' density.
  static constexpr PatternRegion sides_middle[] = {
      {forehead_left, 1.0f}, {forehead_right, 1.0f}, {forehead_middle, 0.25f}};
  static constexpr PatternRegion forehead[] = {{forehead_left, 1.0f}, {forehead_middle, 1.0f}, {forehead_right, 1.0f}};
  switch (pattern) {
    case SweatPattern::sides:
      return sides;
    case SweatPattern::sides_middle:
      return sides_middle;
    case SweatPattern::forehead:
      break;
  }
  return forehead;
}

// How much the middle of the forehead sweats relative to the sides (0 when the pattern leaves it dry).
inline float sweat_pattern_middle_weight(SweatPattern pattern) {
  for (const PatternRegion& r : sweat_pattern_regions(pattern))
    if (r.name == region_names::forehead_middle) return r.weight;
  return 0.0f;
}

}  // namespace xf
