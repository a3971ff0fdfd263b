#pragma once
// The SPH step of Müller, Charypar & Gross 2003 (density by poly6, p = k(ρ − ρ0) with negative
// pressure clamped, symmetric pressure and viscosity forces), plus Akinci 2013 cohesion, on float
// structure-of-arrays: neighbours (NeighbourGrid), density and pressure, forces; the caller
// integrates. Pairwise forces are symmetric, and every sum runs in a fixed order, so any thread
// count gives the same bits. stable_substep() gives the CFL, viscosity and force-criterion limit.
// The equations and their derivation: docs/design.md, Fluid.
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "xf/fluid/kernels.hpp"
#include "xf/fluid/neighbour_grid.hpp"
#include "xf/jobs/worker_pool.hpp"

namespace xf::fluid {

// The SPH core runs its passes on the engine's worker threads.
using jobs::for_blocks;
using jobs::for_items;
using jobs::runs_serially;  // (jobs::WorkerPool is xf::fluid::WorkerPool too: neighbour_grid.hpp)

struct SphParams {
  float support_radius = 0.02f;  // h, metres
  float rest_density = 1000.0f;  // ρ0, kg/m³ (water)
  float stiffness = 100.0f;      // k in p = k(ρ − ρ0), m²/s² (= c², c the speed of sound)
  float viscosity = 0.1f;        // μ of Müller's force density, Pa·s-like
  float cohesion = 0.0f;         // γ of Akinci 2013 (0 = off), 1/s²-like
  float particle_mass = 0.001f;  // kg
  std::array<float, 3> gravity{0.0f, -9.81f, 0.0f};
  float max_acceleration = 0.0f;  // cap on |a_SPH| (m/s²) before gravity; 0 = no cap
  bool clamp_negative_pressure = true;
};

// Rest spacing s for which a cube lattice has density ρ0: m = ρ0 s³ (the continuum value).
[[nodiscard]] float mass_for_spacing(float rest_density, float spacing);
// The mass for which the poly6 density summed over an infinite cube lattice of spacing s equals ρ0
// exactly (at h = 2s the discrete sum differs from the continuum integral by a few per cent; this
// makes a particle block start at rest instead of popping).
[[nodiscard]] float mass_for_lattice(float rest_density, float spacing, float support_radius);
// Largest substep meeting the stability conditions above for speeds up to max_speed.
[[nodiscard]] float stable_substep(const SphParams& params, float max_speed);

// Input (caller's order, unchanged): n particles. Packed float arrays by default; with `stride`
// and `index` the same layouts PointArrays reads (e.g. one face's Particle components, where they
// are: no copy of them into arrays first).
struct SphParticles {
  const float* x = nullptr;
  const float* y = nullptr;
  const float* z = nullptr;
  const float* vx = nullptr;
  const float* vy = nullptr;
  const float* vz = nullptr;
  std::size_t n = 0;
  std::size_t stride = 0;                // bytes between consecutive elements; 0: sizeof(float)
  const std::uint32_t* index = nullptr;  // particle i is element index[i] (null: element i)

