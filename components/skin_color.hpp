#pragma once
// SkinColor: the blush system's per-vertex output for the renderer — the skin's diffuse colour
// (linear sRGB, from the spectral model's lookup table) and the blood it came from, one entry per
// vertex of the character's face mesh. Derived every tick from SkinTone and the mesh, so it is
// registered transient (not hashed, not snapshotted).
#include <cstdint>
#include <glm/glm.hpp>
#include <tuple>
#include <vector>

namespace xf {

struct SkinColor {
  std::vector<glm::vec3> linear_rgb;  // per vertex, linear sRGB (0–1)
  std::vector<glm::vec2> blood;       // per vertex (C_h, γ)
  float oiliness = 0.3f;              // copied from SkinTone for the specular term
  std::uint64_t revision = 0;         // bumped whenever the colours are rewritten
  // What the colours were shaded from: the regions' blood, the melanin and the exaggeration then
  // (the blush stage shades again only when one of them has moved).
  std::vector<glm::vec2> shaded_regions;
  glm::vec3 shaded_pigment{-1.0f};  // melanin, eumelanin ratio, exaggeration
};
constexpr auto xf_fields(const SkinColor*) {
  return std::tuple{&SkinColor::linear_rgb, &SkinColor::blood, &SkinColor::oiliness, &SkinColor::revision};
}

}  // namespace xf
