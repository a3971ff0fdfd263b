// The SPH hot loops compiled with AVX2 (this file only: -mavx2, never -mfma): see simd_kernels.hpp.
#define XF_SIMD_NS avx2
#define XF_SIMD_NAME "avx2"
#include "simd_kernels.inl"

namespace xf::fluid::detail {
const SimdKernels* avx2_kernels() { return &avx2::kernels; }
}  // namespace xf::fluid::detail
