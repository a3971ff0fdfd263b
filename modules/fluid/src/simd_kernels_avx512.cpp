// The SPH hot loops compiled with AVX-512 F/VL/DQ/BW and POPCNT (this file only), used where the
// CPU has them: see simd_kernels.hpp. No FMA is emitted: -ffp-contract=off keeps every a * b + c
// two roundings, as in the other copies (objdump shows no vfmadd). XF_SIMD_WIDE turns on the
// two-particle loops, which put two particles' eight lanes side by side in one 512-bit register,
// and the four-particle force sums for short lists (four lanes each: the other four add +0).
#define XF_SIMD_NS avx512
#define XF_SIMD_NAME "avx512"
#define XF_SIMD_WIDE 1
#include "simd_kernels.inl"

namespace xf::fluid::detail {
const SimdKernels* avx512_kernels() {
  static const bool supported = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl") &&
                                __builtin_cpu_supports("popcnt") && __builtin_cpu_supports("avx512dq") &&
                                __builtin_cpu_supports("avx512bw");
  return supported ? &avx512::kernels : nullptr;
}
}  // namespace xf::fluid::detail
