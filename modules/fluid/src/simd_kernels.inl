// Body of the SPH hot loops; included by simd_kernels_baseline.cpp, simd_kernels_avx2.cpp and
// simd_kernels_avx512.cpp with XF_SIMD_NS set to a namespace of their own (see simd_lanes.inl).
// See simd_kernels.hpp for what the loops promise.
#include "simd_lanes.inl"

namespace xf::fluid::detail::XF_SIMD_NS {
namespace {

// The candidates ahead of each particle of a run (see SimdKernels::scan_ahead_run), a group of
// eight at a time; each hit's slot and its (h² − r²)³, compacted with the lane-offset table (the
// terms moved down to their slots' places by the same permutation).
AheadRun scan_ahead_run(const float* xs, const float* ys, const float* zs, std::uint32_t first, std::uint32_t last,
                        std::uint32_t own_end, const IndexRange* ranges, std::size_t range_count, float h2,
                        std::uint32_t most, std::uint32_t* is, std::uint32_t* js, float* ws) {
  const f8 lim = splat(h2);
  const i8 iota{0, 1, 2, 3, 4, 5, 6, 7}, all = splati(-1);
  std::uint32_t count = 0;
  for (std::uint32_t k = first; k < last; ++k) {
    const f8 px = splat(xs[k]), py = splat(ys[k]), pz = splat(zs[k]);
    const std::uint32_t start = count;
    const auto group = [&](std::int32_t t, i8 valid) {
      const auto at = static_cast<std::size_t>(t);
      const f8 dx = px - load8(xs + at), dy = py - load8(ys + at), dz = pz - load8(zs + at);
      const f8 d2 = dx * dx + dy * dy + dz * dz;
      const i8 hit = (d2 < lim) & valid;
      const f8 w = lim - d2;
      const unsigned bits = mask_bits(hit);
      const i8 offsets = load8i(compact.offsets[bits]);
      const i8 slots = splati(t) + offsets;
      // Lane l takes the term of hit lane offsets[l]: one permutation where the CPU has it (the
      // lane loop, which GCC and Clang both compile, is not turned into one).
      const f8 cube = w * w * w;
      f8 terms;
#if defined(__AVX2__)
      __m256 v;
      __m256i index;
      std::memcpy(&v, &cube, sizeof v);
      std::memcpy(&index, &offsets, sizeof index);
      const __m256 moved = _mm256_permutevar8x32_ps(v, index);
      std::memcpy(&terms, &moved, sizeof terms);
#else
      for (std::size_t l = 0; l < lanes; ++l) terms[l] = cube[offsets[l]];
#endif
      std::memcpy(js + count, &slots, sizeof slots);
      std::memcpy(ws + count, &terms, sizeof terms);
      count += compact.popcount[bits];
    };
    const auto full = [&](std::int32_t t) { group(t, all); };
    const auto partial = [&](std::int32_t t, std::int32_t n) { group(t, iota < splati(n)); };
    const IndexRange later{k + 1, own_end};  // the later slots of its own bucket (and the +x cell's)
    for_each_group(&later, 1, full, partial);
    for_each_group(ranges, range_count, full, partial);
    // Whole groups of k from its first pair on (the next particle's pairs overwrite the rest).
    const i8 self = splati(static_cast<std::int32_t>(k));
    for (std::uint32_t e = start; e < count; e += lanes) std::memcpy(is + e, &self, sizeof self);
    if (count - start > most) return AheadRun{count, k};
  }
  return AheadRun{count, AheadRun::no_particle};
}

// The force on i of each pair (i, j), eight pairs to the lanes (see
// SimdKernels::pair_forces). Per pair, with the kernel constants folded in:
//   pressure   P (p_i/(ρ_iρ_j) + p_j/(ρ_jρ_i)) (h − r)²/r (x_i − x_j)
//   cohesion   C C(r)/r / (ρ_i + ρ_j) (x_i − x_j)
//   viscosity  V (h − r)/(ρ_iρ_j) (v_j − v_i)
// Each factor is symmetric in i and j bit for bit (sums and products of the two sides, which
// commute), so the force on j is exactly the negative of this one: momentum is conserved to the
// rounding of the sums alone.
void pair_forces(const PairForceInputs& in, const std::uint32_t* first, const std::uint32_t* second, std::size_t m,
                 float* fx, float* fy, float* fz) {
  const f8 zero = splat(0.0f), one = splat(1.0f), two = splat(2.0f);
  const f8 h = splat(in.h), tail = splat(in.coh_tail);
  const f8 pressure = splat(in.pressure), viscosity = splat(in.viscosity), cohesion = splat(in.cohesion_scale);
  for (std::size_t t = 0; t < m; t += lanes) {
    f8 a[8], b[8];  // the fields of the records of i and of j (see load_transposed)
    load_transposed(in.records, first + t, a);
    load_transposed(in.records, second + t, b);
    const f8 dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];
    const f8 r2 = dx * dx + dy * dy + dz * dz;
    f8 r;
    for (std::size_t l = 0; l < lanes; ++l) r[l] = __builtin_sqrtf(r2[l]);
    const i8 positive = r > zero;
    const f8 inv_r = select(positive, one / select(positive, r, one), zero);
    const f8 hr = h - r;
    f8 q = pressure * ((a[3] * b[7] + b[3] * a[7]) * (hr * hr) * inv_r);
    if (in.cohesion) {
      const f8 hr3 = hr * hr * hr, r3 = r2 * r;
      const f8 c = select(two * r > h, hr3 * r3, two * hr3 * r3 - tail);
      q = q + cohesion * (c * inv_r / (gather8(in.rho, first + t) + gather8(in.rho, second + t)));
    }
    const f8 qv = viscosity * ((a[7] * b[7]) * hr);
    const f8 ox = q * dx + qv * (b[4] - a[4]), oy = q * dy + qv * (b[5] - a[5]), oz = q * dz + qv * (b[6] - a[6]);
    std::memcpy(fx + t, &ox, sizeof ox);
    std::memcpy(fy + t, &oy, sizeof oy);
    std::memcpy(fz + t, &oz, sizeof oz);
  }
}

// The box of n points, as BoundsFn (min and max are exact: every copy gives the same box).
void bounds(const float* x, const float* y, const float* z, std::size_t n, float* box) {
  const float* axes[3] = {x, y, z};
  for (std::size_t a = 0; a < 3; ++a) {
    const float* v = axes[a];
    float lo = v[0], hi = v[0];
    std::size_t i = 1;
    if (n >= 2 * lanes) {  // eight running boxes, merged at the end (min and max are exact)
      f8 lo8 = load8(v), hi8 = lo8;
      for (i = lanes; i + lanes <= n; i += lanes) {
        const f8 q = load8(v + i);
        lo8 = select(q < lo8, q, lo8);
        hi8 = select(q > hi8, q, hi8);
      }
      for (std::size_t l = 0; l < lanes; ++l) {
        lo = lo8[l] < lo ? lo8[l] : lo;
        hi = hi8[l] > hi ? hi8[l] : hi;
      }
    }
    for (; i < n; ++i) {
      lo = v[i] < lo ? v[i] : lo;
      hi = v[i] > hi ? v[i] : hi;
    }
    box[a] = lo;
    box[3 + a] = hi;
  }
}

// floor(v · inv_cell), clamped to ±limit, as an integer (NeighbourGrid::cell_coord's arithmetic:
// floor, min and max are exact, so the vector forms give the scalar's integers).
void cell_coords(const float* x, const float* y, const float* z, std::size_t n, float inv_cell, float limit,
                 std::int32_t* cx, std::int32_t* cy, std::int32_t* cz) {
  std::size_t i = 0;
#if defined(__AVX512F__)
  const __m512 scale = _mm512_set1_ps(inv_cell), lo = _mm512_set1_ps(-limit), hi = _mm512_set1_ps(limit);
  // The zero-masking forms with every lane on: the plain ones pass GCC 12 an "undefined" source
  // that -Wmaybe-uninitialized reports.
  constexpr __mmask16 all = 0xffffu;
  const auto coords16 = [&](const float* v, std::int32_t* out) {
    const __m512 c = _mm512_maskz_roundscale_ps(all, _mm512_mul_ps(_mm512_loadu_ps(v + i), scale),
                                                _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC);
    _mm512_storeu_si512(out + i,
                        _mm512_maskz_cvttps_epi32(all, _mm512_maskz_min_ps(all, _mm512_maskz_max_ps(all, c, lo), hi)));
  };
  for (; i + 16 <= n; i += 16) {
    coords16(x, cx);
    coords16(y, cy);
    coords16(z, cz);
  }
#elif defined(__AVX2__)
  const __m256 scale = _mm256_set1_ps(inv_cell), lo = _mm256_set1_ps(-limit), hi = _mm256_set1_ps(limit);
  const auto coords8 = [&](const float* v, std::int32_t* out) {
    const __m256 c = _mm256_floor_ps(_mm256_mul_ps(_mm256_loadu_ps(v + i), scale));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(out + i),
                        _mm256_cvttps_epi32(_mm256_min_ps(_mm256_max_ps(c, lo), hi)));
  };
  for (; i + 8 <= n; i += 8) {
    coords8(x, cx);
    coords8(y, cy);
    coords8(z, cz);
  }
#endif
  const auto coord = [&](float v) {
    const float c = __builtin_floorf(v * inv_cell);
    return static_cast<std::int32_t>(c < -limit ? -limit : (c > limit ? limit : c));
  };
  for (; i < n; ++i) {
    cx[i] = coord(x[i]);
    cy[i] = coord(y[i]);
    cz[i] = coord(z[i]);
  }
}

}  // namespace

const SimdKernels kernels{XF_SIMD_NAME, &cell_coords, &bounds, &scan_ahead_run, &pair_forces};

}  // namespace xf::fluid::detail::XF_SIMD_NS
