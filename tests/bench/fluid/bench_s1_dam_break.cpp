// S1: 3D dam break, 25,200 particles (30 × 30 × 28 at 1 cm, h = 2 cm) in a 1.0 × 0.6 × 0.28 m box.
// One iteration = one SPH step of every particle: neighbour grid (counting sort), density and
// pressure, viscosity and pressure forces, symplectic-Euler integration. The scene is warmed up for
// 0.15 s of simulated time first so the column is already collapsing (neighbour counts of a real
// flow, not of a perfect lattice), and keeps evolving while it is timed (600 steps, 0.18 s more).
//
// The SPH step is the benchmark support's NeighbourListSolver (each particle sums over its own list
// in SIMD lanes); BM_S1_DamBreakLibrarySolver runs the library's SphSolver (each pair found once,
// what the face stage uses) on the same flow.
//
// Counters: ns_per_particle_step (the metric), ns_per_pair (per ordered neighbour pair
// i != j), neighbours (mean per particle), candidates (mean distance tests per particle).
#include <benchmark/benchmark.h>

#include <memory>

#include "free_fluid.hpp"
#include "neighbour_list_solver.hpp"
#include "xf/fluid/sph.hpp"

namespace {

using namespace xf::fluid;
using namespace xf::fluid::bench;

template <class Solver>
struct DamBreak {
  ParticleArrays p;
  SphParams params;
  Box box{{0.0f, 0.0f, 0.0f}, {1.0f, 0.6f, 0.28f}, 0.3f};
  Solver solver;
  float dt = 0.0f;

  DamBreak() {
    const float spacing = 0.01f, height = 0.3f;
    params.support_radius = 2.0f * spacing;
    params.particle_mass = mass_for_lattice(1000.0f, spacing, params.support_radius);
    params.stiffness = 200.0f * 9.81f * height;  // c = 10 sqrt(2 g H)
    params.viscosity = 0.5f;
    solver.set_params(params);
    add_block(p, {0.0f, 0.0f, 0.0f}, {0.3f, height, 0.28f}, spacing);
    dt = stable_substep(params, 3.0f);
  }
  ParticleArrays spare;  // integrate_in_box_sorted's other set of arrays
  bool keep_sorted = true;
  void step(WorkerPool* pool) {
    solver.compute(p.particles(), SphForces{}, pool);  // the accelerations stay in the solver
    if (keep_sorted) {
      integrate_in_box_sorted(dt, box, solver, p, spare, pool);  // the fluid kept in the solver's order
      return;
    }
    integrate_in_box(dt, box, solver, p.size(), p.x.data(), p.y.data(), p.z.data(), p.vx.data(), p.vy.data(),
                     p.vz.data(), pool);
  }
};

template <class Solver = NeighbourListSolver>
void run_dam_break(benchmark::State& state, unsigned threads, SimdLevel level, bool dense_grid = true,
                   bool keep_sorted = true) {
  WorkerPool pool(threads);
  auto scene = std::make_unique<DamBreak<Solver>>();
  scene->keep_sorted = keep_sorted;
  scene->solver.set_simd(level);
  scene->solver.allow_dense_grid(dense_grid);
  state.SetLabel(scene->solver.simd_name());
  const int warmup = static_cast<int>(0.15f / scene->dt);
  for (int i = 0; i < warmup; ++i) scene->step(&pool);
  std::uint64_t pairs = 0, candidates = 0;
  for (auto _ : state) {
    scene->step(&pool);
    pairs += scene->solver.last_pair_count();
    candidates += scene->solver.last_candidate_count();
  }
  const double n = static_cast<double>(scene->p.size());
  const double iters = static_cast<double>(state.iterations());
  state.counters["particles"] = n;
  state.counters["neighbours"] = static_cast<double>(pairs) / (iters * n);
  state.counters["candidates"] = static_cast<double>(candidates) / (iters * n);
  state.counters["ns_per_particle_step"] =
      benchmark::Counter(n * 1e-9, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["ns_per_pair"] =
      benchmark::Counter(static_cast<double>(pairs) * 1e-9 / iters,
                         benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
void BM_S1_DamBreak(benchmark::State& state) {
  run_dam_break(state, static_cast<unsigned>(state.range(0)), SimdLevel::best);
}
// One thread with each compiled copy of the hot loops (0 baseline, 1 AVX2, 2 AVX-512; the label
// says which ran: a copy the CPU lacks falls back to a narrower one).
void BM_S1_DamBreakByCopy(benchmark::State& state) { run_dam_break(state, 1, static_cast<SimdLevel>(state.range(0))); }
// The grid's cells always hashed, as before the dense layout (the same neighbours: see neighbour_grid.hpp).
void BM_S1_DamBreakHashedGrid(benchmark::State& state) {
  run_dam_break(state, static_cast<unsigned>(state.range(0)), SimdLevel::best, false);
}
// The particles left in their own order, integrated through the solver's ranks (integrate_in_box).
void BM_S1_DamBreakCallerOrder(benchmark::State& state) {
  run_dam_break(state, static_cast<unsigned>(state.range(0)), SimdLevel::best, true, false);
}
// The library's solver (each pair found once) on the same flow.
void BM_S1_DamBreakLibrarySolver(benchmark::State& state) {
  run_dam_break<SphSolver>(state, static_cast<unsigned>(state.range(0)), SimdLevel::best);
}
// A fixed number of steps, so that every run (1 or 2 threads, every repetition) times the same
// stretch of the same flow: the neighbour counts, and so the cost, change as the column collapses.
BENCHMARK(BM_S1_DamBreak)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(600);
BENCHMARK(BM_S1_DamBreakHashedGrid)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(600);
BENCHMARK(BM_S1_DamBreakCallerOrder)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(600);
BENCHMARK(BM_S1_DamBreakLibrarySolver)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(600);
BENCHMARK(BM_S1_DamBreakByCopy)->DenseRange(0, 2)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(600);

}  // namespace

BENCHMARK_MAIN();
