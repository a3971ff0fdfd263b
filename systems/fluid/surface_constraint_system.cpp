// surface_constraint: runs xf::surface::constrain_drops on each face's particles (the skin carries
// them, they walk across triangles, are put on the surface, wet it, detach and drip; falling ones
// are removed below the face or when absorbed), faces on the threads; what each face decided is
// applied in face order afterwards, so results are the same for any thread count.
// drying_system: every face's Wetness dries with its e-folding time; a face without one gets one.
#include <chrono>
#include <cmath>

#include <xf/ecs/clock.hpp>
#include <xf/fluid/sph.hpp>

#include "systems/fluid/scratch.hpp"

namespace xf {

void surface_constraint_system(World& world) {
  const auto started = std::chrono::steady_clock::now();
  const auto& settings = world.resource<FluidSettings>();
  auto& stats = world.resource<FluidStats>();
  auto& scratch = world.resource<FluidScratch>();
  const auto& lowest = world.resource<FaceLowestPoints>();
  const float dt = clock(world).dt();
  const float per_self_density = 1.0f / surface::self_density(sph_params(settings));
  const surface::ContactParams contact{settings.spacing,    settings.pinning,      settings.adhesion, settings.drag,
                                       settings.stop_speed, settings.remove_below, settings.substeps};
  auto& storage = world.storage<Particle>();
  std::vector<Particle>& particles = storage.values();
  jobs::WorkerPool* pool = workers(world);
  surface::group_by_face(particles, scratch.grouping, pool);
  resolve_faces(world, scratch, true);
  const std::size_t groups = scratch.grouping.group_count;
  for (FaceJob& job : scratch.faces) {
    if (job.component == nullptr) continue;
    job.wet = world.try_get<Wetness>(job.entity);
    if (job.wet != nullptr && job.wet->value.size() != job.component->positions.size())
      job.wet->value.assign(job.component->positions.size(), 0.0f);
    job.known = lowest.find(job.entity, *job.component);
  }
  if (scratch.constrained.size() < groups) scratch.constrained.resize(groups);
  scratch.prepare_threads(pool);
  jobs::for_items(pool, groups, [&](std::size_t g, unsigned thread) {
    const FaceJob& job = scratch.faces[g];
    surface::constrain_drops(job.face, contact, per_self_density, dt, job.known,
                             job.wet != nullptr ? &job.wet->value : nullptr,
                             job.wet != nullptr ? job.wet->deposit : 0.0f, scratch.per_thread[thread],
                             scratch.grouping.drops_of(g, particles), scratch.constrained[g]);
  });

  for (std::size_t g = 0; g < groups; ++g) {
    const surface::ConstrainResult& r = scratch.constrained[g];
    for (const auto& [at, why] : r.removals) {
      world.commands().destroy(storage.entities()[at]);
      ++stats.removed;
      static constexpr std::uint64_t FluidStats::*by_reason[] = {
          &FluidStats::removed_lifetime, &FluidStats::removed_below, &FluidStats::removed_invalid,
          &FluidStats::removed_absorbed};  // in surface::Removal's order
      ++(stats.*by_reason[static_cast<std::size_t>(why)]);
    }
    stats.detached += r.detached;
    stats.ever_inside += r.ever_inside;
    for (std::size_t i = 0; i < r.left_region_names.size(); ++i)
      surface::count_left_region(stats.left_region_names, stats.left_region_counts, r.left_region_names[i],
                                 r.left_region_counts[i]);
  }
  record_stage_ms(world, started, &FluidTimings::surface_ms, &FluidTimings::total_surface_ms);
}

void drying_system(World& world) {
  const auto started = std::chrono::steady_clock::now();
  const float dt = clock(world).dt();
  std::vector<Wetness*> drying;
  world.view<Face>().each([&](Entity f, Face& fc) {
    Wetness* w = world.try_get<Wetness>(f);
    if (w == nullptr) {  // the one place a Wetness is added (from the next tick on)
      Wetness fresh;
      fresh.value.assign(fc.positions.size(), 0.0f);
      world.commands().add<Wetness>(f, std::move(fresh));
      return;
    }
    if (w->value.size() != fc.positions.size()) w->value.assign(fc.positions.size(), 0.0f);
    drying.push_back(w);
  });
  jobs::for_items(workers(world), drying.size(), [&](std::size_t i, unsigned) {
    Wetness& w = *drying[i];
    surface::dry(w.value, w.drying_time > 0.0f ? std::exp(-dt / w.drying_time) : 0.0f, Wetness::dry_below);
  });
  if (auto* t = world.try_resource<FluidTimings>()) {
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - started).count();
    t->surface_ms += ms;
    t->total_surface_ms += ms;
    ++t->ticks;
  }
}

}  // namespace xf
