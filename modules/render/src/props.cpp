#include "props.hpp"

#include <cmath>
#include <numbers>
#include <vector>

#include <glm/gtc/type_ptr.hpp>

#include "gl_util.hpp"
#include "xf/render/materials.hpp"

namespace xf::render {
namespace {

const char* const prop_vertex = R"(#version 330 core
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
uniform mat4 u_model;
uniform mat3 u_normal_matrix;
uniform mat4 u_view_proj;
out vec3 v_world;
out vec3 v_normal;
out vec3 v_local;
void main() {
  vec4 world = u_model * vec4(a_position, 1.0);
  v_world = world.xyz;
  v_normal = u_normal_matrix * a_normal;
  v_local = a_position;
  gl_Position = u_view_proj * world;
}
)";

const char* const prop_fragment = R"(#version 330 core
in vec3 v_world;
in vec3 v_normal;
in vec3 v_local;
uniform vec3 u_albedo;
uniform vec3 u_emission;
uniform int u_pattern;
uniform float u_roughness;
uniform vec3 u_light_dir[3];
uniform vec3 u_light_radiance[3];
uniform vec3 u_sky;
uniform vec3 u_ground;
uniform vec3 u_lamp_position;
uniform vec3 u_lamp_radiance;
uniform vec3 u_eye;
uniform vec3 u_scale;   // the model matrix's axis lengths (pattern scale in metres)
uniform bool u_ids;
uniform float u_ids_material;
out vec4 o_colour;
float hash(vec2 p) { return fract(sin(dot(p, vec2(127.1, 311.7))) * 43758.5453); }
float noise(vec2 p) {
  vec2 i = floor(p), f = fract(p);
  vec2 u = f * f * (3.0 - 2.0 * f);
  return mix(mix(hash(i), hash(i + vec2(1, 0)), u.x), mix(hash(i + vec2(0, 1)), hash(i + vec2(1, 1)), u.x), u.y);
}
float fbm(vec2 p) { return 0.6 * noise(p) + 0.3 * noise(2.03 * p); }
vec3 pattern(vec3 albedo) {
  if (u_pattern == 1) {  // planks along X, 0.18 m wide, staggered 1.2 m long
    float row = floor(v_world.z / 0.18);
    float along = v_world.x + 0.37 * row;
    float seam = min(fract(v_world.z / 0.18), 1.0 - fract(v_world.z / 0.18)) * 0.18;
    float butt = min(fract(along / 1.2), 1.0 - fract(along / 1.2)) * 1.2;
    float grain = fbm(vec2(along * 3.0, v_world.z * 60.0));
    float tone = 0.82 + 0.30 * hash(vec2(row, floor(along / 1.2)));
    float line = smoothstep(0.0, 0.004, min(seam, butt));
    return albedo * tone * (0.78 + 0.35 * grain) * mix(0.35, 1.0, line);
  }
  if (u_pattern == 2) {  // plaster: soft blotches
    float blot = fbm(v_world.xy * 3.0 + v_world.zz * 2.0);
    return albedo * (0.85 + 0.25 * blot);
  }
  if (u_pattern == 3) {  // furniture grain along the prop's X
    vec2 p = vec2(v_local.x * u_scale.x * 4.0, (v_local.y * u_scale.y + v_local.z * u_scale.z) * 70.0);
    return albedo * (0.75 + 0.45 * fbm(p));
  }
  if (u_pattern == 4) {  // weave
    vec2 p = (v_local.xy * u_scale.xy + v_local.zz * u_scale.zz) * 900.0;
    float w = 0.5 + 0.5 * sin(p.x) * sin(p.y);
    return albedo * (0.88 + 0.16 * w) * (0.9 + 0.2 * fbm(p * 0.01));
  }
  return albedo;
}
void main() {
  if (u_ids) {
    o_colour = vec4(u_ids_material / 255.0, 0.0, 0.0, 1.0);
    return;
  }
  vec3 n = normalize(v_normal);
  vec3 v = normalize(u_eye - v_world);
  if (dot(n, v) < 0.0) n = -n;  // two-sided
  vec3 albedo = pattern(u_albedo);
  float shininess = mix(80.0, 4.0, clamp(u_roughness, 0.0, 1.0));
  float spec_scale = 0.04 * (shininess + 8.0) / 25.0;
  vec3 c = albedo * mix(u_ground, u_sky, 0.5 + 0.5 * n.y);
  for (int i = 0; i < 3; ++i) {
    vec3 l = u_light_dir[i];
    float nl = max(dot(n, l), 0.0);
    vec3 h = normalize(l + v);
    c += u_light_radiance[i] * nl * (albedo / 3.14159 + spec_scale * pow(max(dot(n, h), 0.0), shininess) / 3.14159);
  }
  vec3 to_lamp = u_lamp_position - v_world;
  float d2 = max(dot(to_lamp, to_lamp), 0.01);
  vec3 l = to_lamp * inversesqrt(d2);
  float nl = max(dot(n, l), 0.0);
  vec3 h = normalize(l + v);
  c += u_lamp_radiance / d2 * nl * (albedo / 3.14159 + spec_scale * pow(max(dot(n, h), 0.0), shininess) / 3.14159);
  o_colour = vec4(c + u_emission, 1.0);
}
)";

