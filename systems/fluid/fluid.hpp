#pragma once
// Sweat and tears: the fluid stages of the fixed tick, their settings and what they report. The
// work is done by xf::surface (drops on a moving face) and xf::fluid (SPH); the model and the
// stages' data flow are in docs/design.md, section Fluid.
//
//   emit                emit_system                emitters spawn particles (world RNG, command buffer)
//   sph_step            sph_step_system            SPH on each face's particles; falling drops land
//   surface_constraint  surface_constraint_system  the skin carries drops, they walk, detach, drip
//                       drying_system              Wetness dries (and is added to faces without one)
//
//   xf::install_fluid(world, schedule);             // after install_core(); needs a FaceLibrary
//   world.add<xf::FluidEmitter>(world.create(), xf::make_sweat_emitter(face_entity));
#include <components/face.hpp>
#include <cstdint>
#include <glm/glm.hpp>
#include <string>
#include <tuple>
#include <vector>

#include <xf/ecs/schedule.hpp>
#include <xf/ecs/world.hpp>

namespace xf {

namespace fluid {
struct SphParams;
}

// Fluid parameters (a state resource, "fluid_settings"). Face scale: a particle is a 1 mm cube of
// water, 1 µL, 1 mg; h = 2 mm. The defaults meet the step's stability conditions (docs/design.md).
struct FluidSettings {
  float spacing = 1.0e-3f;             // m, rest particle spacing (particle volume = spacing³)
  float support_radius = 2.0e-3f;      // m, h
  float rest_density = 1000.0f;        // kg/m³
  float stiffness = 0.005f;            // m²/s² (speed of sound 0.071 m/s)
  float viscosity = 0.02f;             // Müller μ
  float cohesion = 0.02f;              // Akinci γ
  float max_sph_acceleration = 50.0f;  // m/s², a safety clamp
  std::uint32_t substeps = 3;
  glm::vec3 gravity{0.0f, -9.81f, 0.0f};  // world space, m/s²
  // Skin contact (water beads on skin). Thresholds are for one isolated particle and fall with the
  // local drop size s = ρ_i / ρ_self (ρ_self: a particle's own density).
  float pinning = 12.0f;                        // m/s²: tangential pull needed to start a drop of size 1 running
  float adhesion = 10.0f;                       // m/s²: pull away from the skin a drop of size 1 withstands
  float drag = 150.0f;                          // 1/s: running-drop friction (terminal speed = pull / drag)
  float stop_speed = 2.0e-3f;                   // m/s: a running drop slower than this, with too little pull, stops
  float remove_below = 0.05f;                   // m below the face's lowest point a falling drop is removed
  std::uint32_t max_particles = 6000;           // over the world; emission beyond it is refused and counted
  std::uint32_t max_particles_per_face = 2000;  // 0: none; so one face's tears cannot starve another
};

constexpr auto xf_fields(const FluidSettings*) {
  return std::tuple{&FluidSettings::spacing,
                    &FluidSettings::support_radius,
                    &FluidSettings::rest_density,
                    &FluidSettings::stiffness,
                    &FluidSettings::viscosity,
                    &FluidSettings::cohesion,
                    &FluidSettings::max_sph_acceleration,
                    &FluidSettings::substeps,
                    &FluidSettings::gravity,
                    &FluidSettings::pinning,
                    &FluidSettings::adhesion,
                    &FluidSettings::drag,
                    &FluidSettings::stop_speed,
                    &FluidSettings::remove_below,
                    &FluidSettings::max_particles,
                    &FluidSettings::max_particles_per_face};
}

// The SPH parameters for a face-space solve (gravity set by the caller).
fluid::SphParams sph_params(const FluidSettings& s);
// Mass of one particle: the lattice mass for which a bead at rest spacing has the rest density.
float particle_mass(const FluidSettings& s);

// Counters (a state resource, "fluid_stats"): they are part of what a run produced.
struct FluidStats {
  std::uint64_t emitted = 0;
  std::uint64_t removed = 0;  // = lifetime + below + invalid + absorbed
  std::uint64_t removed_lifetime = 0;
  std::uint64_t removed_below = 0;             // fell below the head
  std::uint64_t removed_invalid = 0;           // non-finite state or a face that vanished
  std::uint64_t removed_absorbed = 0;          // a falling drop hit the eyeball, tear film, lashes, teeth or mouth
  std::uint64_t refused_by_cap = 0;            // emissions refused: max_particles or max_particles_per_face reached
  std::uint64_t detached = 0;                  // left the skin (dripped, fell off an edge)
  std::uint64_t landed = 0;                    // falling drops that hit the skin and re-attached
  std::uint64_t ever_inside = 0;               // particles found below the skin (should stay 0)
  std::uint64_t emit_errors = 0;               // emitter ticks skipped: no face, no mesh, no such region
  std::vector<std::string> left_region_names;  // where drops left the face, first-seen order
  std::vector<std::uint64_t> left_region_counts;
};

constexpr auto xf_fields(const FluidStats*) {
  return std::tuple{&FluidStats::emitted,           &FluidStats::removed,         &FluidStats::removed_lifetime,
                    &FluidStats::removed_below,     &FluidStats::removed_invalid, &FluidStats::removed_absorbed,
                    &FluidStats::refused_by_cap,    &FluidStats::detached,        &FluidStats::landed,
                    &FluidStats::ever_inside,       &FluidStats::emit_errors,     &FluidStats::left_region_names,
                    &FluidStats::left_region_counts};
}

// Wall-clock cost of the last tick per stage (transient: not simulation state). sph_faces_ms: the
// faces' solves summed over the threads (threads × sph_ms minus it is time spent waiting).
struct FluidTimings {
  double emit_ms = 0.0, sph_ms = 0.0, surface_ms = 0.0;
  double total_emit_ms = 0.0, total_sph_ms = 0.0, total_surface_ms = 0.0;
  double sph_faces_ms = 0.0, total_sph_faces_ms = 0.0;
  std::uint64_t ticks = 0;
};

// The stages (free functions, one per stage; drying_system runs after the surface constraint).
void emit_system(World& world);
void sph_step_system(World& world);
void surface_constraint_system(World& world);
void drying_system(World& world);

// Registers Particle, FluidEmitter, Wetness and the resources above, and adds the systems to the
// emit, sph_step and surface_constraint stages. They run on the world's worker threads: `threads`
// in all when given, else the pool the world has, else 2 (results are the same for any count).
// Needs install_core() first (clock, RNG).
void install_fluid(World& world, Schedule& schedule, const FluidSettings& settings = {}, unsigned threads = 0);

}  // namespace xf
