// S3: what the fluid costs a game at its worst — 8 characters spawned by the plugin (the default
// emitters: sweat as a bead field handing beads over to the SPH, tears from both eyes), all in
// full fear and full sadness at once, timed at steady state 30 s in. One iteration = one whole
// fixed tick; the time reported is the fluid stages' alone (emit, SPH, surface constraint and
// drying, clocked around their stages), the rest of the tick (expression, blush) runs untimed.
//
// Counters: particles_per_face, beads_per_face (beads holding sweat), bytes_per_particle (the
// Particle component and the ECS's entries for it), working_set_kib (the stages' per-thread
// working sets), emit_ms / sph_ms / surface_ms (the stages' own clocks), bead_kib_per_face (the bead field's
// state: volumes, pores, coalescence pairs), fluid_ms (= the reported time).
#include <benchmark/benchmark.h>

#include <chrono>
#include <memory>

#include <components/emotion.hpp>
#include <components/fluid_emitter.hpp>
#include <components/particle.hpp>
#include <systems/fluid/scratch.hpp>
#include <xf/assets/loader.hpp>
#include <xf/ecs/clock.hpp>
#include <xf/plugin/extreme_face.hpp>

namespace {

using namespace xf;
using Clock = std::chrono::steady_clock;

// When the fluid stages began this tick, and how long they took; written by two systems the
// scene adds around them.
struct FluidClock {
  Clock::time_point began{};
  double seconds = 0.0;
};
FluidClock fluid_clock;

struct EmotionalFaces {
  World world;
  Schedule schedule;
  bool loaded = false;

  explicit EmotionalFaces(unsigned threads) {
    install_extreme_face(world, schedule, {.seed = 7, .threads = threads});
    LoadResult head = load_face(std::string(XF_TEST_ASSETS_DIR) + "/ict-facekit/ICTFaceModel_57targets_sparse.glb");
    if (!head.face) return;
    const FaceMeshId mesh = add_face_mesh(world, std::shared_ptr<const FaceMesh>(std::move(head.face)));
    for (int k = 0; k < 8; ++k) {
      CharacterOptions options;
      options.face_to_world[3] = glm::vec4(0.4f * static_cast<float>(k), 0.0f, 0.0f, 1.0f);
      Emotion& e = world.get<Emotion>(spawn_character(world, mesh, options));
      e[EmotionKind::fear] = 1.0f;
      e[EmotionKind::sadness] = 1.0f;
    }
    schedule.add_stage_before(stage::emit, "bench_fluid_begins");
    schedule.add_system("bench_fluid_begins", "clock_in", [](World&) { fluid_clock.began = Clock::now(); });
    schedule.add_stage_after(stage::surface_constraint, "bench_fluid_ends");
    schedule.add_system("bench_fluid_ends", "clock_out", [](World&) {
      fluid_clock.seconds = std::chrono::duration<double>(Clock::now() - fluid_clock.began).count();
    });
    loaded = true;
  }
  void tick() { schedule.run_tick(world); }
};

void BM_S3_EmotionalFaces(benchmark::State& state) {
  auto scene = std::make_unique<EmotionalFaces>(static_cast<unsigned>(state.range(0)));
  if (!scene->loaded) {
    state.SkipWithError("ICT head did not load");
    return;
  }
  const auto warm_up = static_cast<int>(30.0f / clock(scene->world).dt());
  for (int t = 0; t < warm_up; ++t) scene->tick();
  scene->world.resource<FluidTimings>() = FluidTimings{};
  double fluid_seconds = 0.0;
  for (auto _ : state) {
    scene->tick();
    state.SetIterationTime(fluid_clock.seconds);
    fluid_seconds += fluid_clock.seconds;
  }
  const auto particles = static_cast<double>(scene->world.storage<Particle>().size());
  std::size_t beads = 0, bead_bytes = 0;
  scene->world.view<const FluidEmitter>().each([&](const FluidEmitter& em) {
    for (float v : em.bead_volumes) beads += v > 0.0f;
    bead_bytes += em.bead_volumes.capacity() * sizeof(float) + em.pore_triangles.capacity() * sizeof(std::uint32_t) +
                  em.pore_barycentrics.capacity() * sizeof(glm::vec2) +
                  em.bead_pairs.capacity() * sizeof(em.bead_pairs[0]) +
                  em.bead_pair_distances.capacity() * sizeof(float);
  });
  state.counters["particles_per_face"] = particles / 8.0;
  state.counters["beads_per_face"] = static_cast<double>(beads) / 8.0;
  state.counters["bead_kib_per_face"] = static_cast<double>(bead_bytes) / 8.0 / 1024.0;
  // The Particle component, its dense entity entry, its sparse slot and the registry's slot, and
  // the fluid stages' per-thread working sets shared out over the particles.
  double working_sets = 0.0;
  for (const surface::Workspace& w : scene->world.resource<FluidScratch>().per_thread)
    working_sets += static_cast<double>(w.bytes());
  state.counters["bytes_per_particle"] =
      sizeof(Particle) + sizeof(Entity) + sizeof(std::uint32_t) + sizeof(std::uint32_t) + 1.0;
  state.counters["working_set_kib"] = working_sets / 1024.0;  // all threads, whatever the particle count
  const FluidTimings& tm = scene->world.resource<FluidTimings>();
  const double ticks = tm.ticks > 0 ? static_cast<double>(tm.ticks) : 1.0;
  state.counters["emit_ms"] = tm.total_emit_ms / ticks;
  state.counters["sph_ms"] = tm.total_sph_ms / ticks;
  state.counters["surface_ms"] = tm.total_surface_ms / ticks;
  state.counters["fluid_ms"] = 1e3 * fluid_seconds / static_cast<double>(state.iterations());
}
// A fixed stretch (5 s after the 30 s warm-up), so every run times the same part of the evening.
BENCHMARK(BM_S3_EmotionalFaces)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseManualTime()->Iterations(300);

}  // namespace

BENCHMARK_MAIN();