struct Vertex {
  glm::vec3 position, normal;
};

void add_quad(std::vector<Vertex>& v, std::vector<std::uint32_t>& idx, glm::vec3 centre, glm::vec3 du, glm::vec3 dv) {
  const glm::vec3 n = glm::normalize(glm::cross(du, dv));
  const auto base = static_cast<std::uint32_t>(v.size());
  v.push_back({centre - du - dv, n});
  v.push_back({centre + du - dv, n});
  v.push_back({centre + du + dv, n});
  v.push_back({centre - du + dv, n});
  idx.insert(idx.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
}

void make_box(std::vector<Vertex>& v, std::vector<std::uint32_t>& idx) {
  const float h = 0.5f;
  add_quad(v, idx, {h, 0, 0}, {0, h, 0}, {0, 0, h});
  add_quad(v, idx, {-h, 0, 0}, {0, 0, h}, {0, h, 0});
  add_quad(v, idx, {0, h, 0}, {0, 0, h}, {h, 0, 0});
  add_quad(v, idx, {0, -h, 0}, {h, 0, 0}, {0, 0, h});
  add_quad(v, idx, {0, 0, h}, {h, 0, 0}, {0, h, 0});
  add_quad(v, idx, {0, 0, -h}, {0, h, 0}, {h, 0, 0});
}

void make_cylinder(std::vector<Vertex>& v, std::vector<std::uint32_t>& idx) {
  constexpr int segments = 40;
  for (int i = 0; i <= segments; ++i) {
    const float a = 2.0f * std::numbers::pi_v<float> * static_cast<float>(i) / segments;
    const glm::vec3 n(std::cos(a), 0.0f, std::sin(a));
    v.push_back({0.5f * n + glm::vec3(0, -0.5f, 0), n});
    v.push_back({0.5f * n + glm::vec3(0, 0.5f, 0), n});
  }
  for (std::uint32_t i = 0; i < segments; ++i) {
    const std::uint32_t a = 2 * i;
    idx.insert(idx.end(), {a, a + 1, a + 3, a, a + 3, a + 2});
  }
  for (const float y : {-0.5f, 0.5f}) {
    const glm::vec3 n(0, y > 0 ? 1.0f : -1.0f, 0);
    const auto centre = static_cast<std::uint32_t>(v.size());
    v.push_back({{0, y, 0}, n});
    for (int i = 0; i <= segments; ++i) {
      const float a = 2.0f * std::numbers::pi_v<float> * static_cast<float>(i) / segments;
      v.push_back({{0.5f * std::cos(a), y, 0.5f * std::sin(a)}, n});
    }
    for (std::uint32_t i = 0; i < segments; ++i) idx.insert(idx.end(), {centre, centre + 1 + i, centre + 2 + i});
  }
}

void make_sphere(std::vector<Vertex>& v, std::vector<std::uint32_t>& idx) {
  constexpr int rings = 24, segments = 40;
  for (int r = 0; r <= rings; ++r) {
    const float theta = std::numbers::pi_v<float> * static_cast<float>(r) / rings;
    for (int s = 0; s <= segments; ++s) {
      const float phi = 2.0f * std::numbers::pi_v<float> * static_cast<float>(s) / segments;
      const glm::vec3 n(std::sin(theta) * std::cos(phi), std::cos(theta), std::sin(theta) * std::sin(phi));
      v.push_back({0.5f * n, n});
    }
  }
  for (std::uint32_t r = 0; r < rings; ++r)
    for (std::uint32_t s = 0; s < segments; ++s) {
      const std::uint32_t a = r * (segments + 1) + s, b = a + segments + 1;
      idx.insert(idx.end(), {a, b, a + 1, a + 1, b, b + 1});
    }
}

}  // namespace