  [[nodiscard]] PointArrays positions() const { return {x, y, z, stride, index}; }
};
// Where compute() writes its results in the caller's order. Every pointer may be null: without
// ax/ay/az nothing is written (not density or pressure either), and the caller reads the results
// through SphSolver::result() instead, which saves the arrays and the pass that fills them.
struct SphForces {
  float* ax = nullptr;  // total acceleration: SPH (capped) + gravity
  float* ay = nullptr;
  float* az = nullptr;
  float* density = nullptr;
  float* pressure = nullptr;
};
// One particle's results of the last compute().
struct SphResult {
  float ax = 0.0f, ay = 0.0f, az = 0.0f;  // total acceleration: SPH (capped) + gravity
  float density = 0.0f;
};

namespace detail {
struct SimdKernels;
struct ScanResult;
struct ForceSums;
// What the force sums read of a neighbour, one 32-byte record per particle in sorted order: a group
// of eight neighbours is eight aligned loads and an 8×8 transpose instead of 64 scalar gathers from
// eight arrays.
struct alignas(32) ForceRecord {
  float x, y, z, p_over_rho;
  float vx, vy, vz, inv_rho;
};
}  // namespace detail

// How compute() finds and sums the neighbours (the same physics, other bits: a simulation keeps
// one). neighbour_lists: each particle sums over its own list, in SIMD lanes (dense fluid, ~28
// neighbours). pairs: each pair found once and its terms added to both particles in the order
// found (sparse drops on a face, 2–3 neighbours each; the fluid stages use it).
enum class SphMethod { neighbour_lists, pairs };

// Which compiled copy of the hot loops runs (all give the same bits; `best`, the default, is the
// widest the CPU has; a level it lacks gives the widest one below).
enum class SimdLevel { baseline, avx2, avx512, best };

struct Box;
struct ParticleArrays;

class SphSolver {
 public:
  // Most particles one compute() takes (std::length_error beyond).
  static constexpr std::size_t max_particles = std::size_t{1} << 30;
  // SphMethod::pairs: most pairs one particle may find ahead of it (std::length_error beyond;
  // ~15 in a bulk at rest spacing h/2, ~130 at h/4, 1–2 on a face), which bounds the pairs' memory
  // to about 3.5 KB per particle whatever the input.
  static constexpr std::uint32_t max_pairs_per_particle = 256;
  // SphMethod::neighbour_lists: most neighbours one particle may list (~33 in a bulk at rest
  // spacing h/2, ~270 at h/4; std::length_error beyond): the lists' memory is at most ~4 KB per
  // particle whatever the input, instead of n² entries for particles piled onto one point.
  static constexpr std::uint32_t max_neighbours_per_particle = 1024;
  // Either method: most candidates (particles in the cells searched) one particle may have
  // (std::length_error beyond). The buffers get room for a particle's candidates before its
  // distance test, so this bounds what a pile can make them ask for.
  static constexpr std::uint32_t max_candidates_per_particle = 8192;

  explicit SphSolver(const SphParams& params = {});
  void set_simd(SimdLevel level);
  void set_method(SphMethod method) { method_ = method; }
  [[nodiscard]] SphMethod method() const { return method_; }
  [[nodiscard]] const char* simd_name() const;
  void set_params(const SphParams& params);
  [[nodiscard]] const SphParams& params() const { return params_; }
  [[nodiscard]] const Kernels& kernels() const { return kernels_; }

  // Stages 1–4: neighbours, density, pressure, forces -> accelerations in the caller's order.
  void compute(const SphParticles& in, const SphForces& out, WorkerPool* pool = nullptr);

  // The results of input particle i (the caller's order) of the last compute(), read where the
  // solver keeps them (in its sorted order); the same values compute() writes into SphForces.
  [[nodiscard]] SphResult result(std::size_t i) const {
    const std::uint32_t k = grid_.rank()[i];
    return {x_[k], y_[k], z_[k], rho_[k]};  // the accelerations are kept in x_, y_, z_ (see below)
  }

  // Component `axis` (0 x, 1 y, 2 z) of result(i)'s acceleration alone.
  [[nodiscard]] float acceleration(int axis, std::size_t i) const {
    const std::uint32_t k = grid_.rank()[i];
    return (axis == 0 ? x_ : axis == 1 ? y_ : z_)[k];
  }

  // The last compute()'s results in sorted order: slot k is input particle grid().order()[k]
  // (the accelerations are kept in x_, y_, z_: see below).
  struct SortedResults {
    const float *ax, *ay, *az, *density, *pressure;
  };
  [[nodiscard]] SortedResults sorted_results() const {
    return {x_.data(), y_.data(), z_.data(), rho_.data(), p_.data()};
  }

  // (They run the solver's compiled copy of the hot loops, and the sorted one reads the solver's
  // sorted copy of the positions and velocities.)
  friend void integrate_in_box(float dt, const Box& box, const SphSolver& solver, std::size_t n, float* x, float* y,
                               float* z, float* vx, float* vy, float* vz, WorkerPool* pool);
  friend void integrate_in_box_sorted(float dt, const Box& box, const SphSolver& solver, ParticleArrays& p,
                                      ParticleArrays& spare, WorkerPool* pool);

