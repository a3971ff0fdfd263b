// Body of the collider's leaf test; included by leaf_test_baseline.cpp, leaf_test_avx2.cpp and
// leaf_test_avx512.cpp with XF_SIMD_NS set (the copies are compiled with different flags, so the
// test calls no inline function: builtins and plain arrays only).
#include <bit>
#include <cstring>

#include "leaf_test.hpp"

namespace xf::surface::detail::XF_SIMD_NS {

std::uint64_t leaf_candidates(const float* const* bounds, std::uint32_t count, const float* lo, const float* hi) {
  std::uint8_t may_meet[leaf_triangles] = {};
  const float *lo_x = bounds[0], *lo_y = bounds[1], *lo_z = bounds[2], *hi_x = bounds[3], *hi_y = bounds[4],
              *hi_z = bounds[5];
  const float qlo_x = lo[0], qlo_y = lo[1], qlo_z = lo[2], qhi_x = hi[0], qhi_y = hi[1], qhi_z = hi[2];
  for (std::uint32_t q = 0; q < count; ++q)
    may_meet[q] =
        static_cast<std::uint8_t>(static_cast<unsigned>(lo_x[q] <= qhi_x) & static_cast<unsigned>(qlo_x <= hi_x[q]) &
                                  static_cast<unsigned>(lo_y[q] <= qhi_y) & static_cast<unsigned>(qlo_y <= hi_y[q]) &
                                  static_cast<unsigned>(lo_z[q] <= qhi_z) & static_cast<unsigned>(qlo_z <= hi_z[q]));
  static_assert(leaf_triangles % 8 == 0 && leaf_triangles <= 64, "a leaf's flags fit one 64-bit mask, eight at a time");
  static_assert(std::endian::native == std::endian::little, "the multiply below reads byte q as bit q");
  // The flags as one bit each, so that only the (few) triangles that may meet are visited.
  std::uint64_t candidates = 0;
  for (std::uint32_t q = 0; q < leaf_triangles; q += 8) {
    std::uint64_t eight;  // eight 0/1 bytes; the multiply gathers their low bits into the top byte
    std::memcpy(&eight, may_meet + q, sizeof eight);
    candidates |= ((eight * 0x0102040810204080ull) >> 56) << q;
  }
  return candidates;
}

}  // namespace xf::surface::detail::XF_SIMD_NS
