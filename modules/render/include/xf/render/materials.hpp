#pragma once
// Surface materials. Each primitive of a face is drawn with one of these, chosen from its
// MaterialClass and, where the class is too coarse (the ICT head splits sclera and iris, and has
// helper shells for occlusion shading), from its material name.
//
// Shading (see shaders.cpp): diffuse is energy-normalised wrap lighting with a wider wrap in red
// than in blue, the cheap stand-in for pre-integrated subsurface scattering (light bleeds further
// in red through skin); specular is Torrance–Sparrow (Beckmann distribution, V-cavity masking,
// Schlick Fresnel) with two lobes: the skin's own lobe, sharpened and strengthened by oiliness
// (sebum), and a smooth water lobe weighted by wetness (sweat, tears).
#include <cstdint>
#include <string_view>

#include <glm/glm.hpp>

#include <xf/assets/face_mesh.hpp>

namespace xf::render {

enum class SurfaceKind : std::uint8_t { skin, sclera, iris, teeth, tear_film, lashes, mouth, hidden };
std::string_view surface_kind_name(SurfaceKind kind);

// What a pixel of the ids image shows (its red channel). Brows and lips are painted skin, pupils
// the middle of an iris.
enum class PixelMaterial : std::uint8_t {
  background = 0,
  skin,
  sclera,
  iris,
  pupil,
  teeth,
  mouth_interior,
  lashes,
  brows,
  tear_film,
  lips,
  other
};

struct SurfaceMaterial {
  SurfaceKind kind = SurfaceKind::skin;
  glm::vec3 albedo{0.6f, 0.45f, 0.38f};  // linear RGB (skin uses the per-vertex skin colour when given)
  glm::vec3 wrap{0.0f};                  // per-channel wrap of the diffuse term (0 = Lambert)
  float roughness = 0.4f;                // Beckmann m (RMS slope)
  float specular = 1.0f;                 // scale of the Torrance–Sparrow lobe
  float f0 = 0.028f;                     // normal-incidence Fresnel reflectance (skin: n ≈ 1.4)
  float reflection = 0.0f;               // how much of the sky/ground environment it mirrors
  float opacity = 1.0f;                  // < 1: drawn blended after the opaque surfaces
};

SurfaceMaterial default_material(SurfaceKind kind);
// Which kind a primitive is drawn as: by name first ("iris", "sclera", "occlusion", "blend",
// "gum", "tongue"), then by class.
SurfaceKind surface_kind_for(MaterialClass material_class, std::string_view material_name);
// A loaded primitive's kind: by the part the loader classed it as (eyes, teeth, lashes... on any
// exporter's names, on their own nodes), else as above by its material's name and class.
SurfaceKind surface_kind_for(const FacePrimitive& primitive);

// Skin specular as a function of oiliness (0 dry .. 1 very oily): rougher and dimmer when dry.
struct SkinSpecular {
  float roughness;
  float scale;
};
SkinSpecular skin_specular(float oiliness);

}  // namespace xf::render
