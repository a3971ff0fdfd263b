// The benchmark support's kernels compiled with AVX-512 F/VL/DQ/BW and POPCNT (this file only).
// XF_SIMD_WIDE turns on the two-particle loops, which put two particles' eight lanes side by side
// in one 512-bit register, and the four-particle force sums for short lists.
#define XF_SIMD_NS avx512
#define XF_SIMD_NAME "avx512"
#define XF_SIMD_WIDE 1
#include "bench_kernels.inl"

namespace xf::fluid::bench::detail {
const BenchKernels* avx512_bench_kernels() { return &avx512::kernels; }
}  // namespace xf::fluid::bench::detail
