// The collider's leaf test compiled with AVX-512: see leaf_test.hpp.
#define XF_SIMD_NS avx512
#include "leaf_test.inl"
