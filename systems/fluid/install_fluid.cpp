#include <components/face.hpp>
#include <components/fluid_emitter.hpp>
#include <xf/fluid/sph.hpp>

#include "systems/fluid/scratch.hpp"

namespace xf {

float particle_mass(const FluidSettings& s) {
  return fluid::mass_for_lattice(s.rest_density, s.spacing, s.support_radius);
}

fluid::SphParams sph_params(const FluidSettings& s) {
  fluid::SphParams p;
  p.support_radius = s.support_radius;
  p.rest_density = s.rest_density;
  p.stiffness = s.stiffness;
  p.viscosity = s.viscosity;
  p.cohesion = s.cohesion;
  p.particle_mass = particle_mass(s);
  p.max_acceleration = s.max_sph_acceleration;
  return p;
}

namespace {

// World gravity in a face's own space (`g` itself where face_to_world cannot be inverted).
glm::vec3 face_gravity(const Face& face, glm::vec3 g) {
  const glm::mat3 linear(face.face_to_world);
  const float det = glm::determinant(linear);
  if (!(std::abs(det) > 1e-12f)) return g;
  return glm::inverse(linear) * g;
}

// A face mesh's collider, built the first time a face wears it and kept.
const surface::FaceCollider* collider_for(FluidScratch& scratch, const std::shared_ptr<const FaceMesh>& mesh) {
  for (const auto& [m, c] : scratch.colliders)
    if (m == mesh) return c.get();
  scratch.colliders.emplace_back(mesh,
                                 std::make_shared<const surface::FaceCollider>(surface::FaceCollider::build(*mesh)));
  return scratch.colliders.back().second.get();
}

}  // namespace

void resolve_faces(World& world, FluidScratch& scratch, bool whole) {
  const glm::vec3 g = world.resource<FluidSettings>().gravity;
  const auto* library = world.try_resource<FaceLibrary>();
  scratch.faces.resize(scratch.grouping.group_count);
  for (std::size_t k = 0; k < scratch.grouping.group_count; ++k) {
    FaceJob& job = scratch.faces[k];
    job = FaceJob{};
    job.entity = scratch.grouping.groups[k].face;
    job.face.gravity = g;
    const Face* face = world.try_get<Face>(job.entity);
    if (face == nullptr || library == nullptr || face->mesh >= library->meshes.size()) continue;
    const std::shared_ptr<const FaceMesh>& mesh = library->meshes[face->mesh];
    if (!mesh || (whole && face->positions.size() != mesh->rest_positions.size())) continue;
    job.component = face;
    job.face = {mesh.get(),
                &face->positions,
                &face->previous_positions,
                &face->morph_weights,
                collider_for(scratch, mesh),
                face_gravity(*face, g)};
  }
}

void record_stage_ms(World& world, std::chrono::steady_clock::time_point started, double FluidTimings::*last,
                     double FluidTimings::*total) {
  if (auto* t = world.try_resource<FluidTimings>()) {
    t->*last = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - started).count();
    t->*total += t->*last;
  }
}

void install_fluid(World& world, Schedule& schedule, const FluidSettings& settings, unsigned threads) {
  if (!world.is_registered<Particle>()) world.register_component<Particle>("Particle");
  if (!world.is_registered<FluidEmitter>()) world.register_component<FluidEmitter>("FluidEmitter");
  if (!world.is_registered<Wetness>()) world.register_component<Wetness>("Wetness");
  world.set_resource<FluidSettings>("fluid_settings", settings, Persistence::state);
  world.set_resource<FluidStats>("fluid_stats", FluidStats{}, Persistence::state);
  world.set_resource<FluidTimings>("fluid_timings", FluidTimings{}, Persistence::transient);
  if (threads != 0 || workers(world) == nullptr) install_workers(world, threads != 0 ? threads : 2u);
  world.set_resource<FluidScratch>("fluid_scratch", FluidScratch{}, Persistence::transient);
  world.set_resource<FaceLowestPoints>("face_lowest_points", FaceLowestPoints{}, Persistence::transient);
  schedule.add_system(stage::emit, "emit_system", &emit_system);
  schedule.add_system(stage::sph_step, "sph_step_system", &sph_step_system);
  schedule.add_system(stage::surface_constraint, "surface_constraint_system", &surface_constraint_system);
  schedule.add_system(stage::surface_constraint, "drying_system", &drying_system);
}

}  // namespace xf
