// The SPH hot loops compiled with AVX2 (this file only: -mavx2, never -mfma), used where the CPU
// has it: see simd_kernels.hpp.
#define XF_SIMD_NS avx2
#define XF_SIMD_NAME "avx2"
#include "simd_kernels.inl"

namespace xf::fluid::detail {
const SimdKernels* avx2_kernels() {
  static const bool supported = __builtin_cpu_supports("avx2");
  return supported ? &avx2::kernels : nullptr;
}
}  // namespace xf::fluid::detail
