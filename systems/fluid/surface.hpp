#pragma once
// Geometry of drops on a triangle mesh: barycentric points, closest points, the walk across
// triangle edges through FaceTopology, and the face region a triangle belongs to.
#include <cstdint>
#include <glm/glm.hpp>
#include <string_view>
#include <vector>

#include <xf/assets/face_mesh.hpp>

namespace xf::surface {

// Point of triangle t at barycentric (b, c) (corner a has weight 1 − b − c).
glm::vec3 point_on(const FaceMesh& mesh, const std::vector<glm::vec3>& positions, std::uint32_t t, glm::vec2 bc);
// Unit geometric normal (b − a) × (c − a); +Z-ish for a face looking down +Z.
glm::vec3 triangle_normal(const FaceMesh& mesh, const std::vector<glm::vec3>& positions, std::uint32_t t);
// Barycentric (b, c) of p projected onto the plane of triangle (a, b, c); may lie outside it.
glm::vec2 project_barycentric(const glm::vec3& a, const glm::vec3& b, const glm::vec3& c, const glm::vec3& p);
// Barycentric (b, c) of the point of triangle (a, b, c) closest to p (Ericson, Real-Time Collision
// Detection 5.1.5).
glm::vec2 closest_barycentric(const glm::vec3& a, const glm::vec3& b, const glm::vec3& c, const glm::vec3& p);

// Whether a drop may stand on triangle t: skin only (never the eyeball, teeth, lashes, tear film).
bool walkable(const FaceMesh& mesh, std::uint32_t t);

struct WalkResult {
  std::uint32_t triangle = 0;
  glm::vec2 barycentric{0.0f};
  bool blocked = false;   // stopped at an edge it may not cross (non-skin neighbour or mesh boundary)
  bool boundary = false;  // that edge is the mesh boundary (the drop runs off the mesh)
};
// From triangle `start`, moves towards `target` (a point near the surface) across triangle edges,
// each step projecting the target onto the current triangle's plane (the mesh unfolded locally)
// and crossing the edge whose barycentric weight is most negative; at most `max_steps` crossings.
WalkResult walk(const FaceMesh& mesh, const std::vector<glm::vec3>& positions, std::uint32_t start, glm::vec3 target,
                int max_steps = 12);

// Name of the first region of the mesh containing corner a of triangle t, or "other".
std::string_view region_of_triangle(const FaceMesh& mesh, std::uint32_t t);

// Whether triangle t touches an eye region (upper/lower lid, lid margin, inner eye corner).
bool near_eye(const FaceMesh& mesh, std::uint32_t t);

// Unsigned distance from p to triangle t.
float distance_to_triangle(const FaceMesh& mesh, const std::vector<glm::vec3>& positions, std::uint32_t t, glm::vec3 p);

}  // namespace xf::surface
