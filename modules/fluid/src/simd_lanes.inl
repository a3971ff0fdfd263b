// The 8-lane helpers the hot loops of every compiled copy are written with (GCC vector types,
// the same per-lane IEEE operations whatever the instruction set). Included by simd_kernels.inl and
// by the benchmarks' neighbour-list kernels, with XF_SIMD_NS set to the copy's namespace: the copies
// are compiled with different flags, so they must not share inline functions. Everything here has
// internal linkage and calls no library inline function (builtins and compiler intrinsics only).
#include <cstring>

#if defined(__SSE2__)
#include <immintrin.h>
#endif

#include "simd_kernels.hpp"

namespace xf::fluid::detail::XF_SIMD_NS {
namespace {

// Eight floats / ints as one value: one AVX register, two SSE registers, or eight scalars, with the
// same per-lane IEEE result in every case.
typedef float f8 __attribute__((vector_size(32)));
typedef std::int32_t i8 __attribute__((vector_size(32)));

[[gnu::always_inline]] inline f8 load8(const float* p) {
  f8 v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
[[gnu::always_inline]] inline i8 load8i(const std::int32_t* p) {
  i8 v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
[[gnu::always_inline]] inline f8 splat(float v) { return f8{v, v, v, v, v, v, v, v}; }
[[gnu::always_inline]] inline i8 splati(std::int32_t v) { return i8{v, v, v, v, v, v, v, v}; }
[[gnu::always_inline]] inline float lane_sum(f8 a) {
  return ((a[0] + a[1]) + (a[2] + a[3])) + ((a[4] + a[5]) + (a[6] + a[7]));
}
template <class F, class I>
[[gnu::always_inline]] inline F select(I mask, F a, F b) {
  return mask ? a : b;
}
// lane_sum of eight vectors at once, lane k of the result = lane_sum(v_k) bit for bit: the same
// pairwise tree ((0+1)+(2+3))+((4+5)+(6+7)), each level one vector add over two shuffled halves,
// instead of 7 scalar adds per vector (a particle with a handful of neighbours has one group of
// sums to do and would spend most of its time here).
[[gnu::always_inline]] inline f8 pair_sums(f8 a, f8 b) {
  return __builtin_shufflevector(a, b, 0, 2, 4, 6, 8, 10, 12, 14) +
         __builtin_shufflevector(a, b, 1, 3, 5, 7, 9, 11, 13, 15);
}
[[gnu::always_inline]] inline f8 lane_sums8(f8 v0, f8 v1, f8 v2, f8 v3, f8 v4, f8 v5, f8 v6, f8 v7) {
  // Level 1: lanes (0+1), (2+3), (4+5), (6+7) of two vectors side by side.
  const f8 s01 = pair_sums(v0, v1), s23 = pair_sums(v2, v3), s45 = pair_sums(v4, v5), s67 = pair_sums(v6, v7);
  // Level 2: ((0+1)+(2+3)), ((4+5)+(6+7)) of four vectors; level 3: the whole sum of each of eight.
  return pair_sums(pair_sums(s01, s23), pair_sums(s45, s67));
}
// a where mask is set, +0 elsewhere (a bitwise and: no blend needed). F/I: f8/i8, or f16/i16 in
// the AVX-512 copy's two-particle loops (the same lane operations, twice as many lanes).
template <class F, class I>
[[gnu::always_inline]] inline F keep(I mask, F a) {
  I bits;
  std::memcpy(&bits, &a, sizeof bits);
  bits &= mask;
  F out;
  std::memcpy(&out, &bits, sizeof out);
  return out;
}
// Bit l set where lane l of the comparison result is true (−1).
[[gnu::always_inline]] inline unsigned mask_bits(i8 m) {
#if defined(__AVX2__)
  __m256 v;
  std::memcpy(&v, &m, sizeof v);
  return static_cast<unsigned>(_mm256_movemask_ps(v));
#elif defined(__SSE2__)
  __m128 lo, hi;
  std::memcpy(&lo, &m, sizeof lo);
  std::memcpy(&hi, reinterpret_cast<const char*>(&m) + sizeof lo, sizeof hi);
  return static_cast<unsigned>(_mm_movemask_ps(lo)) | (static_cast<unsigned>(_mm_movemask_ps(hi)) << 4u);
#else
  unsigned bits = 0;
  for (unsigned l = 0; l < lanes; ++l) bits |= (static_cast<unsigned>(m[l]) & 1u) << l;
  return bits;
#endif
}

// The candidate ranges in groups of eight slots: full(t) for a whole group starting at slot t,
// partial(t, n) for a range's last n < 8 slots (the lanes past n belong to other cells).
template <class Full, class Partial>
[[gnu::always_inline]] inline void for_each_group(const IndexRange* ranges, std::size_t range_count, Full full,
                                                  Partial partial) {
  constexpr auto width = static_cast<std::int32_t>(lanes);
  for (std::size_t r = 0; r < range_count; ++r) {
    const auto b = static_cast<std::int32_t>(ranges[r].begin), e = static_cast<std::int32_t>(ranges[r].end);
    std::int32_t t = b;
    for (; t + width <= e; t += width) full(t);
    if (t < e) partial(t, e - t);
  }
}

[[gnu::always_inline]] inline f8 gather8(const float* base, const std::uint32_t* idx) {
  return f8{base[idx[0]], base[idx[1]], base[idx[2]], base[idx[3]],
            base[idx[4]], base[idx[5]], base[idx[6]], base[idx[7]]};
}

// The eight fields of eight records as eight vectors (field k of record l in lane l of out[k]).
// The shuffles are the unpack / shuffle / permute2f128 ladder of an AVX 8×8 transpose, written
// portably so the baseline copy gets the same values from SSE shuffles.
[[gnu::always_inline]] inline void load_transposed(const ForceRecord* records, const std::uint32_t* idx, f8 out[8]) {
  // A direct aligned vector load of each record (a memcpy into an array would go through the
  // stack and stall on store forwarding).
  typedef float f8_alias __attribute__((vector_size(32), may_alias));
  f8 r[8];
  for (int l = 0; l < 8; ++l) r[l] = *reinterpret_cast<const f8_alias*>(&records[idx[l]]);
  f8 t[8], u[8];
  for (int q = 0; q < 4; ++q) {
    t[2 * q] = __builtin_shufflevector(r[2 * q], r[2 * q + 1], 0, 8, 1, 9, 4, 12, 5, 13);        // unpacklo
    t[2 * q + 1] = __builtin_shufflevector(r[2 * q], r[2 * q + 1], 2, 10, 3, 11, 6, 14, 7, 15);  // unpackhi
  }
  for (int q = 0; q < 2; ++q) {
    const int a = 4 * q;
    u[a + 0] = __builtin_shufflevector(t[a + 0], t[a + 2], 0, 1, 8, 9, 4, 5, 12, 13);    // shuffle 1:0:1:0
    u[a + 1] = __builtin_shufflevector(t[a + 0], t[a + 2], 2, 3, 10, 11, 6, 7, 14, 15);  // shuffle 3:2:3:2
    u[a + 2] = __builtin_shufflevector(t[a + 1], t[a + 3], 0, 1, 8, 9, 4, 5, 12, 13);
    u[a + 3] = __builtin_shufflevector(t[a + 1], t[a + 3], 2, 3, 10, 11, 6, 7, 14, 15);
  }
  for (int k = 0; k < 4; ++k) {
    out[k] = __builtin_shufflevector(u[k], u[k + 4], 0, 1, 2, 3, 8, 9, 10, 11);        // permute2f128 0x20
    out[k + 4] = __builtin_shufflevector(u[k], u[k + 4], 4, 5, 6, 7, 12, 13, 14, 15);  // permute2f128 0x31
  }
}

}  // namespace
}  // namespace xf::fluid::detail::XF_SIMD_NS
