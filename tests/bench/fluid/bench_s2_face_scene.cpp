// S2: the face scene — 8 ICT heads side by side, each with forehead sweat and tears from both eyes,
// about 1,500 particles per face (the world's particle cap is 8 × 1,500 and the emitters run hot so
// it stays full). One iteration = the whole fluid cost of one 1/60 s tick: emit + 3 SPH substeps
// per face + surface constraint (+ applying their commands). The faces move (jawOpen,
// browInnerUp_L/R on a 3 s cycle); deforming them is the expression stage's cost and is not timed.
//
// Counters: ms per tick, particles (alive at the end), particles_per_face, bytes_per_particle (the
// Particle component + the ECS's dense entity entry and sparse slot + the entity registry's slot;
// the SPH working sets are one per thread, reused face after face, so they add their size divided
// by all particles), collider_kib_per_mesh (the falling drops' collider, shared by the faces).
#include <benchmark/benchmark.h>
#include <components/face.hpp>

#include <cmath>
#include <memory>
#include <string>

#include <vector>

#include <systems/fluid/scratch.hpp>
#include <xf/ecs/workers.hpp>
#include <xf/fluid/sph.hpp>

#include "fluid_scene.hpp"
#include "free_fluid.hpp"
#include "neighbour_list_solver.hpp"

namespace {

using namespace xf;

struct FaceScene {
  World world;
  Schedule schedule;  // unused: the fluid systems are called directly so that only they are timed
  std::vector<Entity> faces;
  std::shared_ptr<const FaceMesh> mesh;
  std::vector<float> weights;

  // With own_poses, each face runs the cycle a phase of its own (NPCs in different expressions):
  // every face's weights differ every tick, so each face's drop collider is posed for it.
  bool own_poses = false;

  explicit FaceScene(unsigned threads, bool own = false, bool main_thread_deform = false)
      : own_poses(own), deform_on_main_thread(main_thread_deform) {
    install_core(world, 2024);
    world.set_resource<FaceLibrary>("face_library", {}, Persistence::transient);
    world.register_component<Emotion>("Emotion");
    world.register_component<Face>("Face");
    FluidSettings settings;
    settings.max_particles = 8 * 1500;
    settings.max_particles_per_face = 1500;  // each face its ~1,500, not the first faces all of it
    install_fluid(world, schedule, settings, threads);
    mesh = xf::test::ict_head();
    if (!mesh) return;
    const FaceMeshId id = world.resource<FaceLibrary>().add(mesh);
    for (int k = 0; k < 8; ++k) {
      const Entity f = world.create();
      Face face = make_face(*mesh, id);
      face.face_to_world[3] = glm::vec4(0.4f * static_cast<float>(k), 0.0f, 0.0f, 1.0f);
      face.previous_positions = face.positions;
      world.add<Face>(f, std::move(face));
      world.add<Emotion>(f, Emotion{});
      FluidEmitter sweat = make_sweat_emitter(f, SweatPattern::forehead);
      sweat.manual_drive = 1.0f;
      sweat.rise_time = 0.05f;
      sweat.rate = 900.0f;
      sweat.lifetime = 120.0f;
      world.add<FluidEmitter>(world.create(), sweat);
      for (FaceSide side : {FaceSide::left, FaceSide::right}) {
        FluidEmitter tears = make_tear_emitter(f, side);
        tears.manual_drive = 1.0f;
        tears.rise_time = 0.05f;
        tears.rate = 200.0f;
        tears.lifetime = 120.0f;
        world.add<FluidEmitter>(world.create(), tears);
      }
      faces.push_back(f);
    }
  }
  // The faces move as the expression stage moves them (systems/expression): on the world's worker
  // threads, face by face in ascending entity order, the order in which the fluid stages then take
  // them, so each face's positions are written by the thread that simulates its drops. With
  // deform_on_main_thread, all on the calling thread instead (a game whose expression code runs
  // serially): every face the other thread simulates must then first be fetched from this core.
  bool deform_on_main_thread = false;
  std::vector<std::vector<float>> face_weights;
  void deform() {
    face_weights.resize(faces.size());
    for (std::size_t k = 0; k < faces.size(); ++k) {
      const float phase = own_poses ? 0.4f * static_cast<float>(k) : 0.0f;  // s
      const float t = static_cast<float>(clock(world).tick) / 60.0f + phase;
      const float w = 0.5f - 0.5f * std::cos(t * 2.0f);
      if (k == 0 || own_poses)
        weights = xf::test::morph(*mesh, {{"jawOpen", w}, {"browInnerUp_L", w}, {"browInnerUp_R", w}});
      face_weights[k] = weights;
    }
    std::vector<Face*> moving;  // faces[] is in ascending entity order (created one after another)
    for (const Entity f : faces) moving.push_back(&world.get<Face>(f));
    jobs::for_items(deform_on_main_thread ? nullptr : workers(world), moving.size(), [&](std::size_t k, unsigned) {
      Face& fc = *moving[k];
      fc.previous_positions = fc.positions;
      fc.morph_weights = face_weights[k];  // positions are the morph of these (the drops' collider relies on it)
      apply_morph_targets(*mesh, fc.morph_weights, fc.positions);
      ++fc.revision;
    });
  }
  void fluid_tick() {
    emit_system(world);
    world.apply_commands();
    sph_step_system(world);
    world.apply_commands();
    surface_constraint_system(world);
    drying_system(world);
    world.apply_commands();
    ++clock(world).tick;
  }

