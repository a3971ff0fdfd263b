#pragma once
// Particle: one droplet particle of sweat or tears — an entity of its own (as DESIGN says), so a
// game can inspect, tag or destroy single drops. The SPH step keeps the storage grouped by face
// and moves these in place (its solver reads them through a stride; see
// systems/fluid/sph_step_system.cpp), so this plain struct is the one truth that is hashed and
// snapshotted.
//
// One component, 72 bytes: the hot fields (position, velocity, state) and the cold ones (age,
// emitter) are used by the same two systems in the same tick, so splitting them would only add a
// second sparse lookup per particle. With the ECS's dense entity array and sparse page entry the
// whole cost is about 89 bytes a particle. Only what a later stage or the renderer reads is kept:
// SPH pressure is recomputed from the density every substep, so it lives in the SPH scratch only;
// density stays (the surface constraint sizes drops by it), mass stays (the renderer draws a
// drop's volume from it).
#include <cstdint>
#include <glm/glm.hpp>
#include <tuple>

#include <xf/ecs/entity.hpp>

namespace xf {

enum class ParticleState : std::uint8_t {
  attached,   // on the skin and held there (beading: adhesion and friction win)
  sliding,    // on the skin and running along it
  free_fall,  // off the skin: detached, dripped, or emitted in the "dropping" mode
};

inline constexpr std::uint8_t particle_flag_ever_inside = 1u;  // was once found below the skin (a bug if ever set)
inline constexpr std::uint8_t particle_flag_dropping = 2u;     // seed 001 "dropping sweat": emitted falling, not on the
                                                               // skin (cleared when it lands: it never passes through)
inline constexpr std::uint8_t particle_flag_absorbed = 4u;     // hit the eyeball, tear film, lashes, teeth or mouth: the
                                                               // surface constraint removes it this tick

struct Particle {
  glm::vec3 position{0.0f};  // face space of `face` (metres)
  glm::vec3 velocity{0.0f};  // face space; on the skin: relative to the skin
  float density = 0.0f;      // SPH ρ (kg/m³) of the last substep
  float mass = 0.0f;         // kg
  float age = 0.0f;          // s since emission
  float lifetime = 0.0f;     // s; removed when age reaches it
  Entity emitter{};          // the FluidEmitter entity that made it
  Entity face{};             // the Face entity it belongs to
  std::uint32_t triangle = 0;     // face triangle it sits on (attached/sliding), last one otherwise
  glm::vec2 barycentric{0.0f};    // weights of the triangle's corners b and c (a = 1 − x − y)
  ParticleState state = ParticleState::attached;
  std::uint8_t flags = 0;
};

constexpr auto xf_fields(const Particle*) {
  return std::tuple{&Particle::position, &Particle::velocity, &Particle::density, &Particle::mass,
                    &Particle::age,      &Particle::lifetime, &Particle::emitter,  &Particle::face,
                    &Particle::triangle, &Particle::barycentric, &Particle::state, &Particle::flags};
}

// Opacity for drawing: 1 until the last `fade_out` seconds of its life, then linearly to 0.
inline float particle_opacity(const Particle& p, float fade_out) {
  if (fade_out <= 0.0f) return p.age < p.lifetime ? 1.0f : 0.0f;
  const float left = (p.lifetime - p.age) / fade_out;
  return left <= 0.0f ? 0.0f : (left >= 1.0f ? 1.0f : left);
}

}  // namespace xf
