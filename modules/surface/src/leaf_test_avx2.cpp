// The collider's leaf test compiled with AVX2: see leaf_test.hpp.
#define XF_SIMD_NS avx2
#include "leaf_test.inl"
