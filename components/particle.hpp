#pragma once
// Particle: one droplet particle of sweat or tears, an entity of its own so a game can inspect, tag
// or destroy single drops. The fluid stages keep the storage grouped by face and move these in
// place (xf/surface/drops.hpp), so this plain struct is the one truth that is hashed and
// snapshotted. Only what a later stage or the renderer reads is kept: density (the surface
// constraint sizes drops by it) and mass (the renderer draws a drop's volume from it).
#include <cstdint>
#include <glm/glm.hpp>
#include <tuple>

#include <xf/ecs/entity.hpp>
#include <xf/surface/drop_state.hpp>

namespace xf {

using ParticleState = surface::DropState;
inline constexpr std::uint8_t particle_flag_ever_inside = surface::drop_flag::ever_inside;
inline constexpr std::uint8_t particle_flag_dropping = surface::drop_flag::dropping;
inline constexpr std::uint8_t particle_flag_absorbed = surface::drop_flag::absorbed;

struct Particle {
  glm::vec3 position{0.0f};     // face space of `face` (metres)
  glm::vec3 velocity{0.0f};     // face space; on the skin: relative to the skin
  float density = 0.0f;         // SPH ρ (kg/m³) of the last substep
  float mass = 0.0f;            // kg
  float age = 0.0f;             // s since emission
  float lifetime = 0.0f;        // s; removed when age reaches it
  Entity emitter{};             // the FluidEmitter entity that made it
  Entity face{};                // the Face entity it belongs to
  std::uint32_t triangle = 0;   // face triangle it sits on (attached/sliding), last one otherwise
  glm::vec2 barycentric{0.0f};  // weights of the triangle's corners b and c (a = 1 − x − y)
  ParticleState state = ParticleState::attached;
  std::uint8_t flags = 0;
};

constexpr auto xf_fields(const Particle*) {
  return std::tuple{&Particle::position, &Particle::velocity,    &Particle::density, &Particle::mass,
                    &Particle::age,      &Particle::lifetime,    &Particle::emitter, &Particle::face,
                    &Particle::triangle, &Particle::barycentric, &Particle::state,   &Particle::flags};
}

// Opacity for drawing: 1 until the last `fade_out` seconds of its life, then linearly to 0.
inline float particle_opacity(const Particle& p, float fade_out) {
  if (fade_out <= 0.0f) return p.age < p.lifetime ? 1.0f : 0.0f;
  const float left = (p.lifetime - p.age) / fade_out;
  return left <= 0.0f ? 0.0f : (left >= 1.0f ? 1.0f : left);
}

}  // namespace xf
