// The collider's leaf test for any x86-64 (SSE2) or other CPU: see leaf_test.hpp.
#define XF_SIMD_NS baseline
#include "leaf_test.inl"