PropPass::PropPass() {
  program_ = gl::make_program("prop", prop_vertex, prop_fragment);
  for (std::size_t shape = 0; shape < meshes_.size(); ++shape) {
    std::vector<Vertex> vertices;
    std::vector<std::uint32_t> indices;
    if (shape == static_cast<std::size_t>(PropShape::box))
      make_box(vertices, indices);
    else if (shape == static_cast<std::size_t>(PropShape::cylinder))
      make_cylinder(vertices, indices);
    else
      make_sphere(vertices, indices);
    Mesh& m = meshes_[shape];
    glGenVertexArrays(1, &m.vao);
    glBindVertexArray(m.vao);
    glGenBuffers(1, &m.vbo);
    glBindBuffer(GL_ARRAY_BUFFER, m.vbo);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vertices.size() * sizeof(Vertex)), vertices.data(),
                 GL_STATIC_DRAW);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(Vertex), nullptr);
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, sizeof(Vertex), reinterpret_cast<const void*>(sizeof(glm::vec3)));
    glGenBuffers(1, &m.ebo);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, m.ebo);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(indices.size() * sizeof(std::uint32_t)),
                 indices.data(), GL_STATIC_DRAW);
    m.index_count = static_cast<GLsizei>(indices.size());
    glBindVertexArray(0);
  }
  gl::check("creating the props pass");
}

PropPass::~PropPass() {
  for (Mesh& m : meshes_) {
    glDeleteBuffers(1, &m.vbo);
    glDeleteBuffers(1, &m.ebo);
    glDeleteVertexArrays(1, &m.vao);
  }
  glDeleteProgram(program_);
}

void PropPass::draw(std::span<const Prop> props, const PropLamp& lamp, const LightRig& rig, const glm::mat4& view_proj,
                    const glm::vec3& eye, bool ids) const {
  if (props.empty()) return;
  const GLuint p = program_;
  glUseProgram(p);
  gl::set_lights(p, rig);
  glUniform3fv(gl::uniform(p, "u_lamp_position"), 1, glm::value_ptr(lamp.position));
  glUniform3fv(gl::uniform(p, "u_lamp_radiance"), 1, glm::value_ptr(lamp.radiance));
  glUniform3fv(gl::uniform(p, "u_eye"), 1, glm::value_ptr(eye));
  glUniformMatrix4fv(gl::uniform(p, "u_view_proj"), 1, GL_FALSE, glm::value_ptr(view_proj));
  glUniform1i(gl::uniform(p, "u_ids"), ids ? 1 : 0);
  glUniform1f(gl::uniform(p, "u_ids_material"), static_cast<float>(PixelMaterial::other));
  for (const Prop& prop : props) {
    bool finite = true;
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r) finite = finite && std::isfinite(prop.transform[c][r]);
    if (!finite) continue;
    const Mesh& m = meshes_[static_cast<std::size_t>(prop.shape) % meshes_.size()];
    const glm::mat3 linear(prop.transform);
    if (std::abs(glm::determinant(linear)) < 1e-18f) continue;
    const glm::mat3 normal_matrix = glm::transpose(glm::inverse(linear));
    const glm::vec3 scale(glm::length(linear[0]), glm::length(linear[1]), glm::length(linear[2]));
    glUniformMatrix4fv(gl::uniform(p, "u_model"), 1, GL_FALSE, glm::value_ptr(prop.transform));
    glUniformMatrix3fv(gl::uniform(p, "u_normal_matrix"), 1, GL_FALSE, glm::value_ptr(normal_matrix));
    glUniform3fv(gl::uniform(p, "u_scale"), 1, glm::value_ptr(scale));
    glUniform3fv(gl::uniform(p, "u_albedo"), 1, glm::value_ptr(prop.albedo));
    glUniform3fv(gl::uniform(p, "u_emission"), 1, glm::value_ptr(prop.emission));
    glUniform1i(gl::uniform(p, "u_pattern"), static_cast<GLint>(prop.pattern));
    glUniform1f(gl::uniform(p, "u_roughness"), prop.roughness);
    glBindVertexArray(m.vao);
    glDrawElements(GL_TRIANGLES, m.index_count, GL_UNSIGNED_INT, nullptr);
  }
  glBindVertexArray(0);
  glUseProgram(0);
}

}  // namespace xf::render
