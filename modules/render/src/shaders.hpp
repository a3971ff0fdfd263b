#pragma once
// GLSL 3.30 core sources of the renderer's programs (internal to xf::render).
namespace xf::render::shaders {
extern const char* const face_vertex;
extern const char* const face_fragment;
extern const char* const droplet_vertex;
extern const char* const droplet_fragment;
extern const char* const post_vertex;
extern const char* const post_fragment;
inline constexpr int max_decals = 32;
}  // namespace xf::render::shaders
