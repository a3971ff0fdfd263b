// The benchmark support's kernels for any x86-64 (SSE2) or other CPU: see bench_kernels.hpp.
#define XF_SIMD_NS baseline
#define XF_SIMD_NAME "baseline"
#include "bench_kernels.inl"

namespace xf::fluid::bench::detail {
const BenchKernels& baseline_bench_kernels() { return baseline::kernels; }
#if !defined(XF_FLUID_HAVE_AVX2)
const BenchKernels* avx2_bench_kernels() { return nullptr; }
const BenchKernels* avx512_bench_kernels() { return nullptr; }
#endif
}  // namespace xf::fluid::bench::detail
