// The SPH hot loops for any x86-64 (SSE2) or other CPU: see simd_kernels.hpp.
#define XF_SIMD_NS baseline
#define XF_SIMD_NAME "baseline"
#include "simd_kernels.inl"

namespace xf::fluid::detail {
const SimdKernels& baseline_kernels() { return baseline::kernels; }
#if !defined(XF_FLUID_HAVE_AVX2)
const SimdKernels* avx2_kernels() { return nullptr; }
const SimdKernels* avx512_kernels() { return nullptr; }
#endif
}  // namespace xf::fluid::detail
