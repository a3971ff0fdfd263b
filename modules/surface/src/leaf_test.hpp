#pragma once
// The collider's leaf test, compiled once per instruction set from leaf_test.inl by
// xf_fluid_simd_copies (the project's one way of building code for several CPUs) and picked by
// xf::fluid::simd_level_for() (collider.cpp).
#include <cstdint>

namespace xf::surface::detail {

inline constexpr std::uint32_t leaf_triangles = 64;  // FaceCollider::leaf_size

// Bit q set where triangle q of a leaf (of `count` <= 64, its rest bounds bounds[0..5][q]: lo x,
// y, z, hi x, y, z) may meet the query box [lo, hi] (three floats each), one already moved back by
// the leaf's shift: all of them at once, with no branch per triangle. The same bits in every copy
// (comparisons only).
using LeafTest = std::uint64_t (*)(const float* const* bounds, std::uint32_t count, const float* lo, const float* hi);

namespace baseline {
std::uint64_t leaf_candidates(const float* const* bounds, std::uint32_t count, const float* lo, const float* hi);
}
namespace avx2 {
std::uint64_t leaf_candidates(const float* const* bounds, std::uint32_t count, const float* lo, const float* hi);
}
namespace avx512 {
std::uint64_t leaf_candidates(const float* const* bounds, std::uint32_t count, const float* lo, const float* hi);
}

}  // namespace xf::surface::detail
