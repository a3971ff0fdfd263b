#pragma once
// A world with the ICT head, the fluid stages and an optional face animation in the expression
// stage (standing in for the expression system: morph weights as a function of the tick).
#include <functional>
#include <memory>
#include <optional>
#include <string_view>
#include <vector>

#include <components/emotion.hpp>
#include <components/face.hpp>
#include <systems/fluid/fluid.hpp>
#include <xf/assets/face_mesh.hpp>
#include <xf/ecs/clock.hpp>

namespace xf::test {

// The ICT head (tests/data/assets/ict-facekit), loaded once per process; null (with the reason in
// `error`) when it cannot be loaded.
std::shared_ptr<const FaceMesh> ict_head(std::string* error = nullptr);

struct FluidScene {
  World world;
  Schedule schedule;
  Entity face{};
  std::shared_ptr<const FaceMesh> mesh;
  // Morph weights for a tick (size = morph target count); empty function = the face stays at rest.
  std::function<std::vector<float>(std::uint64_t tick)> animation;

  explicit FluidScene(const FluidSettings& settings = {}, unsigned threads = 1, std::uint64_t seed = 1234);
  void tick(int count = 1);
  [[nodiscard]] const Face& face_component() const { return world.get<Face>(face); }
  // Adds p as a particle of this face (mass and density of the settings, a long life), counted
  // like an emission so that the balance holds; returns its entity.
  Entity add(Particle p);
  // Adds a particle on triangle t at barycentric bc (attached), returns its entity.
  Entity place(std::uint32_t t, glm::vec2 bc);
  // Adds a free-falling particle at `position` (face space) moving at `velocity`.
  Entity release(glm::vec3 position, glm::vec3 velocity = glm::vec3(0.0f));
  // A ball of particles around the skin point nearest `centre`, on the skin (for "a drop").
  std::vector<Entity> place_drop(glm::vec3 centre, int count);
  Entity add_emitter(const FluidEmitter& emitter);
};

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
std::optional<RayHit> first_hit(const FaceMesh& mesh, const std::vector<glm::vec3>& positions, glm::vec3 origin, glm::vec3 dir);
// Mean position of a region's vertices at rest.
glm::vec3 region_centre(const FaceMesh& mesh, std::string_view name);
std::vector<float> morph(const FaceMesh& mesh, std::initializer_list<std::pair<std::string_view, float>> weights);

}  // namespace xf::test
