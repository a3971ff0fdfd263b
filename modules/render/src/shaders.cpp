#include "shaders.hpp"

namespace xf::render::shaders {

// Shared by the face and droplet programs: Torrance–Sparrow specular (Torrance & Sparrow 1967 as
// used for skin by Weyrich et al. 2006): Beckmann facet distribution D, the V-cavity masking term G,
// Schlick's Fresnel F; f = D G F / (4 (n·l)(n·v)). Multiplied by π so that it shares units with the
// diffuse term written as albedo × E × (n·l). And the sky/ground environment for reflections.
#define XF_GLSL_COMMON                                                                                               \
  "const float PI = 3.14159265358979;\n"                                                                             \
  "uniform vec3 u_sky;\n"                                                                                            \
  "uniform vec3 u_ground;\n"                                                                                         \
  "uniform vec3 u_light_dir[3];\n"                                                                                   \
  "uniform vec3 u_light_radiance[3];\n"                                                                              \
  "float schlick(float f0, float c) { float k = 1.0 - clamp(c, 0.0, 1.0); return f0 + (1.0 - f0) * k * k * k * k * " \
  "k; }\n"                                                                                                           \
  "float torrance_sparrow(vec3 n, vec3 v, vec3 l, float m, float f0) {\n"                                            \
  "  float nl = dot(n, l); float nv = dot(n, v);\n"                                                                  \
  "  if (nl <= 0.0 || nv <= 0.0) return 0.0;\n"                                                                      \
  "  vec3 h = normalize(l + v);\n"                                                                                   \
  "  float nh = max(dot(n, h), 1e-4); float vh = max(dot(v, h), 1e-4);\n"                                            \
  "  float nh2 = nh * nh; float m2 = m * m;\n"                                                                       \
  "  float d = exp((nh2 - 1.0) / (m2 * nh2)) / (PI * m2 * nh2 * nh2);\n"                                             \
  "  float g = min(1.0, min(2.0 * nh * nv / vh, 2.0 * nh * nl / vh));\n"                                             \
  "  return PI * d * g * schlick(f0, vh) / (4.0 * nl * nv) * nl;\n"                                                  \
  "}\n"                                                                                                              \
  "vec3 environment(vec3 dir) {\n"                                                                                   \
  "  float t = clamp(dir.y * 0.5 + 0.5, 0.0, 1.0);\n"                                                                \
  "  vec3 c = mix(u_ground, u_sky, smoothstep(0.3, 0.7, t));\n"                                                      \
  "  for (int i = 0; i < 3; ++i) c += u_light_radiance[i] * 0.35 * smoothstep(0.93, 0.99, dot(dir, "                 \
  "u_light_dir[i]));\n"                                                                                              \
  "  return c;\n"                                                                                                    \
  "}\n"

namespace {
// Attribute locations: renderer.cpp's Attribute enum, in the same order. The textured programs
// (XF_TEXTURED) also read the glTF TEXCOORD_0.
const char* const face_vertex_body = R"(
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec3 a_skin_albedo;
layout(location = 3) in float a_wetness;
layout(location = 4) in vec3 a_rest;
layout(location = 5) in float a_sweat_zone;
layout(location = 6) in vec4 a_paint;    // brow density, lip vermilion, mouth cavity, lash opacity
layout(location = 7) in vec4 a_eye;      // offset from the eye's axis (m), front, eye mode (face_paint.hpp)
layout(location = 8) in vec3 a_misc;     // region index + 1, curvature (1/m), wide lines 0..1
layout(location = 9) in vec4 a_wrinkle; // squeeze direction (rest space), line depth 0..1
layout(location = 10) in float a_fold;   // fold occlusion (1 open .. 0 deep)
#ifdef XF_TEXTURED
layout(location = 11) in vec2 a_uv;
out vec2 v_uv;
#endif
layout(location = 12) in vec3 a_film_slope;  // rest-space gradient of the wetness (1/m)
out vec3 v_film_slope;
uniform mat4 u_model;
uniform mat3 u_normal_matrix;
uniform mat4 u_view_proj;
uniform float u_inflate;  // metres along the normal (the tear film thickens when crying)
out vec3 v_world;
out vec3 v_normal;
out vec3 v_skin;
out float v_wetness;
out vec3 v_rest;
out float v_sweat_zone;
out vec4 v_paint;
out vec4 v_eye;
flat out float v_region;
out float v_wrinkle_wide;
out float v_curvature;
out vec4 v_wrinkle;
out float v_fold;
void main() {
  vec4 world = u_model * vec4(a_position + a_normal * u_inflate, 1.0);
  v_world = world.xyz;
  v_normal = u_normal_matrix * a_normal;
  v_skin = a_skin_albedo;
  v_wetness = a_wetness;
  v_rest = a_rest;
  v_sweat_zone = a_sweat_zone;
  v_paint = a_paint;
  v_eye = a_eye;
  v_region = a_misc.x;
  v_curvature = a_misc.y;
  v_wrinkle_wide = a_misc.z;
  v_film_slope = a_film_slope;
  v_wrinkle = a_wrinkle;
  v_fold = a_fold;
#ifdef XF_TEXTURED
  v_uv = a_uv;
#endif
  gl_Position = u_view_proj * world;
}
)";

const char* const face_fragment_body = XF_GLSL_COMMON R"(
in vec3 v_world;
in vec3 v_normal;
in vec3 v_skin;
in float v_wetness;
in vec3 v_rest;
in float v_sweat_zone;
in vec4 v_paint;
in vec4 v_eye;
flat in float v_region;
in float v_wrinkle_wide;
in vec3 v_film_slope;
in float v_curvature;
in vec4 v_wrinkle;
in float v_fold;
uniform vec3 u_eye;
uniform int u_kind;             // SurfaceKind: 0 skin, 1 sclera, 2 iris, 3 teeth, 4 tear film, 5 lashes, 6 mouth
uniform bool u_ids;             // write the ids image (material, region) instead of colour
uniform bool u_cornea;          // the eyeball shell's clear cornea, blended over the iris
uniform bool u_has_skin_albedo;
uniform vec3 u_albedo;          // the material's albedo (skin: where no skin colour is given)
uniform vec3 u_wrap;
uniform float u_roughness;
uniform float u_specular;
uniform float u_f0;
uniform float u_reflection;
uniform float u_opacity;
uniform mat3 u_model_rotation;  // face space to world, for rest-space directions
uniform vec3 u_face_x;          // the face's +X axis in world space (tangent of the sweat map)
uniform float u_iris_radius;    // metres
uniform float u_pupil_radius;   // metres
uniform float u_sclera_red;     // 0 white .. 1 bloodshot (after crying)
uniform sampler2D u_preintegrated;
uniform sampler2D u_noise;      // tileable value noise (skin_detail.hpp noise_texture)
uniform float u_max_curvature;
uniform float u_sweat_intensity;
uniform float u_sweat_sheen;    // the film between the beads
uniform float u_sweat_middle;
uniform vec2 u_sweat_centre;    // x of the face's midline, forehead half width
uniform float u_sweat_tile;     // metres per repeat of the bead map
uniform sampler2D u_sweat_map;
uniform int u_decal_count;
uniform vec4 u_decals[32];      // head.xy, tail y, radius
uniform float u_decal_fade[32];
uniform vec3 u_skin_rest;       // the skin model's colour of this face at rest (linear); 0: not known
uniform float u_lash_wet;       // 0 dry .. 1 lashes soaked by the tear film (crying)
#ifdef XF_TEXTURED
in vec2 v_uv;                   // glTF TEXCOORD_0, unflipped (row 0 of each image uploaded first)
uniform sampler2D u_base_map;   // sRGB texture: sampled linear
uniform sampler2D u_normal_map; // tangent space, +Y up in the image
uniform sampler2D u_occlusion_map;
uniform bool u_has_base_map;
uniform bool u_has_normal_map;
uniform bool u_has_occlusion_map;
uniform vec4 u_base_factor;     // glTF baseColorFactor
uniform float u_normal_scale;
uniform float u_occlusion_strength;
#endif
out vec4 o_colour;

const float WATER_F0 = 0.02;     // water, n = 1.33
const float WATER_M = 0.10;      // a water film on skin is smooth, but the skin under it is not flat
// m: a trail's film height at a soaked vertex, as an effective figure: a real film's edge rises
// ~0.1 mm within a fraction of a mm; the per-vertex film spreads that edge over 3–6 mm, so the same
// slope needs about 1.5 mm.
const float TRAIL_HEIGHT = 1.5e-3;
const float WRINKLE_SPACING = 0.0045;       // metres between expression lines (the fine set)
const float WRINKLE_SPACING_WIDE = 0.009;   // the forehead's lines
const float GROOVE_SHARPNESS = 3.0;         // an expression line's valley: larger is narrower
// The lines of one set at `phase` (per rest axis) weighted by `along`: xyz the slope of their
// height field, w how deep in a valley the point is. Each line is a groove, a narrow valley between
// broad flat crests: height −exp(−k (1 − cos φ)).
vec4 wrinkle_lines(vec3 phase, vec3 along) {
  vec3 groove = exp(-GROOVE_SHARPNESS * (1.0 - cos(phase)));
  return vec4(along * (GROOVE_SHARPNESS * sin(phase) * groove), dot(along, groove));
}
const float NOISE_CELLS = 32.0;        // lattice cells per repeat of u_noise
// Lip vermilion over the skin's own colour: a thin epidermis over dense superficial capillaries
// (lips measure ~8-12 CIELAB a* redder and darker than the cheek).
const vec3 VERMILION = vec3(0.92, 0.56, 0.60);
// Material ids of the ids image (materials.hpp PixelMaterial).
const int ID_SKIN = 1, ID_SCLERA = 2, ID_IRIS = 3, ID_PUPIL = 4, ID_TEETH = 5, ID_MOUTH = 6, ID_LASHES = 7,
          ID_BROWS = 8, ID_TEAR_FILM = 9, ID_LIPS = 10;

// Value noise with one cell per unit, and its gradient, from the tileable noise texture.
float vnoise(vec2 p) { return texture(u_noise, p / NOISE_CELLS).b; }
vec2 vnoise_gradient(vec2 p) { return texture(u_noise, p / NOISE_CELLS).rg * 3.0 - 1.5; }
float luminance(vec3 c) { return dot(c, vec3(0.2126, 0.7152, 0.0722)); }
vec3 tangent_part(vec3 dir, vec3 n) { return dir - n * dot(n, dir); }

// Eyebrow hair by the skin's luminance at rest (the skin model's Fitzpatrick presets: I 0.46,
// II 0.39, III 0.32, IV 0.24, V 0.15, VI 0.07): light ash brown on type I, brown on II-IV, near
// black on V-VI. Hair and skin darken together with melanin (more of it, and more eumelanin).
vec3 brow_hair(float skin) {
  vec3 c = vec3(0.010, 0.008, 0.007);
  c = mix(c, vec3(0.022, 0.014, 0.010), smoothstep(0.07, 0.15, skin));
  c = mix(c, vec3(0.060, 0.036, 0.022), smoothstep(0.15, 0.28, skin));
  c = mix(c, vec3(0.110, 0.070, 0.042), smoothstep(0.28, 0.39, skin));
  return mix(c, vec3(0.240, 0.165, 0.100), smoothstep(0.39, 0.47, skin));
}

#ifdef XF_TEXTURED
// The tangent frame of the UV map at this pixel, from the screen-space derivatives of position
// and UV (the cotangent frame of Schüler 2006, "Normal mapping without precomputed tangents"):
// no tangents stored, mirrored UV islands handled, scaled so the longer axis has unit length.
mat3 cotangent_frame(vec3 n, vec3 p, vec2 uv) {
  vec3 dp1 = dFdx(p), dp2 = dFdy(p);
  vec2 duv1 = dFdx(uv), duv2 = dFdy(uv);
  vec3 dp2perp = cross(dp2, n), dp1perp = cross(n, dp1);
  vec3 t = dp2perp * duv1.x + dp1perp * duv2.x;
  vec3 b = dp2perp * duv1.y + dp1perp * duv2.y;
  float scale = inversesqrt(max(max(dot(t, t), dot(b, b)), 1e-30));
  return mat3(t * scale, b * scale, n);
}
#endif

void main() {
  vec3 n = normalize(v_normal);
  if (!gl_FrontFacing) n = -n;
  vec3 v = normalize(u_eye - v_world);
#ifdef XF_SKIN
  vec3 albedo = u_has_skin_albedo ? v_skin : u_albedo;
#else
  vec3 albedo = u_albedo;
#endif
  float wet = clamp(v_wetness, 0.0, 1.0);
  float opacity = u_opacity;
  float roughness = u_roughness;
  float occlusion = 1.0;
  float lobe = 1.0;  // the skin's own specular lobe (hair over the skin hides part of it)
  int material = u_kind == 3 ? ID_TEETH : u_kind == 4 ? ID_TEAR_FILM : u_kind == 5 ? ID_LASHES : u_kind == 6 ? ID_MOUTH : ID_SKIN;
  float footprint = length(fwidth(v_rest));  // metres of skin under this pixel
  bool painted = true;  // brows and lips painted on the skin (a base-colour texture has its own)
#ifdef XF_TEXTURED
  // The head's own textures: the normal map in the frame of its UVs, occlusion for the ambient
  // and fill light, the base colour instead of the material's (on skin: modulated by the blood).
  float ambient_occlusion = 1.0;
  if (!u_ids) {
    if (u_has_normal_map) {
      vec3 tn = texture(u_normal_map, v_uv).xyz * 2.0 - 1.0;
      tn.xy *= vec2(u_normal_scale, -u_normal_scale);  // +Y is up in the image; glTF's v runs down it
      n = normalize(cotangent_frame(n, v_world, v_uv) * tn);
    }
    if (u_has_occlusion_map)
      ambient_occlusion = 1.0 + u_occlusion_strength * (texture(u_occlusion_map, v_uv).r - 1.0);
  }
  if (u_has_base_map) {
    vec3 tex = texture(u_base_map, v_uv).rgb * u_base_factor.rgb;
#ifdef XF_SKIN
    // The texture carries the skin's pigment at rest; the spectral model's blood acts on it as the
    // ratio of this vertex's colour now to the face's colour at rest (1 at rest; redder in a flush,
    // paler in fear).
    if (u_has_skin_albedo && u_skin_rest.g > 0.0) tex *= clamp(v_skin / max(u_skin_rest, vec3(1e-4)), 0.0, 4.0);
#endif
    albedo = tex;
    painted = false;
  }
#else
  const float ambient_occlusion = 1.0;
#endif

#ifdef XF_EYE
  if (u_cornea) {
    // The cornea: a clear, curved tear-coated dome; it shows the catchlight and the room.
    if (!(v_eye.w < 1.5 && v_eye.z > 0.5 && length(v_eye.xy) < u_iris_radius * 0.9)) discard;
    float nv = max(dot(n, v), 0.0);
    float fresnel = schlick(WATER_F0, nv);
    vec3 r = reflect(-v, n);
    vec3 c = mix(u_ground, u_sky, smoothstep(0.3, 0.7, r.y * 0.5 + 0.5)) * fresnel;
    for (int i = 0; i < 3; ++i) c += u_light_radiance[i] * torrance_sparrow(n, v, u_light_dir[i], 0.02, WATER_F0);
    o_colour = vec4(c, fresnel);
    return;
  }
#endif

#if defined(XF_SKIN)
  {
    // Expression wrinkles: lines across the direction the skin is squeezed, in two sets (fine, and
    // the forehead's wide one) cross-faded by region. Each rest-space axis carries a fixed set of
    // parallel lines, weighted by how much the squeeze points along it: the lines stay put on the
    // skin however the direction field varies.
    float wide = clamp(v_wrinkle_wide, 0.0, 1.0);
    float spacing = mix(WRINKLE_SPACING, WRINKLE_SPACING_WIDE, wide);
    float strength = u_ids ? 0.0 : v_wrinkle.w * (1.0 - smoothstep(0.4 * spacing, spacing, footprint));
    if (strength > 0.0) {
      vec3 d = normalize(v_wrinkle.xyz);
      vec3 along = d * d;  // weight of each axis' lines
      // A slow wobble keeps the lines from looking ruled.
      vec3 wobble = vec3(0.0, 1.7, 3.1) + 2.5 * vnoise(v_rest.xy / 0.012);
      // Only where the two sets cross-fade are both worked out.
      vec4 lines = wide < 1.0 ? wrinkle_lines(6.2831853 * v_rest / WRINKLE_SPACING + wobble, along) : vec4(0.0);
      if (wide > 0.0)
        lines = mix(lines, wrinkle_lines(6.2831853 * v_rest / WRINKLE_SPACING_WIDE + wobble, along), wide);
      // Real lines break and fade along their length: a slow noise sets each stretch's depth.
      float depth = strength * smoothstep(0.15, 0.65, vnoise(v_rest.xy / 0.006 + 7.3));
      vec3 t = tangent_part(u_model_rotation * lines.xyz, n);
      n = normalize(n + t * (0.7 * depth));
      occlusion *= 1.0 - 0.35 * depth * lines.w;
    }
    // Pores: fine normal noise, faded out where a pixel covers more skin than a pore's size.
    float pores = u_ids ? 0.0 : 1.0 - smoothstep(0.00025, 0.0008, footprint);
    if (pores > 0.0) {
      // Triplanar in rest space: the noise's gradient on the three axis planes, weighted by the normal.
      vec3 q = v_rest / 0.0006;
      vec3 w = abs(transpose(u_model_rotation) * n);
      w = w * w / dot(w, w);
      vec2 gx = vnoise_gradient(q.yz), gy = vnoise_gradient(q.xz), gz = vnoise_gradient(q.xy);
      vec3 g = u_model_rotation * (w.x * vec3(0.0, gx) + w.y * vec3(gy.x, 0.0, gy.y) + w.z * vec3(gz, 0.0));
      n = normalize(n - (g - n * dot(n, g)) * (0.12 * pores));
    }
    // Lip vermilion, then eyebrow hair (strands along the brow, its colour following the skin's).
    float lip = painted ? v_paint.y : 0.0;
    albedo = mix(albedo, albedo * VERMILION, lip);
    roughness = mix(roughness, 0.22, lip);
    float brow = 0.0;
    if (painted && v_paint.x > 0.01) {
      // Brow hairs grow up and out beside the nose, then lie along the brow towards the tail.
      float lean = mix(1.0, 0.12, clamp(abs(v_rest.x) / 0.05, 0.0, 1.0)) * sign(v_rest.x);
      vec2 along = vec2(cos(lean), sin(lean));
      vec2 p = vec2(dot(v_rest.xy, along), dot(v_rest.xy, vec2(-along.y, along.x)));
      float hairs = smoothstep(0.4, 0.75, vnoise(vec2(p.x / 0.0025, p.y / 0.00025)));
      hairs = mix(hairs, 0.55, smoothstep(0.00015, 0.0007, footprint));
      brow = smoothstep(0.15, 0.8, v_paint.x) * (0.45 + 0.55 * hairs);
    }
    vec3 hair = brow_hair(u_skin_rest.g > 0.0 ? luminance(u_skin_rest) : luminance(albedo));
    albedo = mix(albedo, hair, 0.92 * brow);
    roughness = mix(roughness, 0.5, brow);
    lobe = 1.0 - 0.6 * brow;
    occlusion *= mix(0.5, 1.0, v_fold);
    if (v_paint.x > 0.45) material = ID_BROWS;
    else if (v_paint.y > 0.5) material = ID_LIPS;
  }
#elif defined(XF_EYE)
  {
    // Eyeballs: sclera, iris (fibres, a dark limbal ring), a round pupil, from the eye's own axis.
    float r = length(v_eye.xy);
    bool front = v_eye.z > 0.5;
    bool shell = v_eye.w < 1.5;
    if (shell && front && r < u_iris_radius * 0.9) discard;  // the clear cornea over the iris layer
    if (!front && (v_eye.w > 2.5 || r < u_iris_radius)) {
      // The inside of the globe, seen through the pupil's opening: dark.
      albedo = vec3(0.006, 0.006, 0.007);
      material = ID_PUPIL;
    } else if (front && r < u_iris_radius * (shell ? 1.06 : 1.0)) {
      float k = r / u_iris_radius;
      float angle = atan(v_eye.y, v_eye.x);
      float fibres = 0.75 + 0.25 * vnoise(vec2(angle / 6.2831853 * 32.0, k * 6.0));
      vec3 iris = vec3(0.17, 0.085, 0.035) * fibres * mix(1.6, 0.9, k);
      iris *= 1.0 - 0.7 * smoothstep(0.8, 0.97, k);  // limbal ring
      iris = mix(iris, vec3(0.78, 0.74, 0.7), smoothstep(1.0, 1.06, k));  // blending into the sclera
      float pupil = 1.0 - smoothstep(u_pupil_radius - 0.00012, u_pupil_radius + 0.00012, r);
      albedo = mix(iris, vec3(0.006, 0.006, 0.007), pupil);
      material = pupil > 0.5 ? ID_PUPIL : ID_IRIS;
      roughness = 0.35;  // seen through the cornea, which carries the gloss
    } else {
      float k = front ? r / (2.0 * u_iris_radius) : 1.0;
      float vessels = smoothstep(0.62, 0.9, vnoise((v_rest.xy + v_rest.zz) / 0.0012)) * smoothstep(0.6, 1.0, k);
      albedo = mix(vec3(0.80, 0.76, 0.72), vec3(0.62, 0.22, 0.2), clamp(0.25 * vessels + u_sclera_red * (0.45 + 0.55 * vessels), 0.0, 1.0));
      material = ID_SCLERA;
    }
  }
#else
  if (u_kind == 3 || u_kind == 6) {
    // Teeth and the mouth's interior darken with depth behind the lips.
    occlusion *= mix(0.04, 1.0, v_paint.z) * mix(0.6, 1.0, v_fold);
  } else if (u_kind == 5) {
    // Lash cards: dense at the root, strands thinning to the tip.
    float strands = vnoise(vec2(v_rest.x, v_rest.z) / 0.0004);
    strands = mix(strands, 0.5, smoothstep(0.0002, 0.0008, footprint));
    if (!u_ids && u_lash_wet > 0.0) {
      // Wet lashes (the tear film after crying) stick together in clumps with gaps between them,
      // darken (water fills the cuticle, so less light scatters back out of the hair) and glisten:
      // a smooth water coat with a sharp, bright highlight. The ids image keeps the dry lashes.
      float clumps = smoothstep(0.3, 0.7, vnoise(vec2(v_rest.x, v_rest.z) / 0.0012 + 3.7));
      clumps = mix(clumps, 0.5, smoothstep(0.0006, 0.0024, footprint));
      strands = mix(strands, clumps * (0.7 + 0.6 * strands), 0.8 * u_lash_wet);
      albedo *= 1.0 - 0.6 * u_lash_wet;
      roughness = mix(roughness, 0.15, u_lash_wet);
      wet = max(wet, 0.5 * u_lash_wet);
    }
    opacity = clamp(v_paint.w * v_paint.w * (0.6 + 0.8 * strands), 0.0, 1.0) * 0.95;
    if (opacity < 0.02) discard;
  }
#endif

  if (u_ids) {
    if (u_kind == 5 && opacity < 0.35) discard;
    o_colour = vec4(float(material) / 255.0, clamp(v_region, 0.0, 255.0) / 255.0, 0.0, 1.0);
    return;
  }

  vec3 n_water = n;
  float film = u_kind == 0 ? clamp(v_wetness, 0.0, 1.0) : 0.0;  // the running drops' and tears' trails
#ifdef XF_SKIN
  // A trail is a film thicker than the sheen: where it thins out at its edges the water's surface
  // tilts, so the trail's borders catch the light. The film's height is smoothstep(0.05, 0.6, film)
  // × TRAIL_HEIGHT; its slope, from the wetness's per-vertex gradient (smooth across triangles).
  if (film > 0.0) {
    float s = clamp((film - 0.05) / 0.55, 0.0, 1.0);
    vec3 slope = u_model_rotation * v_film_slope * (6.0 * s * (1.0 - s) / 0.55 * TRAIL_HEIGHT);
    n_water = normalize(n - tangent_part(slope, n));
  }
  // Texture-based sweat: the bead normal map, masked to the sweat zone and pattern, then the
  // sliding drop decals with their wet trails. Only on skin.
  if (u_kind == 0 && v_sweat_zone > 0.0 && (u_sweat_intensity > 0.0 || u_decal_count > 0 || u_sweat_sheen > 0.0)) {
    vec2 sweat_uv = v_rest.xy;
    vec3 t_axis = normalize(u_face_x - n * dot(n, u_face_x));
    vec3 b_axis = cross(n, t_axis);
    float xn = abs(sweat_uv.x - u_sweat_centre.x) / max(u_sweat_centre.y, 1e-3);
    float pattern = mix(u_sweat_middle, 1.0, smoothstep(0.2, 0.6, xn));
    float zone = v_sweat_zone * pattern;
    wet = max(wet, zone * u_sweat_sheen);
    if (u_sweat_intensity > 0.0) {
      vec4 tex = texture(u_sweat_map, sweat_uv / u_sweat_tile);
      float amount = clamp(u_sweat_intensity, 0.0, 1.0);
      float bead = zone * clamp(tex.a * (0.6 + amount), 0.0, 1.0) * amount;
      vec3 tn = tex.xyz * 2.0 - 1.0;
      n_water = normalize(n + (tn.x * t_axis + tn.y * b_axis) * bead * 2.5);
      wet = max(wet, max(bead, zone * amount * 0.3));
    }
    for (int i = 0; i < u_decal_count; ++i) {
      vec4 d = u_decals[i];
      vec2 p = sweat_uv - d.xy;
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
#endif

  // Wet skin looks darker: light trapped by total internal reflection in the film is absorbed; under
  // a trail's thicker film it goes back into the skin more often, and comes out more saturated.
  vec3 diffuse_albedo = albedo * (1.0 - 0.12 * wet) * pow(albedo, vec3(0.12 * film)) * occlusion;
  float hemi = n.y * 0.5 + 0.5;
  vec3 colour = diffuse_albedo * mix(u_ground, u_sky, hemi) * ambient_occlusion;
  float skin_lobe = u_specular * lobe * (1.0 - 0.6 * wet);  // the water film covers the skin's own lobe
  float curvature = clamp(v_curvature / u_max_curvature, 0.0, 1.0);
  for (int i = 0; i < 3; ++i) {
    vec3 l = u_light_dir[i];
    vec3 e = u_light_radiance[i];
#ifdef XF_SKIN
    // Pre-integrated subsurface scattering for the key light: light bleeds round the curved skin,
    // furthest in red. The fill and rim, dimmer, keep the cheaper red-wide wrap.
    vec3 diffuse = i == 0 ? texture(u_preintegrated, vec2(dot(n, l) * 0.5 + 0.5, curvature)).rgb
                          : clamp((dot(n, l) + u_wrap) / ((1.0 + u_wrap) * (1.0 + u_wrap)), 0.0, 1.0);
#else
    vec3 diffuse = clamp((dot(n, l) + u_wrap) / ((1.0 + u_wrap) * (1.0 + u_wrap)), 0.0, 1.0);
#endif
    colour += diffuse_albedo * diffuse * e * (i == 1 ? ambient_occlusion : 1.0);  // the fill: occluded
    colour += e * skin_lobe * occlusion * torrance_sparrow(n, v, l, roughness, u_f0);
    colour += e * wet * torrance_sparrow(n_water, v, l, WATER_M, WATER_F0);
  }
  vec3 r = reflect(-v, n_water);
  float nv = max(dot(n_water, v), 0.0);
  float mirror = u_reflection + 0.8 * wet;
  colour += environment(r) * schlick(max(u_f0, WATER_F0), nv) * mirror * mix(1.0, occlusion * ambient_occlusion, 0.7);

  if (u_kind == 4) {
    // Tear film: premultiplied, mostly clear water; more opaque at grazing angles (Fresnel).
    float alpha = clamp(opacity + (1.0 - opacity) * schlick(WATER_F0, nv), 0.0, 1.0);
    o_colour = vec4(colour, alpha);
  } else {
    o_colour = vec4(colour * opacity, opacity);
  }
}
)";

}  // namespace

std::string face_vertex(bool textured) {
  return std::string("#version 330 core\n") + (textured ? "#define XF_TEXTURED 1\n" : "") + face_vertex_body;
}

std::string face_fragment(FaceFamily family, bool textured) {
  const char* define = family == FaceFamily::skin  ? "#define XF_SKIN 1\n"
                       : family == FaceFamily::eye ? "#define XF_EYE 1\n"
                                                   : "#define XF_OTHER 1\n";
  return std::string("#version 330 core\n") + define + (textured ? "#define XF_TEXTURED 1\n" : "") + face_fragment_body;
}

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
uniform bool u_ids;             // the ids image: blue marks droplet coverage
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
  if (u_ids) {
    o_colour = vec4(0.0, 0.0, 1.0, 1.0);
    return;
  }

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
  // A bead a pixel or less across shows, averaged over its pixel, the skin under it and its glint:
  // its dark rim and the room in it shrink below a pixel with it, so they fade out (else sub-pixel
  // beads alias into grey specks, freckles on the skin).
  float resolved = smoothstep(0.5, 2.0, projected * u_viewport.y);
  refracted *= mix(1.0, mix(0.7, 1.0, nv * nv), resolved);  // the rim of a bead looks dark (light leaves sideways)
  float fresnel = schlick(0.02, nv) * resolved;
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
