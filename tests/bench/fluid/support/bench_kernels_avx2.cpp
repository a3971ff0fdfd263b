// The benchmark support's kernels compiled with AVX2 (this file only: -mavx2, never -mfma).
#define XF_SIMD_NS avx2
#define XF_SIMD_NAME "avx2"
#include "bench_kernels.inl"

namespace xf::fluid::bench::detail {
const BenchKernels* avx2_bench_kernels() { return &avx2::kernels; }
}  // namespace xf::fluid::bench::detail
