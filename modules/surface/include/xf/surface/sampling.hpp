#pragma once
// Points on a face's skin, uniform in area over weighted regions (an emitter's pores).
#include <cstdint>
#include <glm/glm.hpp>
#include <span>
#include <string_view>
#include <vector>

#include <xf/assets/face_mesh.hpp>
#include <xf/math/rng.hpp>

namespace xf::surface {

struct WeightedRegion {
  std::string_view name;
  float weight = 1.0f;  // density relative to the other regions
};

// `count` points over the skin triangles of the named regions (a thin region listing no whole
// triangle uses the skin triangles around its vertices), in proportion to area × weight, uniform
// inside a triangle (Turk 1990). False, with the outputs untouched, when the regions hold no skin.
bool sample_skin(const FaceMesh& mesh, const std::vector<glm::vec3>& positions, std::span<const WeightedRegion> regions,
                 std::uint32_t count, Pcg32& rng, std::vector<std::uint32_t>& triangles,
                 std::vector<glm::vec2>& barycentrics);

}  // namespace xf::surface
