// sph_step: groups the Particle storage by face (each face's particles contiguous, so the threads'
// faces share no cache lines), then runs xf::surface::step_drops on each face: SPH substeps with the
// skin's contact model, and falling drops against the posed face. Whole faces go to the threads; a
// single face is split inside the solver. Results are the same for any thread count.
#include <chrono>

#include <xf/ecs/clock.hpp>
#include <xf/fluid/sph.hpp>

#include "systems/fluid/scratch.hpp"

namespace xf {

void sph_step_system(World& world) {
  const auto started = std::chrono::steady_clock::now();
  const auto& settings = world.resource<FluidSettings>();
  auto& scratch = world.resource<FluidScratch>();
  auto& storage = world.storage<Particle>();
  std::vector<Particle>& particles = storage.values();
  jobs::WorkerPool* pool = workers(world);
  surface::sort_by_face(
      particles, storage.owner_group == nullptr,
      [&storage](std::uint32_t a, std::uint32_t b) { storage.swap_dense(a, b); }, scratch.grouping, pool);
  resolve_faces(world, scratch, false);
  scratch.prepare_threads(pool);
  const std::size_t groups = scratch.grouping.group_count;
  const float tick_dt = clock(world).dt();
  const fluid::SphParams base = sph_params(settings);
  const surface::ContactParams contact{settings.spacing,    settings.pinning,      settings.adhesion, settings.drag,
                                       settings.stop_speed, settings.remove_below, settings.substeps};
  auto solve = [&](std::size_t g, unsigned thread, jobs::WorkerPool* inner) {
    const auto began = std::chrono::steady_clock::now();
    FaceJob& job = scratch.faces[g];
    fluid::SphParams params = base;
    params.gravity = {job.face.gravity.x, job.face.gravity.y, job.face.gravity.z};
    surface::step_drops(job.face, params, contact, tick_dt, scratch.per_thread[thread], inner,
                        scratch.grouping.drops_of(g, particles), job.step);
    job.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count();
  };
  if (!jobs::runs_serially(pool, groups, 1))
    pool->for_items(groups, [&](std::size_t g, unsigned thread) { solve(g, thread, nullptr); });
  else
    jobs::for_items(nullptr, groups, [&](std::size_t g, unsigned) { solve(g, 0, pool); });

  // What the faces found, in face order; the lowest points for the surface stage.
  auto& stats = world.resource<FluidStats>();
  auto& lowest = world.resource<FaceLowestPoints>();
  lowest.entries.clear();
  double faces_ms = 0.0;
  for (const FaceJob& job : scratch.faces) {
    stats.landed += job.step.landed;
    stats.ever_inside += job.step.ever_inside;
    faces_ms += 1e3 * job.seconds;
    if (job.step.has_lowest)
      lowest.entries.push_back({job.entity, job.component->mesh, job.component->revision, job.step.lowest});
  }
  if (auto* timings = world.try_resource<FluidTimings>()) {
    timings->sph_faces_ms = faces_ms;
    timings->total_sph_faces_ms += faces_ms;
  }
  record_stage_ms(world, started, &FluidTimings::sph_ms, &FluidTimings::total_sph_ms);
}

}  // namespace xf
