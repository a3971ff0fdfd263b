// The SPH hot loops compiled with AVX-512 F/VL/DQ/BW and POPCNT (this file only): see
// simd_kernels.hpp. No FMA is emitted: -ffp-contract=off keeps every a * b + c two roundings.
#define XF_SIMD_NS avx512
#define XF_SIMD_NAME "avx512"
#include "simd_kernels.inl"

namespace xf::fluid::detail {
const SimdKernels* avx512_kernels() { return &avx512::kernels; }
}  // namespace xf::fluid::detail
