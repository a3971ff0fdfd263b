#include "shaders.hpp"

namespace xf::render::shaders {

// Shared by the face and droplet programs: Torrance–Sparrow specular (Torrance & Sparrow 1967 as
// used for skin by Weyrich et al. 2006): Beckmann facet distribution D, the V-cavity masking term G,
// Schlick's Fresnel F; f = D G F / (4 (n·l)(n·v)). Multiplied by π so that it shares units with the
// diffuse term written as albedo × E × (n·l). And the sky/ground environment for reflections.
#define XF_GLSL_COMMON                                                                                  \
  "const float PI = 3.14159265358979;\n"                                                                \
  "uniform vec3 u_sky;\n"                                                                               \
  "uniform vec3 u_ground;\n"                                                                            \
  "uniform vec3 u_light_dir[3];\n"                                                                      \
  "uniform vec3 u_light_radiance[3];\n"                                                                 \
  "float schlick(float f0, float c) { float k = 1.0 - clamp(c, 0.0, 1.0); return f0 + (1.0 - f0) * k * k * k * k * k; }\n" \
  "float torrance_sparrow(vec3 n, vec3 v, vec3 l, float m, float f0) {\n"                               \
  "  float nl = dot(n, l); float nv = dot(n, v);\n"                                                     \
  "  if (nl <= 0.0 || nv <= 0.0) return 0.0;\n"                                                         \
  "  vec3 h = normalize(l + v);\n"                                                                      \
  "  float nh = max(dot(n, h), 1e-4); float vh = max(dot(v, h), 1e-4);\n"                               \
  "  float nh2 = nh * nh; float m2 = m * m;\n"                                                          \
  "  float d = exp((nh2 - 1.0) / (m2 * nh2)) / (PI * m2 * nh2 * nh2);\n"                               \
  "  float g = min(1.0, min(2.0 * nh * nv / vh, 2.0 * nh * nl / vh));\n"                                \
  "  return PI * d * g * schlick(f0, vh) / (4.0 * nl * nv) * nl;\n"                                     \
  "}\n"                                                                                                 \
  "vec3 environment(vec3 dir) {\n"                                                                      \
  "  float t = clamp(dir.y * 0.5 + 0.5, 0.0, 1.0);\n"                                                   \
  "  vec3 c = mix(u_ground, u_sky, smoothstep(0.3, 0.7, t));\n"                                         \
  "  for (int i = 0; i < 3; ++i) c += u_light_radiance[i] * 0.35 * smoothstep(0.93, 0.99, dot(dir, u_light_dir[i]));\n" \
  "  return c;\n"                                                                                       \
  "}\n"

const char* const face_vertex = R"(#version 330 core
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec3 a_base_albedo;
layout(location = 3) in vec3 a_skin_albedo;
layout(location = 4) in float a_wetness;
layout(location = 5) in vec2 a_sweat_uv;
layout(location = 6) in float a_sweat_zone;
uniform mat4 u_model;
uniform mat3 u_normal_matrix;
uniform mat4 u_view_proj;
uniform float u_inflate;  // metres along the normal (the tear film thickens when crying)
out vec3 v_world;
out vec3 v_normal;
out vec3 v_albedo;
out vec3 v_skin;
out float v_wetness;
out vec2 v_sweat_uv;
out float v_sweat_zone;
void main() {
  vec4 world = u_model * vec4(a_position + a_normal * u_inflate, 1.0);
  v_world = world.xyz;
  v_normal = u_normal_matrix * a_normal;
  v_albedo = a_base_albedo;
  v_skin = a_skin_albedo;
  v_wetness = a_wetness;
  v_sweat_uv = a_sweat_uv;
  v_sweat_zone = a_sweat_zone;
  gl_Position = u_view_proj * world;
}
)";

const char* const face_fragment = "#version 330 core\n" XF_GLSL_COMMON R"(
in vec3 v_world;
in vec3 v_normal;
in vec3 v_albedo;
in vec3 v_skin;
in float v_wetness;
in vec2 v_sweat_uv;
in float v_sweat_zone;
uniform vec3 u_eye;
uniform int u_kind;             // SurfaceKind: 0 skin, 4 tear film, others opaque non-skin
uniform bool u_has_skin_albedo;
uniform vec3 u_wrap;
uniform float u_roughness;
uniform float u_specular;
uniform float u_f0;
uniform float u_reflection;
uniform float u_opacity;
uniform vec3 u_face_x;          // the face's +X axis in world space (tangent of the sweat map)
uniform float u_sweat_intensity;
uniform float u_sweat_middle;
uniform vec2 u_sweat_centre;    // x of the face's midline, forehead half width
uniform float u_sweat_tile;     // metres per repeat of the bead map
uniform sampler2D u_sweat_map;
uniform int u_decal_count;
uniform vec4 u_decals[32];      // head.xy, tail y, radius
uniform float u_decal_fade[32];
out vec4 o_colour;

