#pragma once
// A free fluid in a box for the dam-break benchmark (S1) and the SPH tests: owning particle arrays,
// a block of them on a lattice, and symplectic Euler in an axis-aligned box.
#include <array>
#include <cstddef>
#include <vector>

#include "xf/fluid/sph.hpp"

namespace xf::fluid::bench {

// Owning structure-of-arrays for free fluid.
struct ParticleArrays {
  std::vector<float> x, y, z, vx, vy, vz, ax, ay, az, density, pressure;
  [[nodiscard]] std::size_t size() const { return x.size(); }
  void resize(std::size_t n);
  void push(float px, float py, float pz);  // at rest
  [[nodiscard]] SphParticles particles() const {
    return {x.data(), y.data(), z.data(), vx.data(), vy.data(), vz.data(), x.size()};
  }
  [[nodiscard]] SphForces forces() { return {ax.data(), ay.data(), az.data(), density.data(), pressure.data()}; }
};
// Fills the box [lo, hi) with a cube lattice of the given spacing (the dam-break block).
void add_block(ParticleArrays& p, std::array<float, 3> lo, std::array<float, 3> hi, float spacing);

// Symplectic Euler in an axis-aligned box [lo, hi] with damped reflection at the walls (the dam
// break's container). Non-finite values never appear: the box clamps every coordinate.
struct Box {
  std::array<float, 3> lo{0.0f, 0.0f, 0.0f}, hi{1.0f, 1.0f, 1.0f};
  float restitution = 0.3f;
};
void integrate_in_box(float dt, const Box& box, std::size_t n, const float* ax, const float* ay, const float* az,
                      float* x, float* y, float* z, float* vx, float* vy, float* vz, WorkerPool* pool = nullptr);
// The same with the accelerations read where `solver` keeps them after a compute() without output
// arrays (SphSolver::result): the same bits, one pass over the particles fewer per step. Runs the
// solver's compiled copy.
void integrate_in_box(float dt, const Box& box, const SphSolver& solver, std::size_t n, float* x, float* y, float* z,
                      float* vx, float* vy, float* vz, WorkerPool* pool = nullptr);
// The same for the particles of `p` (all of them, as the solver's last compute() took them), put
// into the solver's sorted order as they move: particle grid().order()[k] becomes particle k, with
// its results of that compute() in ax, ay, az, density and pressure. `spare` holds the other set of
// arrays from step to step. Each thread moves the particles whose forces it worked out, from the
// solver's sorted copy of them, into its own contiguous share, so no thread reads what the other
// core wrote. Each particle's motion is the same bits as integrate_in_box's; the next compute()
// meets a cell's particles in the new order, so its sums run in another order (the same physics,
// other bits). A solver whose last compute() took another number of particles is a
// std::invalid_argument (nothing moved).
void integrate_in_box_sorted(float dt, const Box& box, const SphSolver& solver, ParticleArrays& p,
                             ParticleArrays& spare, WorkerPool* pool = nullptr);

}  // namespace xf::fluid::bench
