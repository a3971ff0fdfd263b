#include "procedural_face.hpp"

#include <cmath>
#include <limits>

namespace xf::render::testing {
namespace {

constexpr float pi = 3.14159265358979f;

// Appends a UV sphere (optionally only the cap within `max_polar` of +Z) as one primitive.
void add_sphere(FaceMesh& mesh, const std::string& name, MaterialClass cls, glm::vec3 centre, glm::vec3 radii,
                int rings, int segments, float max_polar = pi) {
  FacePrimitive prim;
  prim.name = name;
  prim.material_name = name;
  prim.material = cls;
  prim.first_vertex = static_cast<std::uint32_t>(mesh.rest_positions.size());
  prim.first_triangle = static_cast<std::uint32_t>(mesh.triangles.size());
  const auto base = prim.first_vertex;
  for (int r = 0; r <= rings; ++r) {
    const float polar = max_polar * static_cast<float>(r) / static_cast<float>(rings);  // 0 at +Z
    for (int s = 0; s <= segments; ++s) {
      const float az = 2.0f * pi * static_cast<float>(s) / static_cast<float>(segments);
      const glm::vec3 unit{std::sin(polar) * std::cos(az), std::sin(polar) * std::sin(az), std::cos(polar)};
      mesh.rest_positions.push_back(centre + unit * radii);
      mesh.rest_normals.push_back(glm::normalize(unit / radii));
      mesh.uvs.emplace_back(static_cast<float>(s) / static_cast<float>(segments),
                            static_cast<float>(r) / static_cast<float>(rings));
    }
  }
  const auto row = static_cast<std::uint32_t>(segments + 1);
  for (std::uint32_t r = 0; r < static_cast<std::uint32_t>(rings); ++r)
    for (std::uint32_t s = 0; s < static_cast<std::uint32_t>(segments); ++s) {
      const std::uint32_t a = base + r * row + s, b = a + 1, c = a + row, d = c + 1;
      mesh.triangles.push_back({a, c, b});
      mesh.triangles.push_back({b, c, d});
      mesh.triangle_materials.push_back(cls);
      mesh.triangle_materials.push_back(cls);
    }
  prim.vertex_count = static_cast<std::uint32_t>(mesh.rest_positions.size()) - prim.first_vertex;
  prim.triangle_count = static_cast<std::uint32_t>(mesh.triangles.size()) - prim.first_triangle;
  mesh.primitives.push_back(prim);
}

}  // namespace

FaceMesh make_procedural_face() {
  FaceMesh mesh;
  mesh.name = "procedural_head";
  const glm::vec3 head_radii{0.075f, 0.11f, 0.095f};
  add_sphere(mesh, "M_Face", MaterialClass::skin, glm::vec3(0.0f), head_radii, 64, 96);
  const std::uint32_t skin_vertices = static_cast<std::uint32_t>(mesh.rest_positions.size());
  for (float side : {1.0f, -1.0f}) {
    const float x = 0.032f * side, y = 0.015f;
    // Where the ellipsoid's surface is at (x, y): the eyeball sits just behind it.
    const float zs = head_radii.z * std::sqrt(1.0f - (x * x) / (head_radii.x * head_radii.x) -
                                              (y * y) / (head_radii.y * head_radii.y));
    const glm::vec3 c{x, y, zs - 0.007f};
    add_sphere(mesh, side > 0 ? "M_ScleraLeft" : "M_ScleraRight", MaterialClass::eye, c, glm::vec3(0.012f), 16, 24);
    add_sphere(mesh, side > 0 ? "M_IrisLeft" : "M_IrisRight", MaterialClass::eye, c + glm::vec3(0, 0, 0.0003f),
               glm::vec3(0.012f), 6, 24, 0.55f);
    // Tear film: a thin sliver of an ellipsoid along the lower lid.
    add_sphere(mesh, "M_LacrimalFluid", MaterialClass::lacrimal_fluid, c + glm::vec3(0.0f, -0.008f, 0.0055f),
               glm::vec3(0.011f, 0.0018f, 0.004f), 6, 16, 0.9f);
  }
  // 68 landmarks: the nearest front-facing skin vertex to where each multi-PIE point sits.
  std::vector<glm::vec2> targets;
  for (int i = 0; i <= 16; ++i) {
    const float th = pi + static_cast<float>(i) * pi / 16.0f;
    targets.emplace_back(0.068f * std::cos(th) * -1.0f, -0.01f + 0.09f * std::sin(th));
  }
  for (int i = 0; i < 5; ++i) targets.emplace_back(-0.055f + 0.01f * static_cast<float>(i), 0.035f);
  for (int i = 0; i < 5; ++i) targets.emplace_back(0.015f + 0.01f * static_cast<float>(i), 0.035f);
  for (int i = 0; i < 4; ++i) targets.emplace_back(0.0f, 0.02f - 0.0133f * static_cast<float>(i));
  for (int i = 0; i < 5; ++i) targets.emplace_back(-0.015f + 0.0075f * static_cast<float>(i), -0.03f);
  for (float cx : {-0.032f, 0.032f})
    for (int i = 0; i < 6; ++i) {
      const float a = 2.0f * pi * static_cast<float>(i) / 6.0f;
      targets.emplace_back(cx + 0.014f * std::cos(a), 0.015f + 0.006f * std::sin(a));
    }
  for (int i = 0; i < 20; ++i) {
    const float a = 2.0f * pi * static_cast<float>(i) / 20.0f;
    targets.emplace_back(0.025f * std::cos(a), -0.055f + 0.008f * std::sin(a));
  }
  for (const glm::vec2& t : targets) {
    std::uint32_t best = 0;
    float best_d = std::numeric_limits<float>::infinity();
    for (std::uint32_t v = 0; v < skin_vertices; ++v) {
      if (mesh.rest_normals[v].z < 0.3f) continue;
      const float d = glm::length(glm::vec2(mesh.rest_positions[v]) - t);
      if (d < best_d) best_d = d, best = v;
    }
    mesh.landmarks.push_back(best);
  }
  mesh.bounds_min = glm::vec3(std::numeric_limits<float>::infinity());
  mesh.bounds_max = glm::vec3(-std::numeric_limits<float>::infinity());
  for (const glm::vec3& p : mesh.rest_positions)
    mesh.bounds_min = glm::min(mesh.bounds_min, p), mesh.bounds_max = glm::max(mesh.bounds_max, p);
  return mesh;
}

}  // namespace xf::render::testing
