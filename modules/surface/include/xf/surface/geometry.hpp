#pragma once
// Geometry of drops on a triangle mesh: barycentric points, closest points, the walk across
// triangle edges through FaceTopology, and the face region a triangle belongs to. No ECS.
#include <cmath>
#include <cstdint>
#include <glm/glm.hpp>
#include <string_view>
#include <vector>

#include <xf/assets/face_mesh.hpp>

namespace xf::surface {

// A triangle's corners, by reference (copies cost store-to-load stalls: tests/bench/fluid/README.md);
// they live as long as `positions`, which therefore cannot be a temporary.
struct Corners {
  const glm::vec3 &a, &b, &c;
};
inline Corners corners(const FaceMesh& mesh, const std::vector<glm::vec3>& positions, std::uint32_t t) {
  const auto& tri = mesh.triangles[t];
  return {positions[tri[0]], positions[tri[1]], positions[tri[2]]};
}
Corners corners(const FaceMesh&, const std::vector<glm::vec3>&&, std::uint32_t) = delete;

// Inline: called per particle and substep.
// Point of triangle t at barycentric (b, c) (corner a has weight 1 − b − c).
inline glm::vec3 point_on(const FaceMesh& mesh, const std::vector<glm::vec3>& positions, std::uint32_t t,
                          glm::vec2 bc) {
  const Corners k = corners(mesh, positions, t);
  return k.a * (1.0f - bc.x - bc.y) + k.b * bc.x + k.c * bc.y;
}
// Unit geometric normal (b − a) × (c − a); +Z-ish for a face looking down +Z.
inline glm::vec3 triangle_normal(const FaceMesh& mesh, const std::vector<glm::vec3>& positions, std::uint32_t t) {
  const Corners k = corners(mesh, positions, t);
  const glm::vec3 n = glm::cross(k.b - k.a, k.c - k.a);
  const float len = glm::length(n);
  return len > 0.0f ? n * (1.0f / len) : glm::vec3(0.0f, 0.0f, 1.0f);
}
// Barycentric (b, c) of p projected onto the plane of triangle (a, b, c); may lie outside it.
inline glm::vec2 project_barycentric(const glm::vec3& a, const glm::vec3& b, const glm::vec3& c, const glm::vec3& p) {
  const glm::vec3 e0 = b - a, e1 = c - a, d = p - a;
  const float d00 = glm::dot(e0, e0), d01 = glm::dot(e0, e1), d11 = glm::dot(e1, e1);
  const float d20 = glm::dot(d, e0), d21 = glm::dot(d, e1);
  const float den = d00 * d11 - d01 * d01;
  if (!(std::abs(den) > 0.0f)) return {1.0f / 3.0f, 1.0f / 3.0f};  // degenerate triangle: its centre
  const float inv = 1.0f / den;
  return {(d11 * d20 - d01 * d21) * inv, (d00 * d21 - d01 * d20) * inv};
}
// Barycentric (b, c) of the point of triangle (a, b, c) closest to p (Ericson, Real-Time Collision
// Detection 5.1.5).
glm::vec2 closest_barycentric(const glm::vec3& a, const glm::vec3& b, const glm::vec3& c, const glm::vec3& p);

// Whether a drop may stand on triangle t: skin only (never the eyeball, teeth, lashes, tear film).
inline bool walkable(const FaceMesh& mesh, std::uint32_t t) {
  return t < mesh.triangles.size() &&
         (t >= mesh.triangle_materials.size() || mesh.triangle_materials[t] == MaterialClass::skin);
}

struct WalkResult {
  std::uint32_t triangle = 0;
  glm::vec2 barycentric{0.0f};
  bool blocked = false;   // stopped at an edge it may not cross (non-skin neighbour or mesh boundary)
  bool boundary = false;  // that edge is the mesh boundary (the drop runs off the mesh)
};
// From triangle `start`, moves towards `target` (a point near the surface) across triangle edges,
// each step projecting the target onto the current triangle's plane (the mesh unfolded locally)
// and crossing the edge whose barycentric weight is most negative; at most `max_steps` crossings.
WalkResult walk(const FaceMesh& mesh, const std::vector<glm::vec3>& positions, std::uint32_t start,
                const glm::vec3& target, int max_steps = 12);

// Name of the first region of the mesh containing corner a of triangle t, or "other".
std::string_view region_of_triangle(const FaceMesh& mesh, std::uint32_t t);

// Whether triangle t touches an eye region (upper/lower lid, lid margin, inner eye corner).
bool near_eye(const FaceMesh& mesh, std::uint32_t t);

// Unsigned distance from p to triangle t.
float distance_to_triangle(const FaceMesh& mesh, const std::vector<glm::vec3>& positions, std::uint32_t t, glm::vec3 p);

}  // namespace xf::surface
