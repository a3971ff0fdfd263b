#pragma once
// The ICT head and brute-force mesh queries for tests, without a world.
#include <glm/glm.hpp>
#include <initializer_list>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <xf/assets/face_mesh.hpp>

namespace xf::test {

// The ICT head (tests/data/assets/ict-facekit), loaded once per process; null (with the reason in
// `error`) when it cannot be loaded.
std::shared_ptr<const FaceMesh> ict_head(std::string* error = nullptr);

// Skin triangle whose centroid is nearest p (brute force).
std::uint32_t nearest_skin_triangle(const FaceMesh& mesh, const std::vector<glm::vec3>& positions, glm::vec3 p);
// Signed distance from p to the skin (brute force over every skin triangle; sign by the nearest
// triangle's normal: negative = inside the head).
float signed_distance_to_skin(const FaceMesh& mesh, const std::vector<glm::vec3>& positions, glm::vec3 p);
// First triangle (any material, either side) hit by the ray origin + t·dir, t > 0 (brute force,
// independent of the fluid's collider).
struct RayHit {
  std::uint32_t triangle = 0;
  float t = 0.0f;
  glm::vec3 point{0.0f};
};
std::optional<RayHit> first_hit(const FaceMesh& mesh, const std::vector<glm::vec3>& positions, glm::vec3 origin,
                                glm::vec3 dir);
// Mean position of a region's vertices at rest.
glm::vec3 region_centre(const FaceMesh& mesh, std::string_view name);
// Whether triangle t touches region `name`.
bool in_region(const FaceMesh& mesh, std::uint32_t t, std::string_view name);
std::vector<float> morph(const FaceMesh& mesh, std::initializer_list<std::pair<std::string_view, float>> weights);

}  // namespace xf::test