const float WATER_F0 = 0.02;     // water, n = 1.33
const float WATER_M = 0.10;      // a water film on skin is smooth, but the skin under it is not flat

void main() {
  if (u_kind == 1 && v_sweat_zone > 0.5) discard;  // the clear cornea in front of the iris
  vec3 n = normalize(v_normal);
  if (!gl_FrontFacing) n = -n;
  vec3 v = normalize(u_eye - v_world);
  vec3 albedo = (u_kind == 0 && u_has_skin_albedo) ? v_skin : v_albedo;
  float wet = clamp(v_wetness, 0.0, 1.0);
  vec3 n_water = n;

  // Texture-based sweat (seed 001): the bead normal map, masked to the sweat zone and pattern,
  // then the sliding drop decals with their wet trails. Only on skin.
  if (u_kind == 0 && v_sweat_zone > 0.0 && (u_sweat_intensity > 0.0 || u_decal_count > 0)) {
    vec3 t_axis = normalize(u_face_x - n * dot(n, u_face_x));
    vec3 b_axis = cross(n, t_axis);
    float xn = abs(v_sweat_uv.x - u_sweat_centre.x) / max(u_sweat_centre.y, 1e-3);
    float pattern = mix(u_sweat_middle, 1.0, smoothstep(0.2, 0.6, xn));
    float zone = v_sweat_zone * pattern;
    if (u_sweat_intensity > 0.0) {
      vec4 tex = texture(u_sweat_map, v_sweat_uv / u_sweat_tile);
      float amount = clamp(u_sweat_intensity, 0.0, 1.0);
      float bead = zone * clamp(tex.a * (0.6 + amount), 0.0, 1.0) * amount;
      vec3 tn = tex.xyz * 2.0 - 1.0;
      n_water = normalize(n + (tn.x * t_axis + tn.y * b_axis) * bead * 2.5);
      wet = max(wet, max(bead, zone * amount * 0.3));
    }
    for (int i = 0; i < u_decal_count; ++i) {
      vec4 d = u_decals[i];
      vec2 p = v_sweat_uv - d.xy;
      float r = d.w;
      vec2 q = vec2(p.x, p.y < 0.0 ? p.y / 1.3 : p.y) / r;  // drops sag: longer below their centre
      float q2 = dot(q, q);
      float fade = u_decal_fade[i] * zone;
      if (q2 < 1.0) {
        vec3 cap = vec3(q, sqrt(1.0 - q2) * 0.5);
        n_water = normalize(mix(n_water, normalize(cap.x * t_axis + cap.y * b_axis + cap.z * n), fade));
        wet = max(wet, fade);
      }
      float len = d.z - d.y;
      float w = r * 0.45;
      if (p.y > 0.0 && p.y < len && abs(p.x) < w)
        wet = max(wet, fade * 0.75 * (1.0 - p.y / len) * (1.0 - abs(p.x) / w));
    }
  }

  // Wet skin looks darker: light trapped by total internal reflection in the film is absorbed.
  vec3 diffuse_albedo = albedo * (1.0 - 0.12 * wet);
  float hemi = n.y * 0.5 + 0.5;
  vec3 colour = diffuse_albedo * mix(u_ground, u_sky, hemi);
  float skin_lobe = u_specular * (1.0 - 0.6 * wet);  // the water film covers the skin's own lobe
  for (int i = 0; i < 3; ++i) {
    vec3 l = u_light_dir[i];
    vec3 e = u_light_radiance[i];
    // Energy-normalised wrap lighting, wider in red: a cheap pre-integrated subsurface look.
    vec3 wrapped = clamp((dot(n, l) + u_wrap) / ((1.0 + u_wrap) * (1.0 + u_wrap)), 0.0, 1.0);
    colour += diffuse_albedo * wrapped * e;
    colour += e * skin_lobe * torrance_sparrow(n, v, l, u_roughness, u_f0);
    colour += e * wet * torrance_sparrow(n_water, v, l, WATER_M, WATER_F0);
  }
  vec3 r = reflect(-v, n_water);
  float nv = max(dot(n_water, v), 0.0);
  float mirror = u_reflection + 0.8 * wet;
  colour += environment(r) * schlick(max(u_f0, WATER_F0), nv) * mirror;

  if (u_kind == 4) {
    // Tear film: premultiplied, mostly clear water; more opaque at grazing angles (Fresnel).
    float alpha = clamp(u_opacity + (1.0 - u_opacity) * schlick(WATER_F0, nv), 0.0, 1.0);
    o_colour = vec4(colour, alpha);
  } else {
    // Lashes are cards without a strand texture here: drawn see-through, they read as a fringe.
    o_colour = vec4(colour * u_opacity, u_opacity);
  }
}
)";

