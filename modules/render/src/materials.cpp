#include "xf/render/materials.hpp"

#include <algorithm>
#include <cctype>
#include <string>

namespace xf::render {

std::string_view surface_kind_name(SurfaceKind kind) {
  switch (kind) {
    case SurfaceKind::skin:
      return "skin";
    case SurfaceKind::sclera:
      return "sclera";
    case SurfaceKind::iris:
      return "iris";
    case SurfaceKind::teeth:
      return "teeth";
    case SurfaceKind::tear_film:
      return "tear_film";
    case SurfaceKind::lashes:
      return "lashes";
    case SurfaceKind::mouth:
      return "mouth";
    case SurfaceKind::hidden:
      return "hidden";
  }
  return "skin";
}

SurfaceMaterial default_material(SurfaceKind kind) {
  SurfaceMaterial m;
  m.kind = kind;
  switch (kind) {
    case SurfaceKind::skin:
      // Albedo of light skin when no skin model feeds the renderer; red scatters furthest.
      m.albedo = {0.50f, 0.31f, 0.23f};
      m.wrap = {0.45f, 0.22f, 0.15f};
      m.roughness = 0.35f;
      m.f0 = 0.028f;
      break;
    case SurfaceKind::sclera:
      // The eye is always wet: a smooth, mirror-like coat over a white, slightly pink sclera.
      m.albedo = {0.78f, 0.72f, 0.68f};
      m.wrap = {0.25f, 0.2f, 0.2f};
      m.roughness = 0.08f;
      m.f0 = 0.025f;
      m.reflection = 0.6f;
      break;
    case SurfaceKind::iris:
      // The iris layer under the cornea: painted in the shader (iris, pupil, limbus); the cornea
      // drawn over it carries the reflections.
      m.albedo = {0.20f, 0.11f, 0.05f};
      m.roughness = 0.35f;
      m.specular = 0.2f;
      m.f0 = 0.025f;
      m.reflection = 0.0f;
      break;
    case SurfaceKind::teeth:
      m.albedo = {0.80f, 0.76f, 0.66f};
      m.wrap = {0.2f, 0.2f, 0.2f};
      m.roughness = 0.25f;
      m.f0 = 0.04f;
      break;
    case SurfaceKind::tear_film:
      // The lacrimal fluid along the lid margin: nearly clear water, glossy, thicker when crying.
      m.albedo = {0.0f, 0.0f, 0.0f};
      m.roughness = 0.06f;
      m.f0 = 0.02f;
      m.reflection = 0.7f;
      m.opacity = 0.05f;  // clear: it should gloss the lid margin, not darken it
      break;
    case SurfaceKind::lashes:
      m.albedo = {0.025f, 0.02f, 0.018f};
      m.roughness = 0.5f;
      m.specular = 0.3f;
      m.f0 = 0.046f;
      m.opacity = 0.45f;
      break;
    case SurfaceKind::mouth:
      m.albedo = {0.40f, 0.07f, 0.08f};
      m.wrap = {0.4f, 0.2f, 0.2f};
      m.roughness = 0.2f;
      m.f0 = 0.028f;
      break;
    case SurfaceKind::hidden:
      m.opacity = 0.0f;
      break;
  }
  return m;
}

SurfaceKind surface_kind_for(MaterialClass material_class, std::string_view material_name) {
  std::string name(material_name);
  std::transform(name.begin(), name.end(), name.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  const auto has = [&](std::string_view s) { return name.find(s) != std::string::npos; };
  // The ICT head's EyeOcclusion / EyeBlend are shells meant for screen-space shading tricks; drawn
  // opaque they would hide the eyes, so they are not drawn.
  if (has("occlusion") || has("eyeblend") || has("eye_blend")) return SurfaceKind::hidden;
  if (has("iris") || has("cornea") || has("pupil")) return SurfaceKind::iris;
  if (has("sclera")) return SurfaceKind::sclera;
  if (has("gum") || has("tongue") || has("mouth")) return SurfaceKind::mouth;
  switch (material_class) {
    case MaterialClass::skin:
      return SurfaceKind::skin;
    case MaterialClass::eye:
      return SurfaceKind::sclera;
    case MaterialClass::teeth:
      return SurfaceKind::teeth;
    case MaterialClass::lacrimal_fluid:
      return SurfaceKind::tear_film;
    case MaterialClass::lashes:
      return SurfaceKind::lashes;
    case MaterialClass::other:
      return SurfaceKind::mouth;
  }
  return SurfaceKind::skin;
}

SurfaceKind surface_kind_for(const FacePrimitive& primitive) {
  switch (primitive.part) {
    case FacePart::eye_overlay:
      return SurfaceKind::hidden;
    case FacePart::iris:
    case FacePart::cornea:
    case FacePart::pupil:
      return SurfaceKind::iris;
    case FacePart::eyeball:  // a whole eye: its own coordinates paint the iris and pupil on it
    case FacePart::sclera:
      return SurfaceKind::sclera;
    case FacePart::teeth:
      return SurfaceKind::teeth;
    case FacePart::tongue:
    case FacePart::mouth:
      return SurfaceKind::mouth;
    case FacePart::lacrimal_fluid:
      return SurfaceKind::tear_film;
    case FacePart::lashes:
    case FacePart::brows:
      return SurfaceKind::lashes;
    case FacePart::skin:
    case FacePart::unknown:
    case FacePart::other:
      break;
  }
  return surface_kind_for(primitive.material, primitive.material_name);
}

SkinSpecular skin_specular(float oiliness) {
  const float o = std::clamp(oiliness, 0.0f, 1.0f);
  // Dry skin: m ≈ 0.45 (Weyrich et al. 2006 measured Torrance–Sparrow m of 0.3–0.5 across faces);
  // sebum smooths the surface towards m ≈ 0.2 and raises the lobe.
  return {0.45f - 0.25f * o, 0.45f + 0.75f * o};
}

}  // namespace xf::render
