#pragma once
// A world with the ICT head, the fluid stages and an optional face animation in the expression
// stage (standing in for the expression system: morph weights as a function of the tick).
#include <functional>
#include <memory>
#include <vector>

#include <components/emotion.hpp>
#include <components/face.hpp>
#include <components/fluid_emitter.hpp>
#include <components/particle.hpp>
#include <systems/fluid/fluid.hpp>
#include <xf/ecs/clock.hpp>

#include "face_fixture.hpp"

namespace xf::test {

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

}  // namespace xf::test
