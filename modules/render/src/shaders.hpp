#pragma once
// GLSL 3.30 core sources of the renderer's programs (internal to xf::render).
#include <string>

namespace xf::render::shaders {
// The face program comes in three specialisations (one source, #if'd): skin (wrinkles, pores,
// brows, lips, sweat, pre-integrated scattering), eyes (sclera, iris, pupil, cornea) and the rest
// (teeth, mouth, lashes, tear film). Each carries only its own code and varyings. `textured` adds
// the head's own base-colour, normal and occlusion maps over TEXCOORD_0 (skin and the rest only;
// the eyes keep their painted iris and pupil): heads without textures never run that code.
enum class FaceFamily { skin, eye, other };
inline constexpr const char* face_family_names[] = {"face (skin)", "face (eyes)", "face (other)"};
inline constexpr const char* textured_face_family_names[] = {"face (skin, textured)", "face (eyes, textured)",
                                                             "face (other, textured)"};
std::string face_vertex(bool textured = false);
std::string face_fragment(FaceFamily family, bool textured = false);
extern const char* const droplet_vertex;
extern const char* const droplet_fragment;
extern const char* const post_vertex;
extern const char* const post_fragment;
inline constexpr int max_decals = 32;
}  // namespace xf::render::shaders
