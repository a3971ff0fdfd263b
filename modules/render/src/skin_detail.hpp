#pragma once
// Skin detail the renderer derives from the deforming mesh itself, so any head gets it without an
// artist's maps (internal to xf::render):
//  - expression wrinkles: per-triangle strain of the current pose against the rest pose; where the
//    skin is squeezed, lines run across the squeeze direction (see docs/rendering.md);
//  - fold occlusion: how far the vertex sits behind its smoothed neighbourhood (a concavity
//    measure), darkening the folds as they deepen;
//  - the pre-integrated skin scattering table (Penner & Borshukov 2011).
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include <xf/assets/face_mesh.hpp>

#include "face_paint.hpp"

namespace xf::render {

class SkinDetail {
 public:
  SkinDetail(const FaceMesh& mesh, const FacePaint& paint);

  // Per vertex: xyz the rest-space direction the skin is squeezed along (unit), w how deep its
  // lines are (0 none .. 1 a deep frown: the squeeze, scaled by the region's depth); and the fold
  // occlusion (1 open .. 0 deep in a fold).
  void update(std::span<const glm::vec3> positions, std::span<const glm::vec3> normals);
  [[nodiscard]] const std::vector<glm::vec4>& wrinkles() const { return wrinkles_; }
  [[nodiscard]] const std::vector<float>& folds() const { return folds_; }
  // Per vertex the rest-space gradient (1/m) of `wetness` (one value per vertex), smooth across
  // triangles: the slope of a wet trail's film, which the shader tilts the water's surface by.
  const std::vector<glm::vec3>& film_slope(std::span<const float> wetness);
  // Per vertex, fixed: 0 its lines are the fine set, 1 the forehead's wide one (wrinkle_wide).
  [[nodiscard]] const std::vector<float>& wide() const { return wide_; }

 private:
  struct RestTriangle {
    std::array<std::uint32_t, 3> v;
    glm::vec3 u, w;          // orthonormal basis of the rest triangle's plane
    glm::mat2 inverse_rest;  // rest edge matrix (2D) inverted
    float area;
  };
  std::vector<RestTriangle> triangles_;
  std::vector<std::array<std::uint32_t, 2>> edges_;  // unique welded edges, for the smoothing
  std::vector<std::uint32_t> weld_;
  std::vector<float> edge_count_;
  std::vector<glm::vec4> wrinkles_;
  std::vector<float> depth_;  // per vertex: how deep its region's lines may go (wrinkle_depth)
  std::vector<float> wide_;
  std::vector<glm::vec3> film_slope_;
  std::vector<float> film_area_;
  std::vector<float> folds_;
  std::vector<glm::vec3> smooth_a_, smooth_b_;
  std::vector<std::array<float, 7>> tensors_;  // symmetric 3x3 (6) + area
};

// RGB pre-integrated diffuse falloff, size × size texels, row-major: x = N·L mapped to 0..1,
// y = curvature 0 .. max_curvature_per_m. From d'Eon & Luebke's six-Gaussian skin profile.
inline constexpr float preintegrated_max_curvature_per_m = 250.0f;
std::vector<float> preintegrated_skin_table(int size);

// A tileable value-noise texture for the shaders' fine detail (pores, hairs, vessels, fibres):
// size × size RGBA8, `cells` lattice cells per side; B = the noise (0..1), R and G = its x and y
// derivatives (per cell, mapped from −1.5..1.5 to 0..255). One fetch instead of hashing per pixel.
inline constexpr int noise_texture_size = 256;
inline constexpr int noise_texture_cells = 32;
std::vector<std::uint8_t> noise_texture();

}  // namespace xf::render