  void fill() {
    for (int i = 0; i < 360; ++i) {  // 6 s to fill the faces
      deform();
      fluid_tick();
    }
  }
  // One face's particles as SPH input (face space).
  [[nodiscard]] fluid::bench::ParticleArrays face_particles(Entity f) {
    fluid::bench::ParticleArrays a;
    for (const Particle& p : world.storage<Particle>().values())
      if (p.face == f) {
        a.push(p.position.x, p.position.y, p.position.z);
        a.vx.back() = p.velocity.x;
        a.vy.back() = p.velocity.y;
        a.vz.back() = p.velocity.z;
      }
    return a;
  }
};

// The SPH core alone on one filled face's ~1,500 drops (one substep's compute(), 1 thread): what
// the sph stage pays per particle and substep before the systems' own work. Args: the copy of the
// hot loops (1 AVX2, 2 AVX-512, 3 the best the CPU has; the label names the one that ran), and the
// solver (0 the benchmark support's neighbour lists, 1 the library's SphSolver: what the sph stage uses).
template <class Solver>
void one_face_solve(benchmark::State& state, FaceScene& scene, const char* method) {
  fluid::bench::ParticleArrays a = scene.face_particles(scene.faces.front());
  Solver solver(sph_params(FluidSettings{}));
  solver.set_simd(static_cast<fluid::SimdLevel>(state.range(0)));
  state.SetLabel(std::string(solver.simd_name()) + " " + method);
  std::uint64_t pairs = 0;
  for (auto _ : state) {
    solver.compute(a.particles(), a.forces());
    pairs += solver.last_pair_count();
  }
  const double n = static_cast<double>(a.size());
  state.counters["particles"] = n;
  state.counters["neighbours"] = static_cast<double>(pairs) / (static_cast<double>(state.iterations()) * n);
  state.counters["ns_per_particle"] =
      benchmark::Counter(n * 1e-9, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
void BM_S2_OneFaceSolve(benchmark::State& state) {
  auto scene = std::make_unique<FaceScene>(1);
  if (!scene->mesh) {
    state.SkipWithError("ICT head did not load");
    return;
  }
  scene->fill();
  if (state.range(1) != 0)
    one_face_solve<fluid::SphSolver>(state, *scene, "pairs");
  else
    one_face_solve<fluid::bench::NeighbourListSolver>(state, *scene, "lists");
}
BENCHMARK(BM_S2_OneFaceSolve)->ArgsProduct({{1, 2, 3}, {0, 1}})->Unit(benchmark::kMicrosecond)->UseRealTime();

void face_scene(benchmark::State& state, bool own_poses, bool main_thread_deform = false) {
  auto scene = std::make_unique<FaceScene>(static_cast<unsigned>(state.range(0)), own_poses, main_thread_deform);
  if (!scene->mesh) {
    state.SkipWithError("ICT head did not load");
    return;
  }
  scene->fill();
  scene->world.resource<FluidTimings>() = FluidTimings{};
  for (auto _ : state) {
    state.PauseTiming();
    scene->deform();
    state.ResumeTiming();
    scene->fluid_tick();
  }
  // Per stage, ms per tick (the stages' own clocks; apply_commands is in ms_per_tick only).
  const FluidTimings& tm = scene->world.resource<FluidTimings>();
  const double ticks = tm.ticks > 0 ? static_cast<double>(tm.ticks) : 1.0;
  state.counters["emit_ms"] = tm.total_emit_ms / ticks;
  state.counters["sph_ms"] = tm.total_sph_ms / ticks;
  state.counters["surface_ms"] = tm.total_surface_ms / ticks;
  // The SPH stage's threads, waiting (threads × the stage's time minus its faces' solves).
  state.counters["sph_wait_ms"] =
      (static_cast<double>(state.range(0)) * tm.total_sph_ms - tm.total_sph_faces_ms) / ticks;
  const auto n = static_cast<double>(scene->world.storage<Particle>().size());
  state.counters["particles"] = n;
  state.counters["particles_per_face"] = n / 8.0;
  std::size_t falling = 0, attached = 0;
  for (const Particle& p : scene->world.storage<Particle>().values()) {
    falling += p.state == ParticleState::free_fall ? 1 : 0;
    attached += p.state == ParticleState::attached ? 1 : 0;
  }
  state.counters["falling"] = static_cast<double>(falling);    // each tested against its face by the collider
  state.counters["attached"] = static_cast<double>(attached);  // held on the skin (the rest slide)
  // The neighbourhoods the SPH stage works on: one solve of the first face's particles as they are.
  {
    fluid::bench::ParticleArrays a = scene->face_particles(scene->faces.front());
    fluid::SphSolver solver(sph_params(FluidSettings{}));
    solver.compute(a.particles(), a.forces());
    const double m = a.size() > 0 ? static_cast<double>(a.size()) : 1.0;
    state.counters["neighbours"] = static_cast<double>(solver.last_pair_count()) / m;
    state.counters["candidates"] = static_cast<double>(solver.last_candidate_count()) / m;
  }
  state.counters["ms_per_tick"] =
      benchmark::Counter(1e-3, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  // The SPH working sets (one per thread, each sized for the largest face it solved): the normals
  // and states of the face's particles through the substeps (the substeps move the Particle
  // components in place), the collider's posed boxes and the solver's own sorted copies,
  // neighbour lists and grid.
  const auto& scratch = scene->world.resource<FluidScratch>();
  double scratch_bytes = 0.0;
  for (const surface::Workspace& s : scratch.per_thread) scratch_bytes += static_cast<double>(s.bytes());
  // The grouping's index of particles (none while the storage is grouped by face, as the SPH stage
  // keeps it; one entry per particle when a game's owning group decides the storage's order).
  scratch_bytes += static_cast<double>(scratch.grouping.members.capacity() * sizeof(std::uint32_t));
  // The sort's lists of particles out of their face's range (the few that emission and removal
  // moved), and the threads' counts by face.
  for (const std::vector<std::uint32_t>& list : scratch.grouping.misplaced)
    scratch_bytes += static_cast<double>(list.capacity() * sizeof(std::uint32_t));
  for (const auto& share : scratch.grouping.counting.shares)
    scratch_bytes += static_cast<double>(share.capacity() * sizeof(std::pair<Entity, std::uint32_t>));
  // The collider is mesh data like the topology (one per FaceMesh, shared by the 8 faces): shown
  // on its own, not per particle.
  double collider_bytes = 0.0;
  for (const auto& entry : scratch.colliders) collider_bytes += static_cast<double>(entry.second->memory_bytes());
  state.counters["collider_kib_per_mesh"] = collider_bytes / 1024.0;
  const double per_particle = sizeof(Particle) + sizeof(Entity) + sizeof(std::uint32_t) /* sparse slot */ +
                              sizeof(std::uint32_t) + 1.0 /* registry: generation, alive bit */;
  state.counters["bytes_per_particle"] = per_particle + (n > 0 ? scratch_bytes / n : 0.0);
  state.counters["state_bytes_per_particle"] = per_particle;  // of which the component and the ECS's entries
  double solver_bytes = 0.0;
  for (const surface::Workspace& s : scratch.per_thread) solver_bytes += static_cast<double>(s.solver.scratch_bytes());
  state.counters["solver_bytes_per_particle"] = n > 0 ? solver_bytes / n : 0.0;  // and the SPH core's own scratch
}
// A fixed number of ticks (6 s of game time after the 6 s fill), so that every run times the same
// stretch of the scene: the faces keep filling and dripping, and with a minimum time instead a
// faster build would time a longer, different stretch.
void BM_S2_FaceScene(benchmark::State& state) { face_scene(state, false); }
BENCHMARK(BM_S2_FaceScene)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(360);
// The same scene with each face in an expression of its own (a phase of the cycle 0.4 s apart): what
// a crowd of NPCs in different moods costs over S2, where the eight faces share one pose (each
// face's collider boxes posed for it, every tick).
void BM_S2_FaceSceneOwnPoses(benchmark::State& state) { face_scene(state, true); }
BENCHMARK(BM_S2_FaceSceneOwnPoses)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(360);
// The same scene with the faces deformed on the calling thread (a game whose expression code does
// not run on the world's workers): what a face costs when its positions were written by another
// core than the one simulating it.
void BM_S2_FaceSceneMainThreadDeform(benchmark::State& state) { face_scene(state, false, true); }
BENCHMARK(BM_S2_FaceSceneMainThreadDeform)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(360);

}  // namespace

BENCHMARK_MAIN();
