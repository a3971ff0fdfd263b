#include "free_fluid.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "bench_kernels.hpp"

namespace xf::fluid::bench {

void ParticleArrays::resize(std::size_t n) {
  for (auto* v : {&x, &y, &z, &vx, &vy, &vz, &ax, &ay, &az, &density, &pressure}) v->resize(n, 0.0f);
}

void ParticleArrays::push(float px, float py, float pz) {
  resize(size() + 1);
  x.back() = px;
  y.back() = py;
  z.back() = pz;
}

void add_block(ParticleArrays& p, std::array<float, 3> lo, std::array<float, 3> hi, float spacing) {
  const auto count = [&](int a) { return static_cast<int>(std::floor((hi[a] - lo[a]) / spacing + 1e-4f)); };
  const int nx = count(0), ny = count(1), nz = count(2);
  p.x.reserve(p.size() + static_cast<std::size_t>(nx) * ny * nz);
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
        p.push(lo[0] + (static_cast<float>(i) + 0.5f) * spacing, lo[1] + (static_cast<float>(j) + 0.5f) * spacing,
               lo[2] + (static_cast<float>(k) + 0.5f) * spacing);
}

namespace {
detail::BoxStep step_of(float dt, const Box& box) { return {dt, box.lo.data(), box.hi.data(), box.restitution}; }
}  // namespace

void integrate_in_box(float dt, const Box& box, std::size_t n, const float* ax, const float* ay, const float* az,
                      float* x, float* y, float* z, float* vx, float* vy, float* vz, WorkerPool* pool) {
  const detail::BoxStep step = step_of(dt, box);
  const detail::BenchKernels& moves = detail::bench_kernels(simd_level_for(SimdLevel::best));
  float *pos[3] = {x, y, z}, *vel[3] = {vx, vy, vz};
  for_blocks(pool, n, 1024, [&](std::size_t b, std::size_t e) {
    const float* acc[3] = {ax + b, ay + b, az + b};
    moves.move_in_box(step, nullptr, acc, b, e, pos, vel);
  });
}

void integrate_in_box(float dt, const Box& box, const SphSolver& solver, std::size_t n, float* x, float* y, float* z,
                      float* vx, float* vy, float* vz, WorkerPool* pool) {
  const detail::BoxStep step = step_of(dt, box);
  const detail::BenchKernels& moves = detail::bench_kernels(solver.simd_level());
  float *pos[3] = {x, y, z}, *vel[3] = {vx, vy, vz};
  constexpr std::size_t block = 1024;
  for_blocks(pool, n, block, [&](std::size_t b, std::size_t e) {
    // The block's accelerations gathered into the caller's order first (through the solver's ranks).
    std::array<std::array<float, block>, 3> gathered;
    for (std::size_t axis = 0; axis < 3; ++axis)
      for (std::size_t i = b; i < e; ++i) gathered[axis][i - b] = solver.acceleration(static_cast<int>(axis), i);
    const float* acc[3] = {gathered[0].data(), gathered[1].data(), gathered[2].data()};
    moves.move_in_box(step, nullptr, acc, b, e, pos, vel);
  });
}

void integrate_in_box_sorted(float dt, const Box& box, const SphSolver& solver, ParticleArrays& p,
                             ParticleArrays& spare, WorkerPool* pool) {
  const std::size_t n = p.size();
  if (solver.grid().size() != n)
    throw std::invalid_argument("integrate_in_box_sorted: the solver's last compute() took " +
                                std::to_string(solver.grid().size()) + " particles, the arrays hold " +
                                std::to_string(n) + " (nothing was moved)");
  spare.resize(n);
  const detail::BoxStep step = step_of(dt, box);
  float *pos[3] = {spare.x.data(), spare.y.data(), spare.z.data()},
        *vel[3] = {spare.vx.data(), spare.vy.data(), spare.vz.data()};
  const SphSolver::SortedResults r = solver.sorted_results();
  const detail::BenchKernels& moves = detail::bench_kernels(solver.simd_level());
  const std::array<std::pair<const float*, float*>, 5> results{{{r.ax, spare.ax.data()},
                                                                {r.ay, spare.ay.data()},
                                                                {r.az, spare.az.data()},
                                                                {r.density, spare.density.data()},
                                                                {r.pressure, spare.pressure.data()}}};
  // In the solver's blocks (its threads' shares). Each particle's position and velocity are read
  // from the solver's sorted copy of them (the same floats as in p, copied exactly), next to its
  // acceleration: contiguous in both, and in the cache of the thread that copied them.
  for_blocks(pool, n, SphSolver::block_size, [&](std::size_t b, std::size_t e) {
    const float* acc[3] = {r.ax + b, r.ay + b, r.az + b};
    moves.move_in_box(step, solver.sorted_particles(), acc, b, e, pos, vel);
    // The results go along with the particles.
    for (const auto& [from, to] : results) std::copy(from + b, from + e, to + b);
  });
  std::swap(p, spare);
}

}  // namespace xf::fluid::bench