  // Neighbour pairs (i, j), i != j, counted once per ordered pair, of the last compute().
  [[nodiscard]] std::uint64_t last_pair_count() const { return pairs_; }
  // Candidates the distance test examined in the last compute() (27 cells of side h around each
  // particle; with SphMethod::pairs the half ahead of it and the later slots of its own bucket).
  [[nodiscard]] std::uint64_t last_candidate_count() const { return candidates_; }
  [[nodiscard]] const NeighbourGrid& grid() const { return grid_; }
  // NeighbourGrid::allow_dense_layout (the same neighbours, in the same order, either way; the
  // densities may differ in the last bits, and SphMethod::pairs sums in the layout's order).
  void allow_dense_grid(bool allowed) { grid_.allow_dense_layout(allowed); }
  // Bytes of working memory the solver holds (its sorted copies, neighbour lists and grid).
  [[nodiscard]] std::size_t scratch_bytes() const;

  // Particles per block of the parallel passes (sorted order; each thread takes a contiguous share
  // of the blocks, the same one in every pass of a compute()).
  static constexpr std::size_t block_size = 256;

 private:
  static constexpr std::uint32_t no_particle = 0xffffffffu;
  // A particle (sorted slot) of the last compute() broke one of the limits above; `what` says
  // which. Thrown on the caller's thread, after the blocks ran: the first such particle in sorted
  // order is reported, whatever the thread count.
  enum class Overfull { candidates, neighbours, pairs };
  [[noreturn]] void report_overfull(std::uint32_t sorted, Overfull what) const;
  // A block's neighbour lists. On threads each block writes a buffer of its own; when the blocks
  // run one after the other (a face solved on one thread) they all append to the first block's,
  // so the buffer's slack for growth and for the last particle's room is held once, not per block.
  struct NeighbourBlock {
    std::vector<std::uint32_t> data;  // capacity; this block's lists end at `used`
    std::size_t used = 0;
    std::uint64_t pairs = 0, candidates = 0;  // of this block's particles
    std::uint32_t overfull = no_particle;     // the sorted particle that broke a limit (it stopped the block)
    Overfull why = Overfull::candidates;      // which one
  };
  [[nodiscard]] std::vector<std::uint32_t>& lists_of(std::size_t block) {
    return blocks_[shared_lists_ ? 0 : block].data;
  }
  bool shared_lists_ = false;  // this compute()'s blocks run in order on one thread
  void neighbours_and_density(std::size_t begin, std::size_t end);
  // After the scan of sorted particle k (its list at `list`, found.count entries): padding, list
  // bookkeeping, density and pressure. Returns the list's padded length.
  std::uint32_t finish_density(std::size_t k, const detail::ScanResult& found, std::uint32_t* list,
                               std::size_t list_offset);
  // After the force sums of sorted particle k (`alone`: it has no neighbour, s is zero): its
  // acceleration, into slot `slot` of the block's arrays (forces() stores them).
  using BlockAccelerations = std::array<std::array<float, block_size>, 3>;
  void finish_forces(std::size_t slot, std::size_t k, bool alone, const detail::ForceSums& s,
                     BlockAccelerations& out) const;
  // The kernel constants of the accelerations, worked out once per compute() (in the order the
  // per-particle products use them, so the bits are those of multiplying it all out each time).
  struct ForceScales {
    float pressure = 0.0f;   // (m/2) spiky_grad, times 1/ρ_i per particle
    float viscosity = 0.0f;  // μ m visc_lap, times 1/ρ_i per particle
    float cohesion = 0.0f;   // −γ m 2ρ0 C
  };
  ForceScales scales_;
  // The equation of state's constants for finish_density, read once per compute() (m·poly6 in the
  // order the product m·poly6·Σ is evaluated, so the bits are the same): read through params_,
  // every store to the arrays made the compiler load them again.
  struct DensityTerms {
    float mass_poly6 = 0.0f, stiffness = 0.0f, rest_density = 0.0f;
    bool clamp = true;
  };
  DensityTerms density_;
  void forces(std::size_t begin, std::size_t end);
  // The equation of state of sorted particle k from its Σ (h² − r²)³ (its own h⁶ included), into
  // rho_, p_ and its record.
  void equation_of_state(std::size_t k, float poly6_sum);
  // The acceleration from its SPH part a, in place: capped, then gravity added.
  void finish_acceleration(float a[3]) const;

