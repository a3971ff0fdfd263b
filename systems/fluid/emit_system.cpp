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
#include <xf/surface/geometry.hpp>
#include <xf/surface/sampling.hpp>

#include "systems/fluid/scratch.hpp"

namespace xf {

namespace {

constexpr float bead_reach = 0.003f;          // m: beads further apart at rest never touch
constexpr float bead_evaporation_s = 300.0f;  // s, e-folding time of a bead drying on warm skin
// Particles a bead is handed over as once it holds their volume (1: the SPH merges them into runs).
constexpr std::uint32_t bead_run_particles = 1;

// The regions an emitter draws from, with a weight each.
std::vector<surface::WeightedRegion> source_regions(const FluidEmitter& em) {
  if (!em.region.empty()) return {{em.region, 1.0f}};
  if (em.kind == FluidKind::tears) {
    if (em.side == FaceSide::left)
      return {{region_names::lower_lid_margin_left, 1.0f}, {region_names::inner_eye_corner_left, 1.0f}};
    return {{region_names::lower_lid_margin_right, 1.0f}, {region_names::inner_eye_corner_right, 1.0f}};
  }
  std::vector<surface::WeightedRegion> out;
  for (const PatternRegion& r : sweat_pattern_regions(em.pattern)) out.push_back({r.name, r.weight});
  return out;
}

// Where each pore of the emitter sits on `positions` (the rest pose or the current one).
std::vector<glm::vec3> pore_positions(const FaceMesh& mesh, const std::vector<glm::vec3>& positions,
                                      const FluidEmitter& em) {
  std::vector<glm::vec3> out(em.pore_triangles.size());
  for (std::size_t i = 0; i < out.size(); ++i)
    out[i] = surface::point_on(mesh, positions, em.pore_triangles[i], em.pore_barycentrics[i]);
  return out;
}

bool bead_mode(const FluidEmitter& em) { return em.kind == FluidKind::sweat && em.mode == EmitMode::beads; }

// The emitter's pores (sweat) or lacrimal sources (tears), sampled once; in bead mode each pore
// gets an empty bead and its neighbours within reach.
bool sample_sources(const FaceMesh& mesh, const Face& face, FluidEmitter& em, Pcg32& rng) {
  const std::uint32_t count = em.kind == FluidKind::tears ? std::max(em.pore_count, 16u)
                              : bead_mode(em)             ? std::clamp(em.bead_pores, 1u, max_emitter_pores)
                                                          : std::max(em.pore_count, 1u);
  const std::vector<surface::WeightedRegion> regions = source_regions(em);
  if (!surface::sample_skin(mesh, face.positions, regions, count, rng, em.pore_triangles, em.pore_barycentrics))
    return false;
  em.bead_volumes.clear();
  em.bead_pairs.clear();
  em.bead_pair_distances.clear();
  if (bead_mode(em)) {
    const std::vector<glm::vec3> rest = pore_positions(mesh, mesh.rest_positions, em);
    em.bead_volumes.assign(em.pore_triangles.size(), 0.0f);
    em.bead_pairs = beads::neighbour_pairs(rest, bead_reach);
    em.bead_pair_distances = beads::pair_distances(rest, em.bead_pairs);
  }
  return true;
}

float target_drive(const FluidEmitter& em, const Emotion* emotion) {
  if (em.manual_drive >= 0.0f) return std::min(em.manual_drive, 1.0f);
  if (emotion == nullptr) return 0.0f;
  return emotion_drive(em.threshold, *emotion);
}

// The lagged arousal's step (first-order, rise and fall times of their own) and the emission rate
// (µL/s) it gives.
double step_drive(FluidEmitter& em, const Emotion* emotion, float dt) {
  const float target = target_drive(em, emotion);
  const float tau = target > em.drive ? em.rise_time : em.fall_time;
  em.drive += (target - em.drive) * (tau > 0.0f ? 1.0f - std::exp(-dt / tau) : 1.0f);
  em.drive = std::clamp(em.drive, 0.0f, 1.0f);
  if (!std::isfinite(em.drive)) em.drive = 0.0f;
  return std::max(0.0, double(em.rate)) * std::pow(double(em.drive), double(std::max(em.rate_exponent, 0.1f)));
}

// One tick of a bead-mode emitter's field (touches only `em`, draws no random numbers): the
// secretion feeds the pores' beads; a bead big enough to run (bead_run_particles particles' volume)
// is handed over, in `out`. A far character's beads hand nothing over and step every
// far_update_stride ticks (`due`), the secretion of the ticks between kept in `owed` (µL), so no
// volume is lost. False: nothing to do (nothing secreted yet, nothing to dry).
bool step_bead_field(FluidEmitter& em, double rate_ul, float dt, float particle_volume, bool far, bool due,
                     std::vector<beads::Handover>& out) {
  out.clear();
  if (!(rate_ul > 0.0) && em.bead_volumes.empty()) return false;
  const float handover = far ? 0.0f : bead_run_particles * particle_volume;  // 0: none handed over
  const double owed_ul = em.owed;
  float elapsed = dt;
  em.owed = 0.0f;
  if (far) {
    if (!due) {
      em.owed = static_cast<float>(rate_ul * dt + owed_ul);
      return true;
    }
    elapsed = dt * static_cast<float>(far_update_stride);
  }
  const double secreted_m3 = owed_ul > 0.0 ? (rate_ul * dt + owed_ul) * 1e-9 : rate_ul * 1e-9 * dt;
  beads::step(em.bead_volumes, em.bead_pairs, em.bead_pair_distances, secreted_m3, handover,
              std::exp(-elapsed / bead_evaporation_s), out);
  return true;
}

bool needs_sources(const FluidEmitter& em) {
  return em.pore_triangles.empty() || (bead_mode(em) && (em.bead_volumes.size() != em.pore_triangles.size() ||
                                                         em.bead_pair_distances.size() != em.bead_pairs.size()));
}

// A bead-mode emitter whose field is stepped ahead of the emission, on the worker threads.
struct BeadJob {
  FluidEmitter* em = nullptr;
  const Emotion* emotion = nullptr;
  bool far = false, due = false;
  bool active = false;  // the step had something to do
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
  std::vector<std::int32_t> job_of;  // per emitter in view order: its job, or -1
  world.view<FluidEmitter>().each([&](FluidEmitter& em) {
    job_of.push_back(-1);
    const Face* face = world.try_get<Face>(em.face);
    if (face == nullptr || library == nullptr || face->mesh >= library->meshes.size() || face->positions.empty())
      return;
    sanitize(em, library->get(face->mesh).triangles.size());
    if (!bead_mode(em) || needs_sources(em)) return;
    Emotion* emotion = world.try_get<Emotion>(em.face);
    if (emotion) sanitize(*emotion);  // here, once: faces share their Emotion between emitters
    const bool far = far_of(em.face);
    job_of.back() = static_cast<std::int32_t>(jobs.size());
    BeadJob next;
    next.em = &em;
    next.emotion = emotion;
    next.far = far;
    next.due = far && full_update_due(world.try_get<Detail>(em.face), em.face, clock(world).tick);
    jobs.push_back(std::move(next));
  });
  jobs::for_items(workers(world), jobs.size(), [&](std::size_t k, unsigned) {
    BeadJob& job = jobs[k];
    const double rate_ul = step_drive(*job.em, job.emotion, dt);
    job.active = step_bead_field(*job.em, rate_ul, dt, particle_volume, job.far, job.due, job.handovers);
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
    const double rate_ul = job >= 0 ? 0.0 : step_drive(em, emotion, dt);  // a job's drive has stepped
    const bool beads_here = bead_mode(em);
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
    if (needs_sources(em) && !sample_sources(mesh, *face, em, rng)) {
      ++stats.emit_errors;
      return;
    }
    const std::vector<glm::vec3>& positions = face->positions;
    std::uint32_t& on_face = face_count(em.face);
    const std::uint32_t face_cap = settings.max_particles_per_face > 0 ? settings.max_particles_per_face
                                                                       : std::numeric_limits<std::uint32_t>::max();
    // The caps hold: emission beyond them is refused and counted, never exceeded.
    const auto capped = [&] { return alive >= settings.max_particles || on_face >= face_cap; };
    const auto spawn = [&](std::uint32_t pore) {
      Particle p;
      p.triangle = em.pore_triangles[pore];
      // Spread ±1/4 of the triangle around the pore: coincident particles exert no pressure on each
      // other. Drawn one statement each (argument evaluation order is unspecified).
      const float spread_c = rng.uniform(-0.25f, 0.25f);
      const float spread_b = rng.uniform(-0.25f, 0.25f);
      glm::vec2 bc = em.pore_barycentrics[pore] + glm::vec2(spread_b, spread_c);
      bc = glm::clamp(bc, glm::vec2(0.0f), glm::vec2(1.0f));
      if (bc.x + bc.y > 1.0f) bc /= (bc.x + bc.y);
      p.barycentric = bc;
      p.position = surface::point_on(mesh, positions, p.triangle, bc);
      p.velocity = em.initial_velocity;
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
    if (beads_here) {
      // Each bead handed over becomes bead_run_particles particles, together.
      if (job < 0)
        step_bead_field(em, rate_ul, dt, particle_volume, far,
                        far && full_update_due(world.try_get<Detail>(em.face), em.face, clock(world).tick), handovers);
      for (const beads::Handover& h : job >= 0 ? jobs[static_cast<std::size_t>(job)].handovers : handovers)
        for (std::uint32_t k = 0; k < bead_run_particles; ++k) {
          if (capped()) {
            em.bead_volumes[h.pore] += particle_volume;  // refused: the volume stays on the skin
            ++stats.refused_by_cap;
            continue;
          }
          spawn(h.pore);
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
