#pragma once
// Texture-based sweat, the alternative of the extreme-sweating paper (Basori & Qasim 2014, §3.3 and §4.2.4): a sweat
// normal map of beads over the forehead with an alpha mask that is non-zero only in the sweat zone,
// and drops as decals that spawn at the top of the forehead and slide down it.
//
// Everything here is a pure function of its inputs (a seed, the simulation time): the render stage
// changes nothing in the world, and the same time gives the same picture.
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "xf/render/face_frame.hpp"

#include <xf/assets/sweat_pattern.hpp>

namespace xf::render {

// A tileable RGBA8 bead pattern: RGB = tangent-space normal (×0.5+0.5), A = bead coverage.
struct SweatNormalMap {
  int size = 0;
  std::vector<std::uint8_t> rgba;
};
SweatNormalMap make_sweat_normal_map(int size = 256, std::uint32_t seed = 0x5eed5u, int beads = 220);

struct TextureSweat {
  float intensity = 0.0f;                         // 0..1: how much of the zone the bead texture covers
  float drops_per_second = 0.0;                   // sliding decals spawned per second (0: none)
  SweatPattern pattern = SweatPattern::forehead;  // xf/assets/sweat_pattern.hpp
  double time_s = 0.0;                            // simulation time; the decals are a function of it
  std::uint32_t seed = 0x5eed5u;
};

// One sliding drop, in the face's rest-pose planar coordinates (x right = character's left, y up,
// metres): the bead at `head`, a wet trail reaching up to `tail`.
struct SweatDecal {
  glm::vec2 head{0.0f};
  glm::vec2 tail{0.0f};
  float radius = 0.0015f;
  float fade = 1.0f;  // 0..1, drops fade out near the brows
};

inline constexpr int max_sweat_decals = 32;

// The decals alive at `sweat.time_s`: drop k spawns at k / drops_per_second at a seeded x across
// the zone (more at the sides for the side patterns), starts below the hairline and slides down
// at a seeded 3–9 mm/s with a slight stick-slip, fading as it reaches the brows. At most
// max_sweat_decals, newest kept.
std::vector<SweatDecal> sweat_decals(const TextureSweat& sweat, const FaceFrame& frame);

}  // namespace xf::render