const char* const droplet_vertex = R"(#version 330 core
layout(location = 0) in vec2 a_corner;
layout(location = 1) in vec4 a_sphere;  // centre (world), radius
uniform mat4 u_view;
uniform mat4 u_proj;
out vec3 v_view_pos;
flat out vec3 v_centre;
flat out float v_radius;
void main() {
  vec3 c = (u_view * vec4(a_sphere.xyz, 1.0)).xyz;
  // The billboard is a little larger than the sphere so perspective never clips its silhouette,
  // and sits in front of it so it is not depth-culled before the fragment shader moves depth.
  vec3 p = c + vec3(a_corner * a_sphere.w * 1.3, a_sphere.w);
  v_view_pos = p;
  v_centre = c;
  v_radius = a_sphere.w;
  gl_Position = u_proj * vec4(p, 1.0);
}
)";

const char* const droplet_fragment = "#version 330 core\n" XF_GLSL_COMMON R"(
in vec3 v_view_pos;
flat in vec3 v_centre;
flat in float v_radius;
uniform mat4 u_proj;
uniform mat3 u_view_to_world;
uniform sampler2D u_scene;      // resolved copy of the opaque frame (linear, premultiplied alpha)
uniform vec2 u_viewport;
uniform vec3 u_bg_top;          // linear background, as the post pass composites it
uniform vec3 u_bg_bottom;
out vec4 o_colour;
void main() {
  // Exact ray–sphere hit from the eye (view space origin): a sphere impostor.
  vec3 d = normalize(v_view_pos);
  float b = dot(d, v_centre);
  float disc = b * b - dot(v_centre, v_centre) + v_radius * v_radius;
  if (disc < 0.0) discard;
  float t = b - sqrt(disc);
  vec3 hit = d * t;
  vec3 n_view = (hit - v_centre) / v_radius;
  vec4 clip = u_proj * vec4(hit, 1.0);
  gl_FragDepth = clamp(clip.z / clip.w * 0.5 + 0.5, 0.0, 1.0);

  vec3 n = normalize(u_view_to_world * n_view);
  vec3 v = normalize(u_view_to_world * -d);
  float nv = max(dot(n, v), 0.0);
  // A bead is a lens: the skin behind it is seen shrunk and flipped; sample the scene copy at the
  // centre, offset against the normal by the drop's projected radius.
  float projected = v_radius * u_proj[1][1] / max(-v_centre.z, 1e-4) * 0.5;
  vec2 uv = gl_FragCoord.xy / u_viewport - n_view.xy * projected * 0.8;
  vec4 behind = texture(u_scene, clamp(uv, vec2(0.0), vec2(1.0)));
  vec3 background = mix(u_bg_bottom, u_bg_top, clamp(uv.y, 0.0, 1.0));
  vec3 refracted = (behind.rgb + (1.0 - behind.a) * background) * vec3(0.95, 0.97, 1.0);
  refracted *= mix(0.7, 1.0, nv * nv);  // the rim of a bead looks dark (light leaves sideways)
  float fresnel = schlick(0.02, nv);
  vec3 colour = mix(refracted, environment(reflect(-v, n)), fresnel);
  for (int i = 0; i < 3; ++i) colour += u_light_radiance[i] * torrance_sparrow(n, v, u_light_dir[i], 0.12, 0.02);
  o_colour = vec4(colour, 1.0);
}
)";

// Fullscreen triangle, no vertex buffer.
const char* const post_vertex = R"(#version 330 core
out vec2 v_uv;
void main() {
  vec2 p = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2));
  v_uv = p;
  gl_Position = vec4(p * 2.0 - 1.0, 0.0, 1.0);
}
)";

// Exposure, background under the (premultiplied) frame, then the exact sRGB transfer function:
// lighting is computed in linear light, stored in half floats, and encoded once here.
const char* const post_fragment = R"(#version 330 core
in vec2 v_uv;
uniform sampler2D u_frame;
uniform float u_exposure;
uniform vec3 u_bg_top;
uniform vec3 u_bg_bottom;
out vec4 o_colour;
vec3 srgb_encode(vec3 c) {
  c = clamp(c, 0.0, 1.0);
  return mix(c * 12.92, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, step(vec3(0.0031308), c));
}
void main() {
  vec4 f = texelFetch(u_frame, ivec2(gl_FragCoord.xy), 0);
  vec3 background = mix(u_bg_bottom, u_bg_top, v_uv.y);
  vec3 linear = f.rgb * u_exposure + (1.0 - clamp(f.a, 0.0, 1.0)) * background;
  o_colour = vec4(srgb_encode(linear), clamp(f.a, 0.0, 1.0));
}
)";

}  // namespace xf::render::shaders
