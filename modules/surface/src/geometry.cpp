#include "xf/surface/geometry.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>

namespace xf::surface {

glm::vec2 closest_barycentric(const glm::vec3& a, const glm::vec3& b, const glm::vec3& c, const glm::vec3& p) {
  const glm::vec3 ab = b - a, ac = c - a, ap = p - a;
  const float d1 = glm::dot(ab, ap), d2 = glm::dot(ac, ap);
  if (d1 <= 0.0f && d2 <= 0.0f) return {0.0f, 0.0f};
  const glm::vec3 bp = p - b;
  const float d3 = glm::dot(ab, bp), d4 = glm::dot(ac, bp);
  if (d3 >= 0.0f && d4 <= d3) return {1.0f, 0.0f};
  const float vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0f && d1 >= 0.0f && d3 <= 0.0f) {
    const float v = d1 - d3 != 0.0f ? d1 / (d1 - d3) : 0.0f;
    return {v, 0.0f};
  }
  const glm::vec3 cp = p - c;
  const float d5 = glm::dot(ab, cp), d6 = glm::dot(ac, cp);
  if (d6 >= 0.0f && d5 <= d6) return {0.0f, 1.0f};
  const float vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0f && d2 >= 0.0f && d6 <= 0.0f) {
    const float w = d2 - d6 != 0.0f ? d2 / (d2 - d6) : 0.0f;
    return {0.0f, w};
  }
  const float va = d3 * d6 - d5 * d4;
  if (va <= 0.0f && (d4 - d3) >= 0.0f && (d5 - d6) >= 0.0f) {
    const float den = (d4 - d3) + (d5 - d6);
    const float w = den != 0.0f ? (d4 - d3) / den : 0.0f;
    return {1.0f - w, w};
  }
  const float sum = va + vb + vc;
  if (!(sum != 0.0f)) return {1.0f / 3.0f, 1.0f / 3.0f};
  return {vb / sum, vc / sum};
}

WalkResult walk(const FaceMesh& mesh, const std::vector<glm::vec3>& positions, std::uint32_t start,
                const glm::vec3& target, int max_steps) {
  WalkResult out;
  std::uint32_t t = start;
  std::uint32_t previous = no_neighbour;
  const auto& neighbours = mesh.topology.triangle_neighbours;
  for (int step = 0;; ++step) {
    const Corners k = corners(mesh, positions, t);
    const glm::vec2 bc = project_barycentric(k.a, k.b, k.c, target);
    const float wa = 1.0f - bc.x - bc.y;
    constexpr float eps = -1e-6f;
    if (wa >= eps && bc.x >= eps && bc.y >= eps) {
      // The target projects into this triangle: the projection is its closest point (within the
      // rounding band eps, held to the triangle), so no closest-point search is needed.
      out.triangle = t;
      glm::vec2 inside = glm::max(bc, glm::vec2(0.0f));
      if (const float sum = inside.x + inside.y; sum > 1.0f) inside /= sum;
      out.barycentric = inside;
      return out;
    }
    // The edge to cross: opposite the most negative weight. Edges are ab (0), bc (1), ca (2).
    int edge = 0;
    if (wa <= bc.x && wa <= bc.y)
      edge = 1;  // opposite a
    else if (bc.x <= bc.y)
      edge = 2;  // opposite b
    const std::uint32_t next = t < neighbours.size() ? neighbours[t][static_cast<std::size_t>(edge)] : no_neighbour;
    const bool cannot = next == no_neighbour || !walkable(mesh, next);
    // Stepping straight back (target outside both triangles across a fold) ends the walk too.
    if (cannot || next == previous || step >= max_steps) {
      out.triangle = t;
      out.barycentric = closest_barycentric(k.a, k.b, k.c, target);
      out.blocked = cannot;
      out.boundary = next == no_neighbour;
      return out;
    }
    previous = t;
    t = next;
  }
}

std::string_view region_of_triangle(const FaceMesh& mesh, std::uint32_t t) {
  if (t >= mesh.triangles.size()) return "other";
  const std::uint32_t v = mesh.triangles[t][0];
  for (const FaceRegion& r : mesh.regions)
    if (std::binary_search(r.vertices.begin(), r.vertices.end(), v)) return r.name;
  return "other";
}

bool near_eye(const FaceMesh& mesh, std::uint32_t t) {
  if (t >= mesh.triangles.size()) return false;
  static constexpr std::string_view eye_regions[] = {
      region_names::upper_lid_left,        region_names::upper_lid_right,       region_names::lower_lid_left,
      region_names::lower_lid_right,       region_names::lower_lid_margin_left, region_names::lower_lid_margin_right,
      region_names::inner_eye_corner_left, region_names::inner_eye_corner_right};
  for (const FaceRegion& r : mesh.regions) {
    if (std::find(std::begin(eye_regions), std::end(eye_regions), r.name) == std::end(eye_regions)) continue;
    for (std::uint32_t v : mesh.triangles[t])
      if (std::binary_search(r.vertices.begin(), r.vertices.end(), v)) return true;
  }
  return false;
}

float distance_to_triangle(const FaceMesh& mesh, const std::vector<glm::vec3>& positions, std::uint32_t t,
                           glm::vec3 p) {
  const Corners k = corners(mesh, positions, t);
  const glm::vec2 bc = closest_barycentric(k.a, k.b, k.c, p);
  return glm::length(p - (k.a * (1.0f - bc.x - bc.y) + k.b * bc.x + k.c * bc.y));
}

}  // namespace xf::surface
