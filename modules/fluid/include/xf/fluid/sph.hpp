#pragma once
// The SPH step of Müller, Charypar & Gross 2003 (density by poly6, p = k(ρ − ρ0) with negative
// pressure clamped, symmetric pressure and viscosity forces), plus Akinci 2013 cohesion, on float
// structure-of-arrays: neighbours (NeighbourGrid), density and pressure, forces; the caller
// integrates. Pairwise forces are symmetric, and every sum runs in a fixed order, so any thread
// count and any compiled copy of the hot loops give the same bits. stable_substep() gives the CFL,
// viscosity and force-criterion limit. The equations and their derivation: docs/design.md, Fluid.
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
// What the force sums read of a particle, one 32-byte record per particle in sorted order (a group
// of eight is eight aligned loads and an 8×8 transpose instead of 64 scalar gathers).
struct alignas(32) ForceRecord {
  float x, y, z, p_over_rho;
  float vx, vy, vz, inv_rho;
};
}  // namespace detail

// Which compiled copy of the hot loops runs (all give the same bits; `best`, the default, is the
// widest the CPU has; a level it lacks gives the widest one below).
enum class SimdLevel { baseline, avx2, avx512, best };
// The level that runs when `wanted` is asked for: the widest this CPU has and this build compiled,
// at or below it (never `best`). The one place that decides which compiled copy runs.
[[nodiscard]] SimdLevel simd_level_for(SimdLevel wanted);

// The SPH step. Each neighbour pair is found once, from the half of the cells ahead of a particle
// (NeighbourGrid::forward_ranges), and its density and force terms are added to both particles in
// the order found.
class SphSolver {
 public:
  // Most particles one compute() takes (std::length_error beyond).
  static constexpr std::size_t max_particles = std::size_t{1} << 30;
  // Most pairs one particle may find ahead of it (std::length_error beyond; ~15 in a bulk at rest
  // spacing h/2, 1–2 on a face): the pairs' memory stays bounded whatever the input.
  static constexpr std::uint32_t max_pairs_per_particle = 256;
  // Most candidates (particles in the cells searched) one particle may have (std::length_error
  // beyond): bounds what a pile of particles can make the buffers ask for.
  static constexpr std::uint32_t max_candidates_per_particle = 8192;

  explicit SphSolver(const SphParams& params = {});
  void set_simd(SimdLevel level);
  // The level of the copy that runs (simd_level_for of the one asked for).
  [[nodiscard]] SimdLevel simd_level() const { return level_; }
  [[nodiscard]] const char* simd_name() const;
  void set_params(const SphParams& params);
  [[nodiscard]] const SphParams& params() const { return params_; }
  [[nodiscard]] const Kernels& kernels() const { return kernels_; }

  // Neighbours, density, pressure, forces -> accelerations in the caller's order.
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

  // The last compute()'s results in sorted order: slot k is input particle grid().order()[k].
  struct SortedResults {
    const float *ax, *ay, *az, *density, *pressure;
  };
  [[nodiscard]] SortedResults sorted_results() const {
    return {x_.data(), y_.data(), z_.data(), rho_.data(), p_.data()};
  }
  // The positions and velocities the last compute() read, copied exactly into sorted order.
  [[nodiscard]] const detail::ForceRecord* sorted_particles() const { return records_.data(); }

  // Neighbour pairs (i, j), i != j, counted once per ordered pair, of the last compute().
  [[nodiscard]] std::uint64_t last_pair_count() const { return pairs_; }
  // Candidates the distance test examined in the last compute().
  [[nodiscard]] std::uint64_t last_candidate_count() const { return candidates_; }
  [[nodiscard]] const NeighbourGrid& grid() const { return grid_; }
  // NeighbourGrid::allow_dense_layout (the same neighbours in the same order either way; the pairs
  // are summed in the layout's order, so the last bits may differ).
  void allow_dense_grid(bool allowed) { grid_.allow_dense_layout(allowed); }
  // Bytes of working memory the solver holds (its sorted copies, pairs and grid).
  [[nodiscard]] std::size_t scratch_bytes() const;

