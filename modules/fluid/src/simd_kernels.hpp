#pragma once
// The SPH step's two hot loops, compiled three times from one source (simd_kernels.inl): for the
// x86-64 baseline (SSE2), with AVX2 and with AVX-512, the fastest one the CPU has picked at run
// time. All are written on 8-lane GCC vector types with the same per-lane operations in the
// same order, no FMA (-ffp-contract=off) and correctly rounded sqrt and division, and their lanes
// are summed in one fixed order (the four-particle force sums leave out lanes that add exactly
// +0), so all give the same bits (Sph.SimdLevelsAreBitIdentical and
// Sph.SimdLevelsAreBitIdenticalForSmallDrops check it): a saved game replays identically on a
// machine with or without AVX2 or AVX-512.
#include <array>
#include <cstddef>
#include <cstdint>

#include "xf/fluid/neighbour_grid.hpp"
#include "xf/fluid/sph.hpp"

namespace xf::fluid::detail {

inline constexpr std::size_t lanes = 8;
// Most particles one scan_cell call takes (the AVX-512 copy: four registers of two).
inline constexpr std::size_t cell_batch = 8;

// compact.offsets[m] lists the set bits of the 8-bit mask m in ascending order (then zeros), so a
// group's hits are written with one vector store: base + compact.offsets[m]; compact.popcount[m]
// counts them. Plain arrays, not std::array: the AVX2 copy must call no inline function that the
// baseline copy also calls (at -O0 such a function is emitted in both and the linker keeps one,
// possibly the AVX2 one, for both callers).
struct CompactTable {
  std::int32_t offsets[256][lanes];
  std::uint8_t popcount[256];
};
inline constexpr CompactTable compact = [] {
  CompactTable t{};
  for (std::size_t m = 0; m < 256; ++m) {
    std::size_t k = 0;
    for (std::int32_t l = 0; l < 8; ++l)
      if ((m >> l) & 1u) t.offsets[m][k++] = l;
    t.popcount[m] = static_cast<std::uint8_t>(k);
  }
  return t;
}();

struct ScanResult {
  std::uint32_t count = 0;  // neighbours written (the particle itself included)
  float poly6_sum = 0.0f;   // Σ (h² − r²)³ over them (the particle's own h⁶ included)
};

// What SimdKernels::scan_ahead_run found: the pairs written, and the first particle that found
// more than it was allowed (no_particle: none).
struct AheadRun {
  static constexpr std::uint32_t no_particle = 0xffffffffu;
  std::uint32_t count = 0;
  std::uint32_t overfull = no_particle;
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
// What pair_forces reads: the records and densities in sorted order, and the kernel constants
// (SphSolver's ForceScales, the pressure one without its per-particle 1/ρ_i).
struct PairForceInputs {
  const ForceRecord* records;
  const float* rho;
  float h, coh_tail;
  bool cohesion;
  float pressure, viscosity, cohesion_scale;
};

// The box and step of SimdKernels::move_in_box: v += dt a, x += dt v; a particle past a wall is
// put on it and, moving outward, bounces back with `restitution` of its speed; a non-finite
// velocity becomes 0 (the position is always clamped into the box, NaN included).
struct BoxStep {
  float dt;
  const float* lo;  // three each
  const float* hi;
  float restitution;
};

struct SimdKernels {
  const char* name;
  // Every candidate of ranges[0, range_count) within h of (xi, yi, zi) — the particle itself
  // included — is appended to `list` in candidate order. list needs room for every candidate plus
  // 8; the coordinate arrays must be readable 8 floats past any range's end.
  ScanResult (*scan)(const float* xs, const float* ys, const float* zs, const IndexRange* ranges,
                     std::size_t range_count, float xi, float yi, float zi, float h2, std::uint32_t* list);
  // Pressure, viscosity and cohesion sums of particle i over list[0, n), n a multiple of 8 (padded
  // with i itself, which contributes exactly zero).
  ForceSums (*force_sums)(const ForceInputs& in, std::uint32_t i, const std::uint32_t* list, std::size_t n);
  // Several particles at once, each with exactly the bits of its own call above. scan_cell: m
  // particles (1 to cell_batch) of one cell, which share the candidate ranges: particle q at
  // xyz[q], its hits to lists[q] (each with the room scan needs). force_sums_pair: particles a and
  // b with their own lists. The AVX-512 copy puts two particles side by side in a 16-lane register
  // (one in the low eight lanes, one in the high eight), so every lane does what it does in the
  // 8-lane code. Null in the 8-lane copies (the solver then calls the single versions: more calls
  // would only add the batch's list shuffling).
  void (*scan_cell)(const float* xs, const float* ys, const float* zs, const IndexRange* ranges,
                    std::size_t range_count, const float* const* xyz, std::size_t m, float h2,
                    std::uint32_t* const* lists, ScanResult* out);
  void (*force_sums_pair)(const ForceInputs& in, std::uint32_t a, const std::uint32_t* list_a, std::size_t n_a,
                          std::uint32_t b, const std::uint32_t* list_b, std::size_t n_b, ForceSums out[2]);
  // Four particles whose lists are one group with at most four entries that are not the particle
  // itself, all in the first four (a drop of a few particles on a face): particle q's four in lanes
  // 4q to 4q + 3 of a 16-lane register, its other four (itself) skipped. Each gets the bits of its
  // own force_sums call: every lane does what it does there, and the skipped lanes' terms are
  // exactly +0, so their place in the lane sum, ((0+1)+(2+3)) + ((4+5)+(6+7)), adds +0 to a sum
  // that is never −0 (each lane is +0 plus its terms); for finite inputs, as the solver keeps
  // them (a non-finite particle would make its own lanes NaN in the 8-lane code). Null in the
  // 8-lane copies.
  void (*force_sums_quad)(const ForceInputs& in, const std::uint32_t* particles, const std::uint32_t* const* lists,
                          ForceSums out[4]);
  // NeighbourGrid's cell coordinates of n points (see CellCoordsFn): the same integers in every copy.
  CellCoordsFn cell_coords;
  // The box of n packed points (see BoundsFn), for the grid's choice of layout.
  BoundsFn bounds;
  // One symplectic-Euler step in the box (integrate_in_box and integrate_in_box_sorted) for
  // particles [begin, end): position and velocity from records[k] (or, with no records, from
  // pos/vel themselves), acceleration acc[axis][k − begin], into pos[axis][k] and vel[axis][k].
  // Exact IEEE operations in a fixed order, so every copy gives the same bits.
  void (*move_in_box)(const BoxStep& box, const ForceRecord* records, const float* const* acc, std::size_t begin,
                      std::size_t end, float* const* pos, float* const* vel);
  // SphMethod::pairs, the sorted particles k of [first, last), which share their bucket, one after
  // the other: each one's candidates are the later slots [k + 1, own_end) and then ranges[0,
  // range_count); every one within h of it is a pair, in candidate order: k to is, the candidate's
  // slot to js, its (h² − r²)³ to ws. Returns how many pairs, and stops after the first particle
  // that found more than `most` (AheadRun::overfull). is, js and ws need room for every candidate
  // of every particle plus 8 (is is written in whole groups of eight); the coordinate arrays must
  // be readable 8 floats past any range's end. One call per bucket rather than per particle: a
  // drop on a face has a handful of candidates, and a call's set-up cost as much as its scan.
  AheadRun (*scan_ahead_run)(const float* xs, const float* ys, const float* zs, std::uint32_t first, std::uint32_t last,
                             std::uint32_t own_end, const IndexRange* ranges, std::size_t range_count, float h2,
                             std::uint32_t most, std::uint32_t* is, std::uint32_t* js, float* ws);
  // SphMethod::pairs: the force on particle pi[q] of its pair with pj[q] (pj[q] gets the negative),
  // into fx, fy, fz[q], for q < m. Whole groups of eight: pi and pj must be readable, and fx, fy,
  // fz writable, up to m rounded up to a multiple of 8 (the extra lanes' values mean nothing).
  void (*pair_forces)(const PairForceInputs& in, const std::uint32_t* pi, const std::uint32_t* pj, std::size_t m,
                      float* fx, float* fy, float* fz);
};

const SimdKernels& baseline_kernels();
// The widest copy this CPU runs (what SimdLevel::best picks).
const SimdKernels& widest_kernels();
// Null where AVX2 was not compiled in (not x86-64, or a sanitizer build) or the CPU lacks it.
const SimdKernels* avx2_kernels();
// Null where AVX-512 (F, VL, DQ, BW) was not compiled in or the CPU lacks it.
const SimdKernels* avx512_kernels();

}  // namespace xf::fluid::detail
