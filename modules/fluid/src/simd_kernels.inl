// Body of the SPH hot loops; included by simd_kernels_baseline.cpp and simd_kernels_avx2.cpp with
// XF_SIMD_NS set to a namespace of their own (the two copies are compiled with different flags, so
// they must not share inline functions: everything here has internal linkage, and it calls no
// library inline function — builtins only). See simd_kernels.hpp for what the loops promise.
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
[[gnu::always_inline]] inline f8 select(i8 mask, f8 a, f8 b) { return mask ? a : b; }
// lane_sum of eight vectors at once, lane k of the result = lane_sum(v_k) bit for bit: the same
// pairwise tree ((0+1)+(2+3))+((4+5)+(6+7)), each level one vector add over two shuffled halves,
// instead of 7 scalar adds per vector (a particle with a handful of neighbours has one group of
// sums to do and would spend most of its time here).
[[gnu::always_inline]] inline f8 pair_sums(f8 a, f8 b) {
  return __builtin_shufflevector(a, b, 0, 2, 4, 6, 8, 10, 12, 14) + __builtin_shufflevector(a, b, 1, 3, 5, 7, 9, 11, 13, 15);
}
[[gnu::always_inline]] inline f8 lane_sums8(f8 v0, f8 v1, f8 v2, f8 v3, f8 v4, f8 v5, f8 v6, f8 v7) {
  // Level 1: lanes (0+1), (2+3), (4+5), (6+7) of two vectors side by side.
  const f8 s01 = pair_sums(v0, v1), s23 = pair_sums(v2, v3), s45 = pair_sums(v4, v5), s67 = pair_sums(v6, v7);
  // Level 2: ((0+1)+(2+3)), ((4+5)+(6+7)) of four vectors; level 3: the whole sum of each of eight.
  return pair_sums(pair_sums(s01, s23), pair_sums(s45, s67));
}
// a where mask is set, +0 elsewhere (a bitwise and: no blend needed).
[[gnu::always_inline]] inline f8 keep(i8 mask, f8 a) {
  i8 bits;
  std::memcpy(&bits, &a, sizeof bits);
  bits &= mask;
  f8 out;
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

// One group of eight candidates starting at slot t: the distance test, the density terms of the
// hits, and the hits appended to the list. `valid` masks lanes past the range's end (they belong
// to other cells); full groups pass all ones.
[[gnu::always_inline]] inline void scan_group(const float* xs, const float* ys, const float* zs, std::int32_t t,
                                              i8 valid, f8 px, f8 py, f8 pz, f8 lim, f8& acc,
                                              std::uint32_t* list, std::uint32_t& count) {
  const auto at = static_cast<std::size_t>(t);
  const f8 dx = px - load8(xs + at), dy = py - load8(ys + at), dz = pz - load8(zs + at);
  const f8 d2 = dx * dx + dy * dy + dz * dz;
  const i8 hit = (d2 < lim) & valid;
  const f8 w = lim - d2;
  acc += keep(hit, w * w * w);
  // Compaction without a branch per candidate: all eight lanes' slots are written at the end of
  // the list, which then advances by the number of hits.
  const unsigned bits = mask_bits(hit);
  const i8 packed = splati(t) + load8i(compact.offsets[bits]);
  std::memcpy(list + count, &packed, sizeof packed);
  count += compact.popcount[bits];
}

ScanResult scan(const float* xs, const float* ys, const float* zs, const IndexRange* ranges, std::size_t range_count,
                float xi, float yi, float zi, float h2, std::uint32_t* list) {
  const f8 px = splat(xi), py = splat(yi), pz = splat(zi), lim = splat(h2);
  const i8 iota{0, 1, 2, 3, 4, 5, 6, 7}, all = splati(-1);
  constexpr auto width = static_cast<std::int32_t>(lanes);
  f8 acc = splat(0.0f);
  std::uint32_t count = 0;
  for (std::size_t r = 0; r < range_count; ++r) {
    const auto b = static_cast<std::int32_t>(ranges[r].begin), e = static_cast<std::int32_t>(ranges[r].end);
    std::int32_t t = b;
    for (; t + width <= e; t += width) scan_group(xs, ys, zs, t, all, px, py, pz, lim, acc, list, count);
    if (t < e) scan_group(xs, ys, zs, t, iota < splati(e - t), px, py, pz, lim, acc, list, count);
  }
  return ScanResult{count, lane_sum(acc)};
}

[[gnu::always_inline]] inline f8 gather8(const float* base, const std::uint32_t* idx) {
  return f8{base[idx[0]], base[idx[1]], base[idx[2]], base[idx[3]],
            base[idx[4]], base[idx[5]], base[idx[6]], base[idx[7]]};
}

// The eight fields of eight records as eight vectors (field k of record l in lane l of out[k]).
// The shuffles are the unpack / shuffle / permute2f128 ladder of an AVX 8×8 transpose, written
// portably so the baseline copy gets the same values from SSE shuffles.
[[gnu::always_inline]] inline void load_transposed(const ForceRecord* records, const std::uint32_t* idx, f8 out[8]) {
  // A direct aligned vector load of each record (memcpy into an array here was lowered to two
  // 16-byte copies through the stack and a 32-byte reload: a store-forwarding stall per record).
  typedef float f8_alias __attribute__((vector_size(32), may_alias));
  f8 r[8];
  for (int l = 0; l < 8; ++l) r[l] = *reinterpret_cast<const f8_alias*>(&records[idx[l]]);
  f8 t[8], u[8];
  for (int q = 0; q < 4; ++q) {
    t[2 * q] = __builtin_shufflevector(r[2 * q], r[2 * q + 1], 0, 8, 1, 9, 4, 12, 5, 13);       // unpacklo
    t[2 * q + 1] = __builtin_shufflevector(r[2 * q], r[2 * q + 1], 2, 10, 3, 11, 6, 14, 7, 15);  // unpackhi
  }
  for (int q = 0; q < 2; ++q) {
    const int a = 4 * q;
    u[a + 0] = __builtin_shufflevector(t[a + 0], t[a + 2], 0, 1, 8, 9, 4, 5, 12, 13);  // shuffle 1:0:1:0
    u[a + 1] = __builtin_shufflevector(t[a + 0], t[a + 2], 2, 3, 10, 11, 6, 7, 14, 15);  // shuffle 3:2:3:2
    u[a + 2] = __builtin_shufflevector(t[a + 1], t[a + 3], 0, 1, 8, 9, 4, 5, 12, 13);
    u[a + 3] = __builtin_shufflevector(t[a + 1], t[a + 3], 2, 3, 10, 11, 6, 7, 14, 15);
  }
  for (int k = 0; k < 4; ++k) {
    out[k] = __builtin_shufflevector(u[k], u[k + 4], 0, 1, 2, 3, 8, 9, 10, 11);       // permute2f128 0x20
    out[k + 4] = __builtin_shufflevector(u[k], u[k + 4], 4, 5, 6, 7, 12, 13, 14, 15);  // permute2f128 0x31
  }
}

ForceSums force_sums(const ForceInputs& in, std::uint32_t i, const std::uint32_t* list, std::size_t n) {
  const ForceRecord& self = in.records[i];
  const f8 xi = splat(self.x), yi = splat(self.y), zi = splat(self.z);
  const f8 vxi = splat(self.vx), vyi = splat(self.vy), vzi = splat(self.vz);
  const f8 pi_ = splat(in.pressure[i]), rhoi = splat(in.rho[i]);
  const f8 h = splat(in.h), zero = splat(0.0f), one = splat(1.0f), two = splat(2.0f), tail = splat(in.coh_tail);
  f8 pax = zero, pay = zero, paz = zero, vax = zero, vay = zero, vaz = zero, cax = zero, cay = zero, caz = zero;
  for (std::size_t t = 0; t < n; t += lanes) {
    const std::uint32_t* j = list + t;
    f8 f[8];
    load_transposed(in.records, j, f);
    const f8 dx = xi - f[0], dy = yi - f[1], dz = zi - f[2];
    const f8 r2 = dx * dx + dy * dy + dz * dz;
    f8 r;
    // __builtin_sqrtf, not std::sqrt: see CompactTable on inline functions shared by the copies.
    for (std::size_t l = 0; l < lanes; ++l) r[l] = __builtin_sqrtf(r2[l]);
    const i8 positive = r > zero;
    const f8 inv_r = select(positive, one / select(positive, r, one), zero);
    const f8 hr = h - r;
    const f8 inv_rho_j = f[7];
    // pressure  (p_i/ρ_j + p_j/ρ_j)(h − r)²/r · (x_i − x_j)
    const f8 sp = (pi_ * inv_rho_j + f[3]) * hr * hr * inv_r;
    pax += sp * dx;
    pay += sp * dy;
    paz += sp * dz;
    // viscosity (v_j − v_i)/ρ_j (h − r)
    const f8 sv = inv_rho_j * hr;
    vax += sv * (f[4] - vxi);
    vay += sv * (f[5] - vyi);
    vaz += sv * (f[6] - vzi);
    if (in.cohesion) {
      // Akinci 2013 cohesion: K_ij C(r) r̂ without constants, K_ij ∝ 1/(ρ_i + ρ_j)
      const f8 hr3 = hr * hr * hr, r3 = r2 * r;
      const f8 c = select(two * r > h, hr3 * r3, two * hr3 * r3 - tail);
      const f8 sc = c * inv_r / (rhoi + gather8(in.rho, j));
      cax += sc * dx;
      cay += sc * dy;
      caz += sc * dz;
    }
  }
  const f8 sums = lane_sums8(pax, pay, paz, vax, vay, vaz, cax, cay);
  return ForceSums{{sums[0], sums[1], sums[2]}, {sums[3], sums[4], sums[5]}, {sums[6], sums[7], lane_sum(caz)}};
}

}  // namespace

const SimdKernels kernels{XF_SIMD_NAME, &scan, &force_sums};

}  // namespace xf::fluid::detail::XF_SIMD_NS