  // SphMethod::pairs. A block of sorted particles' pairs (i found j ahead of it): each pair's
  // density term (h² − r²)³ in fx, and, where the blocks run on threads, then its force on i (j
  // gets the negative) in fx, fy, fz (on one thread the forces are added up as they come).
  struct PairBlock {
    std::vector<std::uint32_t> i, j;
    std::vector<float> fx, fy, fz;
    std::size_t used = 0;
    std::uint64_t candidates = 0;
    std::uint32_t overfull = no_particle;  // the sorted particle that broke a limit (it stopped the block)
    Overfull why = Overfull::candidates;
  };
  void compute_pairs(WorkerPool* pool);
  void find_pairs(std::size_t begin, std::size_t end, PairBlock& out);
  SphMethod method_ = SphMethod::neighbour_lists;
  std::vector<PairBlock> pair_blocks_;

  const detail::SimdKernels* simd_ = nullptr;
  SphParams params_;
  Kernels kernels_;
  NeighbourGrid grid_;
  // Sorted-order scratch (structure of arrays).
  // x_, y_, z_ feed the candidate scan; once every list is built the force pass needs only
  // records_, so it writes the sorted accelerations into these same arrays (named ax/ay/az there),
  // which are then gathered back into the caller's order: one working set fewer per particle.
  std::vector<float> x_, y_, z_, rho_, p_;
  std::vector<detail::ForceRecord> records_;  // what the force sums read of each neighbour
  // Where each particle's list starts in its block's lists; its padded length is where the next
  // one starts (no count is stored: a particle with no neighbour has an empty list).
  std::vector<std::uint32_t> nb_offset_;
  std::vector<NeighbourBlock> blocks_;
  std::uint64_t pairs_ = 0, candidates_ = 0;
};

// Owning structure-of-arrays for free fluid (the benchmarks, tests and `dropping` sweat use it).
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
// arrays (SphSolver::result): the same bits, one pass over the particles (and one hand-off to the
// threads) fewer per step.
void integrate_in_box(float dt, const Box& box, const SphSolver& solver, std::size_t n, float* x, float* y, float* z,
                      float* vx, float* vy, float* vz, WorkerPool* pool = nullptr);
// The same for the particles of `p` (all of them, as the solver's last compute() took them), and
// the particles put into the solver's sorted order as they move: particle grid().order()[k] becomes
// particle k, with its results of that compute() in ax, ay, az, density and pressure. `spare`
// holds the other set of arrays from step to step (no allocation once warm). Each thread moves the
// particles whose forces it worked out, from the solver's sorted copy of their positions and
// velocities (the same floats), into its own contiguous share, and the next compute() sorts them
// there: no thread reads what the other core wrote (on a 2-vCPU VM a cache line from the other
// core costs about as much as one from memory), where a fluid kept in its own order sends the
// particles that drifted across the threads' shares through the other core. Each particle's
// motion is the same bits as integrate_in_box's; the next compute() meets the particles of a cell
// in this order instead of the old one, so its sums run in another order (the same physics, other
// bits). Afterwards p's own result arrays describe the new order, while solver.result(i) and
// acceleration(i) still index the order the solver was given. A solver whose last compute() took
// another number of particles is a std::invalid_argument (nothing moved).
void integrate_in_box_sorted(float dt, const Box& box, const SphSolver& solver, ParticleArrays& p,
                             ParticleArrays& spare, WorkerPool* pool = nullptr);

}  // namespace xf::fluid
