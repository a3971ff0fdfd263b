#pragma once
// The SPH step's hot loops, compiled three times from one source (simd_kernels.inl): for the
// x86-64 baseline (SSE2), with AVX2 and with AVX-512; simd_level_for() decides which one runs and
// pick() hands it out. Every copy does the same per-lane operations in the same order (simd_lanes.inl:
// no FMA, -ffp-contract=off, correctly rounded sqrt and division), so all give the same bits: a
// saved game replays identically on a machine with or without AVX2 or AVX-512
// (Sph.SimdLevelsAreBitIdentical checks it).
#include <array>
#include <cstddef>
#include <cstdint>

#include "xf/fluid/neighbour_grid.hpp"
#include "xf/fluid/sph.hpp"

namespace xf::fluid::detail {

inline constexpr std::size_t lanes = 8;

// compact.offsets[m] lists the set bits of the 8-bit mask m in ascending order (then zeros), so a
// group's hits are written with one vector store: base + compact.offsets[m]; compact.popcount[m]
// counts them. Plain arrays, not std::array: a copy must call no inline function that another
// copy also calls (at -O0 such a function is emitted in both and the linker keeps one of them).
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

// What SimdKernels::scan_ahead_run found: the pairs written, and the first particle that found
// more than it was allowed (no_particle: none).
struct AheadRun {
  static constexpr std::uint32_t no_particle = 0xffffffffu;
  std::uint32_t count = 0;
  std::uint32_t overfull = no_particle;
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

struct SimdKernels {
  const char* name;
  // NeighbourGrid's cell coordinates of n points (see CellCoordsFn): the same integers in every copy.
  CellCoordsFn cell_coords;
  // The box of n packed points (see BoundsFn), for the grid's choice of layout.
  BoundsFn bounds;
  // The sorted particles k of [first, last), which share their bucket, one after the other: each
  // one's candidates are the later slots [k + 1, own_end) and then ranges[0, range_count); every
  // one within h of it is a pair, in candidate order: k to is, the candidate's slot to js, its
  // (h² − r²)³ to ws. Returns how many pairs, and stops after the first particle that found more
  // than `most` (AheadRun::overfull). is, js and ws need room for every candidate of every
  // particle plus 8 (is is written in whole groups of eight); the coordinate arrays must be
  // readable 8 floats past any range's end. One call per bucket: a drop on a face has a handful of
  // candidates, and a call's set-up costs as much as its scan.
  AheadRun (*scan_ahead_run)(const float* xs, const float* ys, const float* zs, std::uint32_t first, std::uint32_t last,
                             std::uint32_t own_end, const IndexRange* ranges, std::size_t range_count, float h2,
                             std::uint32_t most, std::uint32_t* is, std::uint32_t* js, float* ws);
  // The force on particle pi[q] of its pair with pj[q] (pj[q] gets the negative), into fx, fy,
  // fz[q], for q < m. Whole groups of eight: pi and pj must be readable, and fx, fy, fz writable,
  // up to m rounded up to a multiple of 8 (the extra lanes' values mean nothing).
  void (*pair_forces)(const PairForceInputs& in, const std::uint32_t* pi, const std::uint32_t* pj, std::size_t m,
                      float* fx, float* fy, float* fz);
};

const SimdKernels& baseline_kernels();
// Null where the copy was not compiled in (not x86-64); whether the CPU runs it is
// simd_level_for()'s question.
const SimdKernels* avx2_kernels();
const SimdKernels* avx512_kernels();

// The copy of a table of compiled copies (this library's, or another target's built the same way)
// for a level simd_level_for() returned.
template <class Table>
const Table& pick(SimdLevel level, const Table& baseline, const Table* avx2, const Table* avx512) {
  if (level == SimdLevel::avx512 && avx512 != nullptr) return *avx512;
  if (level != SimdLevel::baseline && avx2 != nullptr) return *avx2;
  return baseline;
}

}  // namespace xf::fluid::detail
