#pragma once
// The benchmark support's hot loops (neighbour lists, the box step), compiled three times from one
// source (bench_kernels.inl) by xf_fluid_simd_copies, like the library's, and picked by the same
// simd_level_for() and detail::pick(). Every copy gives the same bits (Sph.SimdLevelsAreBitIdentical
// and Sph.SimdLevelsAreBitIdenticalForSmallDrops check it).
#include <cstddef>
#include <cstdint>

#include "simd_kernels.hpp"
#include "xf/fluid/neighbour_grid.hpp"
#include "xf/fluid/sph.hpp"

namespace xf::fluid::bench::detail {

using fluid::detail::ForceRecord;

// Most particles one scan_cell call takes (the AVX-512 copy: four registers of two).
inline constexpr std::size_t cell_batch = 8;

struct ScanResult {
  std::uint32_t count = 0;  // neighbours written (the particle itself included)
  float poly6_sum = 0.0f;   // Σ (h² − r²)³ over them (the particle's own h⁶ included)
};

struct ForceInputs {
  const ForceRecord* records;
  const float* rho;  // ρ and p in sorted order
  const float* pressure;
  float h, coh_tail;
  bool cohesion;
};
struct ForceSums {
  float p[3], v[3], c[3];
};

// The box and step of BenchKernels::move_in_box: v += dt a, x += dt v; a particle past a wall is
// put on it and, moving outward, bounces back with `restitution` of its speed; a non-finite
// velocity becomes 0 (the position is always clamped into the box, NaN included).
struct BoxStep {
  float dt;
  const float* lo;  // three each
  const float* hi;
  float restitution;
};

struct BenchKernels {
  const char* name;
  // Every candidate of ranges[0, range_count) within h of (xi, yi, zi) — the particle itself
  // included — is appended to `list` in candidate order. list needs room for every candidate plus
  // 8; the coordinate arrays must be readable 8 floats past any range's end.
  ScanResult (*scan)(const float* xs, const float* ys, const float* zs, const IndexRange* ranges,
                     std::size_t range_count, float xi, float yi, float zi, float h2, std::uint32_t* list);
  // Pressure, viscosity and cohesion sums of particle i over list[0, n), n a multiple of 8 (padded
  // with i itself, which contributes exactly zero).
  ForceSums (*force_sums)(const ForceInputs& in, std::uint32_t i, const std::uint32_t* list, std::size_t n);
  // Several particles at once, each with exactly the bits of its own call above (null in the
  // 8-lane copies). scan_cell: m particles (1 to cell_batch) of one cell, which share the candidate
  // ranges: particle q at xyz[q], its hits to lists[q]. force_sums_pair: particles a and b with
  // their own lists. The AVX-512 copy puts two particles side by side in a 16-lane register, so
  // every lane does what it does in the 8-lane code.
  void (*scan_cell)(const float* xs, const float* ys, const float* zs, const IndexRange* ranges,
                    std::size_t range_count, const float* const* xyz, std::size_t m, float h2,
                    std::uint32_t* const* lists, ScanResult* out);
  void (*force_sums_pair)(const ForceInputs& in, std::uint32_t a, const std::uint32_t* list_a, std::size_t n_a,
                          std::uint32_t b, const std::uint32_t* list_b, std::size_t n_b, ForceSums out[2]);
  // Four particles whose lists are one group with at most four entries that are not the particle
  // itself, all in the first four: particle q's four in lanes 4q to 4q + 3 of a 16-lane register,
  // its other four (itself) skipped. Each gets the bits of its own force_sums call: the skipped
  // lanes' terms are exactly +0, and their place in the lane sum adds +0 to a sum that is never −0
  // (for finite inputs, as the solver keeps them). Null in the 8-lane copies.
  void (*force_sums_quad)(const ForceInputs& in, const std::uint32_t* particles, const std::uint32_t* const* lists,
                          ForceSums out[4]);
  // One symplectic-Euler step in the box for particles [begin, end): position and velocity from
  // records[k] (or, with no records, from pos/vel themselves), acceleration acc[axis][k − begin],
  // into pos[axis][k] and vel[axis][k]. Exact IEEE operations in a fixed order: every copy gives
  // the same bits.
  void (*move_in_box)(const BoxStep& box, const ForceRecord* records, const float* const* acc, std::size_t begin,
                      std::size_t end, float* const* pos, float* const* vel);
};

const BenchKernels& baseline_bench_kernels();
// Null where the copy was not compiled in.
const BenchKernels* avx2_bench_kernels();
const BenchKernels* avx512_bench_kernels();
// The copy for a level (one simd_level_for() returned).
inline const BenchKernels& bench_kernels(SimdLevel level) {
  return fluid::detail::pick(level, baseline_bench_kernels(), avx2_bench_kernels(), avx512_bench_kernels());
}

}  // namespace xf::fluid::bench::detail