  // Particles per block of the parallel passes (sorted order; each thread takes a contiguous share
  // of the blocks, the same one in every pass of a compute()).
  static constexpr std::size_t block_size = 256;

 protected:
  // The stages before and after the neighbour search, for a solver that searches another way on
  // the same sorted copies (the benchmarks' neighbour-list solver).
  static constexpr std::uint32_t no_particle = 0xffffffffu;
  // A limit a particle (sorted slot) of the last compute() broke. Thrown on the caller's thread,
  // after the blocks ran: the first such particle in sorted order, whatever the thread count.
  enum class Overfull { candidates, pairs };
  [[noreturn]] void report_overfull(std::uint32_t sorted, Overfull what) const;
  // Grid, sorted copies, constants; false (and an empty grid) for no particles.
  bool sort_particles(const SphParticles& in, WorkerPool* pool);
  // The sorted accelerations, densities and pressures into the caller's order, where `out` has arrays.
  void write_results(const SphForces& out, WorkerPool* pool);
  [[nodiscard]] CellCoordsFn cell_coords() const;
  // The equation of state of sorted particle k from its Σ (h² − r²)³ (its own h⁶ included), into
  // rho_, p_ and its record.
  void equation_of_state(std::size_t k, float poly6_sum) {
    const float rho = density_.mass_poly6 * poly6_sum;  // ρ_i = m Σ_j W_poly6(r_ij)
    float p = density_.stiffness * (rho - density_.rest_density);
    if (density_.clamp) p = p < 0.0f ? 0.0f : p;
    rho_[k] = rho;
    p_[k] = p;
    const float inv_rho = 1.0f / rho;
    records_[k].inv_rho = inv_rho;
    records_[k].p_over_rho = p * inv_rho;
  }
  // The acceleration from its SPH part a, in place: capped, then gravity added.
  void finish_acceleration(float a[3]) const {
    const float a_max = params_.max_acceleration;
    if (a_max > 0.0f) {
      const float a2 = a[0] * a[0] + a[1] * a[1] + a[2] * a[2];
      if (a2 > a_max * a_max) {
        const float scale = a_max / std::sqrt(a2);
        for (int c = 0; c < 3; ++c) a[c] *= scale;
      }
    }
    for (int c = 0; c < 3; ++c) a[c] = a[c] + params_.gravity[static_cast<std::size_t>(c)];
  }

  // The kernel constants of the accelerations, worked out once per compute() (in the order the
  // per-particle products use them, so the bits are those of multiplying it all out each time).
  struct ForceScales {
    float pressure = 0.0f;   // (m/2) spiky_grad, times 1/ρ_i per particle
    float viscosity = 0.0f;  // μ m visc_lap, times 1/ρ_i per particle
    float cohesion = 0.0f;   // −γ m 2ρ0 C
  };
  ForceScales scales_;
  // The equation of state's constants, read once per compute() (m·poly6 in the order the product
  // m·poly6·Σ is evaluated, so the bits are the same).
  struct DensityTerms {
    float mass_poly6 = 0.0f, stiffness = 0.0f, rest_density = 0.0f;
    bool clamp = true;
  };
  DensityTerms density_;
  SphParams params_;
  Kernels kernels_;
  NeighbourGrid grid_;
  // Sorted-order scratch (structure of arrays). x_, y_, z_ feed the candidate scan; once the search
  // is done the force pass needs only records_, so the sorted accelerations go into these same
  // arrays (read as ax, ay, az): one working set fewer per particle.
  std::vector<float> x_, y_, z_, rho_, p_;
  std::vector<detail::ForceRecord> records_;
  std::uint64_t pairs_ = 0, candidates_ = 0;

 private:
  // A block of sorted particles' pairs (i found j ahead of it): each pair's density term
  // (h² − r²)³ in fx, and, where the blocks run on threads, then its force on i (j gets the
  // negative) in fx, fy, fz (on one thread the forces are added up as they come).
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
  std::vector<PairBlock> pair_blocks_;
  const detail::SimdKernels* simd_ = nullptr;
  SimdLevel level_ = SimdLevel::baseline;
};

}  // namespace xf::fluid
