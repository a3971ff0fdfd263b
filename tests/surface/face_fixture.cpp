#include "face_fixture.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <mutex>

#include <xf/assets/loader.hpp>
#include <xf/surface/geometry.hpp>

namespace xf::test {

std::shared_ptr<const FaceMesh> ict_head(std::string* error) {
  static std::once_flag once;
  static std::shared_ptr<const FaceMesh> mesh;
  static std::string reason;
  std::call_once(once, [] {
    // XF_TEST_ASSETS_DIR in the environment overrides the build's path (a copied tree elsewhere).
    const char* env = std::getenv("XF_TEST_ASSETS_DIR");
    const std::string dir = env != nullptr ? env : XF_TEST_ASSETS_DIR;
    LoadResult r = load_face(dir + "/ict-facekit/ICTFaceModel_57targets_sparse.glb");
    mesh = r.face;
    if (!mesh) reason = r.error ? r.error->code + ": " + r.error->message : "unknown";
  });
  if (error != nullptr) *error = reason;
  return mesh;
}

std::uint32_t nearest_skin_triangle(const FaceMesh& mesh, const std::vector<glm::vec3>& positions, glm::vec3 p) {
  std::uint32_t best = 0;
  float best_d = std::numeric_limits<float>::max();
  for (std::uint32_t t = 0; t < mesh.triangles.size(); ++t) {
    if (!surface::walkable(mesh, t)) continue;
    const auto& k = mesh.triangles[t];
    const glm::vec3 c = (positions[k[0]] + positions[k[1]] + positions[k[2]]) / 3.0f;
    const float d = glm::dot(c - p, c - p);
    if (d < best_d) {
      best_d = d;
      best = t;
    }
  }
  return best;
}

float signed_distance_to_skin(const FaceMesh& mesh, const std::vector<glm::vec3>& positions, glm::vec3 p) {
  float best = std::numeric_limits<float>::max();
  std::uint32_t best_t = 0;
  for (std::uint32_t t = 0; t < mesh.triangles.size(); ++t) {
    if (!surface::walkable(mesh, t)) continue;
    // The distance to the triangle's box first: a lower bound, so most triangles cost six compares.
    const auto& k = mesh.triangles[t];
    const glm::vec3 lo = glm::min(glm::min(positions[k[0]], positions[k[1]]), positions[k[2]]);
    const glm::vec3 hi = glm::max(glm::max(positions[k[0]], positions[k[1]]), positions[k[2]]);
    const glm::vec3 gap = glm::max(glm::max(lo - p, p - hi), glm::vec3(0.0f));
    if (glm::length(gap) >= best) continue;
    const float d = surface::distance_to_triangle(mesh, positions, t, p);
    if (d < best) {
      best = d;
      best_t = t;
    }
  }
  const auto& k = mesh.triangles[best_t];
  const glm::vec3 n = surface::triangle_normal(mesh, positions, best_t);
  return glm::dot(p - positions[k[0]], n) < 0.0f ? -best : best;
}

std::optional<RayHit> first_hit(const FaceMesh& mesh, const std::vector<glm::vec3>& positions, glm::vec3 origin,
                                glm::vec3 dir) {
  std::optional<RayHit> best;
  for (std::uint32_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& k = mesh.triangles[t];
    const glm::vec3 a = positions[k[0]], e1 = positions[k[1]] - a, e2 = positions[k[2]] - a;
    const glm::vec3 pv = glm::cross(dir, e2);
    const float det = glm::dot(e1, pv);
    if (det == 0.0f) continue;
    const glm::vec3 s = origin - a;
    const float u = glm::dot(s, pv) / det;
    const glm::vec3 q = glm::cross(s, e1);
    const float v = glm::dot(dir, q) / det;
    const float t_hit = glm::dot(e2, q) / det;
    if (u < 0.0f || v < 0.0f || u + v > 1.0f || !(t_hit > 0.0f)) continue;
    if (!best || t_hit < best->t) best = RayHit{t, t_hit, origin + t_hit * dir};
  }
  return best;
}

glm::vec3 region_centre(const FaceMesh& mesh, std::string_view name) {
  for (const FaceRegion& r : mesh.regions) {
    if (r.name != name) continue;
    glm::vec3 sum(0.0f);
    for (std::uint32_t v : r.vertices) sum += mesh.rest_positions[v];
    return r.vertices.empty() ? sum : sum / static_cast<float>(r.vertices.size());
  }
  return glm::vec3(std::numeric_limits<float>::quiet_NaN());
}

bool in_region(const FaceMesh& mesh, std::uint32_t t, std::string_view name) {
  const FaceRegion* r = mesh.find_region(name);
  if (r == nullptr) return false;
  for (std::uint32_t v : mesh.triangles[t])
    if (std::binary_search(r->vertices.begin(), r->vertices.end(), v)) return true;
  return false;
}

std::vector<float> morph(const FaceMesh& mesh, std::initializer_list<std::pair<std::string_view, float>> weights) {
  std::vector<float> w(mesh.morph_targets.size(), 0.0f);
  for (const auto& [name, value] : weights)
    if (auto i = mesh.find_morph_target(name)) w[*i] = value;
  return w;
}

}  // namespace xf::test
