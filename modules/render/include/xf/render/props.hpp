#pragma once
// Props: the simple geometry of a scene around the faces — a floor, walls, a table, chairs, bodies
// under the heads — drawn by the renderer in the same opaque MSAA pass as the faces (and into the
// ids image as PixelMaterial "other"). No artist assets: each prop is a unit box, cylinder or
// sphere placed by a matrix, with a flat albedo and an optional procedural pattern, lit by the
// frame's light rig (world-space directional lights and the sky/ground ambient) and by one warm
// point lamp with inverse-square falloff.
#include <cstdint>

#include <glm/glm.hpp>

namespace xf::render {

enum class PropShape : std::uint8_t {
  box,       // [-0.5, 0.5]³
  cylinder,  // radius 0.5 round +Y, y in [-0.5, 0.5], capped
  sphere,    // radius 0.5
};

enum class PropPattern : std::uint8_t {
  none,
  planks,   // wooden floor boards along world X (0.18 m wide), grain and seams
  plaster,  // a wall: soft blotches
  wood,     // furniture: fine grain along the prop's own X
  cloth,    // a woven texture (clothes)
};

struct Prop {
  PropShape shape = PropShape::box;
  glm::mat4 transform{1.0f};  // unit shape to world
  glm::vec3 albedo{0.5f};     // linear RGB
  glm::vec3 emission{0.0f};   // linear RGB radiance (a lamp's shade, a candle)
  PropPattern pattern = PropPattern::none;
  float roughness = 0.6f;  // 0 glossy .. 1 matte (the specular lobe's width)
};

struct PropLamp {
  glm::vec3 position{0.0f, 1.0f, 0.0f};  // world, metres
  glm::vec3 radiance{0.0f};              // linear RGB intensity at 1 m (0 = off)
};

}  // namespace xf::render
