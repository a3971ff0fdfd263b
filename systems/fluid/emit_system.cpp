// emit: each FluidEmitter follows its face's emotions with a lag and spawns particles (sweat at pores
// over the forehead pattern, tears along the lower lid margin and the inner eye corner) through the
// command buffer, with the world's RNG.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <string>

#include <components/detail.hpp>
#include <components/emotion.hpp>
#include <components/face.hpp>
#include <components/fluid_emitter.hpp>
#include <components/sanitize.hpp>
#include <xf/ecs/clock.hpp>
#include <xf/ecs/workers.hpp>
#include <xf/math/rng.hpp>

#include <xf/beads/bead_field.hpp>
#include <xf/emission/emitter.hpp>
#include <xf/surface/geometry.hpp>

#include "systems/fluid/scratch.hpp"

namespace xf {

namespace {

// A bead-mode emitter whose field is stepped ahead of the emission, on the worker threads.
struct BeadJob {
  FluidEmitter* em = nullptr;
  const Emotion* emotion = nullptr;
  bool far = false, due = false;
  const FaceMesh* mesh = nullptr;
  bool active = false;                    // the step had something to do
  std::vector<emission::SkinDrop> drops;  // its particles on the skin, which sweep its beads
  std::vector<std::uint32_t> joins;       // drops a particle of swept beads joins
  std::vector<beads::Handover> handovers;
};

}  // namespace

void emit_system(World& world) {
  const auto started = std::chrono::steady_clock::now();
  auto& settings = world.resource<FluidSettings>();
  auto& stats = world.resource<FluidStats>();
  auto& rng = world.resource<Pcg32>();
  const float dt = clock(world).dt();
  const auto* library = world.try_resource<FaceLibrary>();
  const double particle_volume_ul = double(settings.spacing) * settings.spacing * settings.spacing * 1e9;
  const float mass = particle_mass(settings);
  std::size_t alive = world.storage<Particle>().size();
  // Alive particles per face, kept up to date as this stage emits (by ascending face).
  surface::FaceCounts<Entity> per_face;
  if (settings.max_particles_per_face > 0) {
    FluidScratch* scratch = world.try_resource<FluidScratch>();
    (void)surface::count_by_face(world.storage<Particle>().values(), per_face, workers(world),
                                 scratch != nullptr ? &scratch->grouping.counting : nullptr);
  }
  const auto face_count = [&per_face](Entity f) -> std::uint32_t& { return surface::face_entry(per_face, f).second; };

  const bool have_detail = world.is_registered<Detail>();
  const float particle_volume = settings.spacing * settings.spacing * settings.spacing;
  const auto far_of = [&](Entity face) { return have_detail && is_far(world.try_get<Detail>(face)); };
  // The bead fields are independent: the ones ready to step (sources sampled) are stepped first, on
  // the worker threads; the loop below then only spawns their hand-overs, in emitter order, so the
  // world RNG is drawn in the same order as if each had been stepped in turn.
  std::vector<BeadJob> jobs;
  std::vector<std::int32_t> job_of;                              // per emitter in view order: its job, or -1
  std::vector<std::pair<Entity, std::uint32_t>> job_by_emitter;  // near fields' jobs, sorted by emitter below
  world.view<FluidEmitter>().each([&](Entity emitter, FluidEmitter& em) {
    job_of.push_back(-1);
    const Face* face = world.try_get<Face>(em.face);
    if (face == nullptr || library == nullptr || face->mesh >= library->meshes.size() || face->positions.empty())
      return;
    sanitize(em, library->get(face->mesh).triangles.size());
    if (!emission::bead_mode(em) || emission::needs_sources(em)) return;
    Emotion* emotion = world.try_get<Emotion>(em.face);
    if (emotion) sanitize(*emotion);  // here, once: faces share their Emotion between emitters
    const bool far = far_of(em.face);
    job_of.back() = static_cast<std::int32_t>(jobs.size());
    BeadJob next;
    next.em = &em;
    next.emotion = emotion;
    next.far = far;
    next.due = far && full_update_due(world.try_get<Detail>(em.face), em.face, clock(world).tick);
    next.mesh = &library->get(face->mesh);
    if (!far) job_by_emitter.emplace_back(emitter, static_cast<std::uint32_t>(jobs.size()));
    jobs.push_back(std::move(next));
  });
  // Each near field's own particles on the skin, in storage order: the drops that sweep its beads.
  std::sort(job_by_emitter.begin(), job_by_emitter.end());
  if (!job_by_emitter.empty())
    for (const Particle& p : world.storage<Particle>().values()) {
      if (p.state == ParticleState::free_fall || !(p.mass > 0.0f)) continue;
      const auto it = std::lower_bound(job_by_emitter.begin(), job_by_emitter.end(), p.emitter,
                                       [](const auto& entry, Entity e) { return entry.first < e; });
      if (it == job_by_emitter.end() || it->first != p.emitter) continue;
      // A particle a game wrote NaN into passes none of it on to what joins it.
      const glm::vec3 velocity =
          std::isfinite(p.velocity.x + p.velocity.y + p.velocity.z) ? p.velocity : glm::vec3(0.0f);
      jobs[it->second].drops.push_back(
          {p.triangle, p.barycentric, velocity, beads::cap_radius(p.mass / settings.rest_density)});
    }
  jobs::for_items(workers(world), jobs.size(), [&](std::size_t k, unsigned) {
    BeadJob& job = jobs[k];
    emission::sweep_beads(*job.em, *job.mesh, job.drops, particle_volume, job.joins);
    const double rate_ul = emission::step_drive(*job.em, job.emotion, dt);
    job.active = emission::step_bead_field(*job.em, rate_ul, dt, particle_volume, job.far, job.due, job.handovers);
  });

  std::vector<beads::Handover> handovers;
  std::size_t emitter_index = 0;
  world.view<FluidEmitter>().each([&](Entity emitter_entity, FluidEmitter& em) {
    const std::int32_t job = job_of[emitter_index++];
    if (job >= 0 && !jobs[static_cast<std::size_t>(job)].active) return;
    const Face* face = world.try_get<Face>(em.face);
    if (face == nullptr || library == nullptr || face->mesh >= library->meshes.size() || face->positions.empty()) {
      ++stats.emit_errors;
      return;
    }
    const FaceMesh& mesh = library->get(face->mesh);
    // Gameplay may write anything into FluidEmitter and Emotion: made sane before use (components/sanitize.hpp).
    sanitize(em, mesh.triangles.size());
    Emotion* emotion = world.try_get<Emotion>(em.face);
    if (emotion) sanitize(*emotion);
    const double rate_ul = job >= 0 ? 0.0 : emission::step_drive(em, emotion, dt);  // a job's drive has stepped
    const bool beads_here = emission::bead_mode(em);
    // A far character's sweat stays in its beads and its tears in the tear film (components/detail.hpp).
    const bool far = far_of(em.face);
    std::uint32_t due = 0;
    if (beads_here) {
      if (job < 0 && !(rate_ul > 0.0) && em.bead_volumes.empty()) return;  // nothing secreted yet, nothing to dry
    } else {
      if (far) return;
      em.owed += static_cast<float>(rate_ul * dt / particle_volume_ul);
      if (!std::isfinite(em.owed) || em.owed < 0.0f) em.owed = 0.0f;
      due = static_cast<std::uint32_t>(std::min(em.owed, 1.0e6f));
      if (due == 0) return;
      em.owed -= static_cast<float>(due);
    }
    if (emission::needs_sources(em) && !emission::sample_sources(mesh, face->positions, em, rng)) {
      ++stats.emit_errors;
      return;
    }
    const std::vector<glm::vec3>& positions = face->positions;
    std::uint32_t& on_face = face_count(em.face);
    const std::uint32_t face_cap = settings.max_particles_per_face > 0 ? settings.max_particles_per_face
                                                                       : std::numeric_limits<std::uint32_t>::max();
    // The caps hold: emission beyond them is refused and counted, never exceeded.
    const auto capped = [&] { return alive >= settings.max_particles || on_face >= face_cap; };
    const auto spawn_at = [&](std::uint32_t triangle, glm::vec2 barycentric, glm::vec3 velocity) {
      Particle p;
      p.triangle = triangle;
      // Spread ±1/4 of the triangle around the spot: coincident particles exert no pressure on each
      // other. Drawn one statement each (argument evaluation order is unspecified).
      const float spread_c = rng.uniform(-0.25f, 0.25f);
      const float spread_b = rng.uniform(-0.25f, 0.25f);
      glm::vec2 bc = barycentric + glm::vec2(spread_b, spread_c);
      bc = glm::clamp(bc, glm::vec2(0.0f), glm::vec2(1.0f));
      if (bc.x + bc.y > 1.0f) bc /= (bc.x + bc.y);
      p.barycentric = bc;
      p.position = surface::point_on(mesh, positions, p.triangle, bc);
      p.velocity = velocity;
      p.mass = mass;
      p.lifetime = em.lifetime;
      p.emitter = emitter_entity;
      p.face = em.face;
      p.density = settings.rest_density;
      if (em.mode == EmitMode::dropping) {
        p.state = ParticleState::free_fall;
        p.flags = particle_flag_dropping;
        p.position += surface::triangle_normal(mesh, positions, p.triangle) * settings.spacing;
      }
      const Entity e = world.commands().create();
      world.commands().add<Particle>(e, p);
      ++alive;
      ++on_face;
      ++em.emitted;
      ++stats.emitted;
    };
    const auto spawn = [&](std::uint32_t pore) {
      spawn_at(em.pore_triangles[pore], em.pore_barycentrics[pore], em.initial_velocity);
    };
    if (beads_here) {
      // Each bead handed over becomes bead_run_particles particles, together.
      if (job < 0)
        emission::step_bead_field(em, rate_ul, dt, particle_volume, far,
                                  far && full_update_due(world.try_get<Detail>(em.face), em.face, clock(world).tick),
                                  handovers);
      for (const beads::Handover& h : job >= 0 ? jobs[static_cast<std::size_t>(job)].handovers : handovers)
        for (std::uint32_t k = 0; k < emission::bead_run_particles; ++k) {
          if (capped()) {
            em.bead_volumes[h.pore] += particle_volume;  // refused: the volume stays on the skin
            ++stats.refused_by_cap;
            continue;
          }
          spawn(h.pore);
        }
      // The swept beads join the drops that took them, moving as they move.
      if (job >= 0)
        for (const std::uint32_t k : jobs[static_cast<std::size_t>(job)].joins) {
          const emission::SkinDrop& d = jobs[static_cast<std::size_t>(job)].drops[k];
          if (capped()) {
            em.swept += static_cast<float>(particle_volume_ul);  // refused: kept for a later tick
            ++stats.refused_by_cap;
            continue;
          }
          spawn_at(d.triangle, d.barycentric, d.velocity);
        }
      return;
    }
    for (std::uint32_t k = 0; k < due; ++k) {
      if (capped()) {
        stats.refused_by_cap += due - k;
        break;
      }
      spawn(rng.below(static_cast<std::uint32_t>(em.pore_triangles.size())));
    }
  });
  record_stage_ms(world, started, &FluidTimings::emit_ms, &FluidTimings::total_emit_ms);
}

}  // namespace xf
