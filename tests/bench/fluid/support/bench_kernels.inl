// Body of the benchmark support's kernels (neighbour lists, the box step); included by
// bench_kernels_baseline.cpp, bench_kernels_avx2.cpp and bench_kernels_avx512.cpp with XF_SIMD_NS
// set to a namespace of their own (the library's simd_lanes.inl says why). See bench_kernels.hpp
// for what the loops promise.
#include "bench_kernels.hpp"
#include "simd_lanes.inl"

namespace xf::fluid::bench::detail::XF_SIMD_NS {
namespace {

using namespace xf::fluid::detail;
using namespace xf::fluid::detail::XF_SIMD_NS;

// The distance test of a group of candidates against the particle(s) in p, and the density terms
// of the hits added to acc; returns the hit mask. `valid` masks lanes past the range's end (they
// belong to other cells); full groups pass all ones.
template <class F, class I>
[[gnu::always_inline]] inline I distance_test(F px, F py, F pz, F cx, F cy, F cz, I valid, F lim, F& acc) {
  const F dx = px - cx, dy = py - cy, dz = pz - cz;
  const F d2 = dx * dx + dy * dy + dz * dz;
  const I hit = (d2 < lim) & valid;
  const F w = lim - d2;
  acc += keep(hit, w * w * w);
  return hit;
}

// Compaction without a branch per candidate: all eight lanes' slots (t + lane) are written at the
// end of the list, which then advances by the number of hits (bits: the hit lanes).
[[gnu::always_inline]] inline void append_hits(std::int32_t t, unsigned bits, std::uint32_t* list,
                                               std::uint32_t& count) {
  const i8 packed = splati(t) + load8i(compact.offsets[bits]);
  std::memcpy(list + count, &packed, sizeof packed);
  count += compact.popcount[bits];
}

// One group of eight candidates starting at slot t.
[[gnu::always_inline]] inline void scan_group(const float* xs, const float* ys, const float* zs, std::int32_t t,
                                              i8 valid, f8 px, f8 py, f8 pz, f8 lim, f8& acc, std::uint32_t* list,
                                              std::uint32_t& count) {
  const auto at = static_cast<std::size_t>(t);
  const i8 hit = distance_test(px, py, pz, load8(xs + at), load8(ys + at), load8(zs + at), valid, lim, acc);
  append_hits(t, mask_bits(hit), list, count);
}

ScanResult scan(const float* xs, const float* ys, const float* zs, const IndexRange* ranges, std::size_t range_count,
                float xi, float yi, float zi, float h2, std::uint32_t* list) {
  const f8 px = splat(xi), py = splat(yi), pz = splat(zi), lim = splat(h2);
  const i8 iota{0, 1, 2, 3, 4, 5, 6, 7}, all = splati(-1);
  f8 acc = splat(0.0f);
  std::uint32_t count = 0;
  for_each_group(
      ranges, range_count, [&](std::int32_t t) { scan_group(xs, ys, zs, t, all, px, py, pz, lim, acc, list, count); },
      [&](std::int32_t t, std::int32_t n) {
        scan_group(xs, ys, zs, t, iota < splati(n), px, py, pz, lim, acc, list, count);
      });
  return ScanResult{count, lane_sum(acc)};
}

// The force terms of one group of neighbours (fields f of their records, see load_transposed)
// added to the nine accumulators: acc[0..2] pressure, [3..5] viscosity, [6..8] cohesion. `self`
// holds the particle's own fields broadcast; rho_j is only read with cohesion on.
template <class F>
struct ForceSelf {
  F x, y, z, vx, vy, vz, p, rho;
};
template <class F, class I>
[[gnu::always_inline]] inline void force_terms(const ForceSelf<F>& self, const F f[8], F rho_j, F h, F tail,
                                               bool cohesion, F acc[9]) {
  const F zero = F{}, one = zero + 1.0f, two = zero + 2.0f;
  const F dx = self.x - f[0], dy = self.y - f[1], dz = self.z - f[2];
  const F r2 = dx * dx + dy * dy + dz * dz;
  F r;
  // __builtin_sqrtf, not std::sqrt: see CompactTable on inline functions shared by the copies.
  for (std::size_t l = 0; l < sizeof(F) / sizeof(float); ++l) r[l] = __builtin_sqrtf(r2[l]);
  const I positive = r > zero;
  const F inv_r = select(positive, one / select(positive, r, one), zero);
  const F hr = h - r;
  const F inv_rho_j = f[7];
  // pressure  (p_i/ρ_j + p_j/ρ_j)(h − r)²/r · (x_i − x_j)
  const F sp = (self.p * inv_rho_j + f[3]) * hr * hr * inv_r;
  acc[0] += sp * dx;
  acc[1] += sp * dy;
  acc[2] += sp * dz;
  // viscosity (v_j − v_i)/ρ_j (h − r)
  const F sv = inv_rho_j * hr;
  acc[3] += sv * (f[4] - self.vx);
  acc[4] += sv * (f[5] - self.vy);
  acc[5] += sv * (f[6] - self.vz);
  if (cohesion) {
    // Akinci 2013 cohesion: K_ij C(r) r̂ without constants, K_ij ∝ 1/(ρ_i + ρ_j)
    const F hr3 = hr * hr * hr, r3 = r2 * r;
    const F c = select(two * r > h, hr3 * r3, two * hr3 * r3 - tail);
    const F sc = c * inv_r / (self.rho + rho_j);
    acc[6] += sc * dx;
    acc[7] += sc * dy;
    acc[8] += sc * dz;
  }
}

// The nine accumulators' lane sums, each the fixed tree of lane_sum.
[[gnu::always_inline]] inline ForceSums to_sums(const f8 acc[9]) {
  const f8 sums = lane_sums8(acc[0], acc[1], acc[2], acc[3], acc[4], acc[5], acc[6], acc[7]);
  return ForceSums{{sums[0], sums[1], sums[2]}, {sums[3], sums[4], sums[5]}, {sums[6], sums[7], lane_sum(acc[8])}};
}

ForceSums force_sums(const ForceInputs& in, std::uint32_t i, const std::uint32_t* list, std::size_t n) {
  const ForceRecord& rec = in.records[i];
  const ForceSelf<f8> self{splat(rec.x),  splat(rec.y),  splat(rec.z),          splat(rec.vx),
                           splat(rec.vy), splat(rec.vz), splat(in.pressure[i]), splat(in.rho[i])};
  const f8 h = splat(in.h), tail = splat(in.coh_tail);
  f8 acc[9];
  for (f8& a : acc) a = splat(0.0f);
  for (std::size_t t = 0; t < n; t += lanes) {
    const std::uint32_t* j = list + t;
    f8 f[8];
    load_transposed(in.records, j, f);
    force_terms<f8, i8>(self, f, in.cohesion ? gather8(in.rho, j) : h, h, tail, in.cohesion, acc);
  }
  return to_sums(acc);
}

// One symplectic-Euler step in the box [lo, hi] for eight particles (see BoxStep), in place.
[[gnu::always_inline]] inline void move8(const BoxStep& box, std::size_t axis, f8& pos, f8& vel, f8 acc) {
  const f8 v = vel + splat(box.dt) * acc;
  const f8 p = pos + splat(box.dt) * v;
  const f8 lo = splat(box.lo[axis]), hi = splat(box.hi[axis]);
  const i8 below = ~(p >= lo);  // also catches NaN
  const i8 above = p > hi;
  const i8 toward_wall = (below & (v < splat(0.0f))) | (~below & above & (v > splat(0.0f)));
  const f8 bounced = select(toward_wall, splat(-box.restitution) * v, v);
  pos = select(below, lo, select(above, hi, p));
  vel = select((bounced - bounced) == splat(0.0f), bounced, splat(0.0f));  // finite, else 0
}

// Eight particles from records[0, 8) (or from pos_in/vel_in), with accelerations acc[axis][0, 8),
// into pos_out/vel_out[axis][0, 8).
[[gnu::always_inline]] inline void move_group(const BoxStep& box, const ForceRecord* records, const float* const* acc,
                                              const float* const* pos_in, const float* const* vel_in,
                                              float* const* pos_out, float* const* vel_out) {
  const std::uint32_t lanes_of[lanes] = {0, 1, 2, 3, 4, 5, 6, 7};
  f8 f[8];  // the records' fields: x, y, z, p/ρ, vx, vy, vz, 1/ρ
  if (records != nullptr) load_transposed(records, lanes_of, f);
  for (std::size_t axis = 0; axis < 3; ++axis) {
    f8 p = records != nullptr ? f[axis] : load8(pos_in[axis]);
    f8 v = records != nullptr ? f[4 + axis] : load8(vel_in[axis]);
    move8(box, axis, p, v, load8(acc[axis]));
    std::memcpy(pos_out[axis], &p, sizeof p);
    std::memcpy(vel_out[axis], &v, sizeof v);
  }
}

void move_in_box(const BoxStep& box, const ForceRecord* records, const float* const* acc, std::size_t begin,
                 std::size_t end, float* const* pos, float* const* vel) {
  std::size_t k = begin;
  for (; k + lanes <= end; k += lanes) {
    const float* a[3] = {acc[0] + (k - begin), acc[1] + (k - begin), acc[2] + (k - begin)};
    float* p[3] = {pos[0] + k, pos[1] + k, pos[2] + k};
    float* v[3] = {vel[0] + k, vel[1] + k, vel[2] + k};
    move_group(box, records != nullptr ? records + k : nullptr, a, p, v, p, v);
  }
  if (k == end) return;
  // A short last group: its particles copied into a group of eight (the other lanes zeros, moved
  // and dropped), so every particle takes the same operations.
  const std::size_t m = end - k;
  ForceRecord group[lanes] = {};
  float a[3][lanes] = {}, p[3][lanes] = {}, v[3][lanes] = {};
  if (records != nullptr) std::memcpy(group, records + k, m * sizeof(ForceRecord));
  for (std::size_t axis = 0; axis < 3; ++axis) {
    std::memcpy(a[axis], acc[axis] + (k - begin), m * sizeof(float));
    std::memcpy(p[axis], pos[axis] + k, m * sizeof(float));
    std::memcpy(v[axis], vel[axis] + k, m * sizeof(float));
  }
  const float* a_of[3] = {a[0], a[1], a[2]};
  float* p_of[3] = {p[0], p[1], p[2]};
  float* v_of[3] = {v[0], v[1], v[2]};
  move_group(box, records != nullptr ? group : nullptr, a_of, p_of, v_of, p_of, v_of);
  for (std::size_t axis = 0; axis < 3; ++axis) {
    std::memcpy(pos[axis] + k, p[axis], m * sizeof(float));
    std::memcpy(vel[axis] + k, v[axis], m * sizeof(float));
  }
}

#if defined(XF_SIMD_WIDE)
// --- Two particles per register (the AVX-512 copy): particle a in lanes 0–7, b in lanes 8–15. ---
typedef float f16 __attribute__((vector_size(64)));
typedef std::int32_t i16 __attribute__((vector_size(64)));

[[gnu::always_inline]] inline f16 join(f8 lo, f8 hi) {
  return __builtin_shufflevector(lo, hi, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
}
[[gnu::always_inline]] inline f16 halves(float a, float b) { return join(splat(a), splat(b)); }
[[gnu::always_inline]] inline f8 low(f16 v) { return __builtin_shufflevector(v, v, 0, 1, 2, 3, 4, 5, 6, 7); }
[[gnu::always_inline]] inline f8 high(f16 v) { return __builtin_shufflevector(v, v, 8, 9, 10, 11, 12, 13, 14, 15); }
// The eight lanes twice, as an intrinsics register.
[[gnu::always_inline]] inline __m512 wide(f8 v) {
  const f16 both = join(v, v);
  __m512 out;
  std::memcpy(&out, &both, sizeof out);
  return out;
}

// Up to eight particles of one cell against the cell's candidates, two particles per register
// (R registers), so that each group of candidates is loaded and broadcast once for all of them.
// Written with AVX-512 intrinsics rather than the generic vectors: the hit mask stays in a mask
// register, the density terms are a masked add (a skipped lane adds nothing, the 8-lane code adds
// +0: the same bits, as every sum here is ≥ +0), and the hits are packed by vpcompressd instead of
// the lane-offset table. Per lane the arithmetic is the 8-lane scan's.
template <int R>
void scan_cell_regs(const float* xs, const float* ys, const float* zs, const IndexRange* ranges,
                    std::size_t range_count, const float* const* xyz, std::size_t m, float h2,
                    std::uint32_t* const* lists, ScanResult* out) {
  __m512 px[R], py[R], pz[R], acc[R];
  __mmask16 present[R];  // an odd m leaves the last register's high half empty
  std::uint32_t* list[2 * R];
  std::uint32_t count[2 * R];
  std::uint32_t spare[lanes];  // where the empty half's (always empty) hits go
  for (int r = 0; r < R; ++r) {
    const std::size_t a = 2 * static_cast<std::size_t>(r), b = a + 1 < m ? a + 1 : a;
    px[r] = _mm512_insertf32x8(_mm512_set1_ps(xyz[a][0]), _mm256_set1_ps(xyz[b][0]), 1);
    py[r] = _mm512_insertf32x8(_mm512_set1_ps(xyz[a][1]), _mm256_set1_ps(xyz[b][1]), 1);
    pz[r] = _mm512_insertf32x8(_mm512_set1_ps(xyz[a][2]), _mm256_set1_ps(xyz[b][2]), 1);
    acc[r] = _mm512_setzero_ps();
    present[r] = a + 1 < m ? 0xffffu : 0x00ffu;
    list[2 * r] = lists[a];
    list[2 * r + 1] = a + 1 < m ? lists[a + 1] : spare;
    count[2 * r] = count[2 * r + 1] = 0;
  }
  const __m512 lim = _mm512_set1_ps(h2);
  const __m256i iota = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
  // The eight candidates of slot t against every particle; `valid`: the lanes inside the range.
  auto group = [&](std::int32_t t, __mmask16 valid) {
    const auto at = static_cast<std::size_t>(t);
    const __m512 cx = wide(load8(xs + at)), cy = wide(load8(ys + at)), cz = wide(load8(zs + at));
    const __m256i slots = _mm256_add_epi32(_mm256_set1_epi32(t), iota);
    for (int r = 0; r < R; ++r) {
      const __m512 dx = _mm512_sub_ps(px[r], cx), dy = _mm512_sub_ps(py[r], cy), dz = _mm512_sub_ps(pz[r], cz);
      const __m512 d2 =
          _mm512_add_ps(_mm512_add_ps(_mm512_mul_ps(dx, dx), _mm512_mul_ps(dy, dy)), _mm512_mul_ps(dz, dz));
      const __mmask16 hit = _mm512_mask_cmp_ps_mask(valid & present[r], d2, lim, _CMP_LT_OQ);
      const __m512 w = _mm512_sub_ps(lim, d2);
      acc[r] = _mm512_mask_add_ps(acc[r], hit, acc[r], _mm512_mul_ps(_mm512_mul_ps(w, w), w));
      for (int half = 0; half < 2; ++half) {
        const auto bits = static_cast<__mmask8>(hit >> (8u * static_cast<unsigned>(half)));
        std::uint32_t& c = count[2 * r + half];
        _mm256_storeu_si256(reinterpret_cast<__m256i*>(list[2 * r + half] + c),
                            _mm256_maskz_compress_epi32(bits, slots));
        c += static_cast<std::uint32_t>(__builtin_popcount(bits));
      }
    }
  };
  for_each_group(
      ranges, range_count, [&](std::int32_t t) { group(t, 0xffffu); },
      [&](std::int32_t t, std::int32_t n) {
        const auto lanes_in = static_cast<unsigned>((1u << static_cast<unsigned>(n)) - 1u);
        group(t, static_cast<__mmask16>(lanes_in | (lanes_in << 8u)));
      });
  for (int r = 0; r < R; ++r) {
    f16 sums;
    std::memcpy(&sums, &acc[r], sizeof sums);
    const std::size_t a = 2 * static_cast<std::size_t>(r);
    out[a] = ScanResult{count[2 * r], lane_sum(low(sums))};
    if (a + 1 < m) out[a + 1] = ScanResult{count[2 * r + 1], lane_sum(high(sums))};
  }
}

void scan_cell(const float* xs, const float* ys, const float* zs, const IndexRange* ranges, std::size_t range_count,
               const float* const* xyz, std::size_t m, float h2, std::uint32_t* const* lists, ScanResult* out) {
  switch ((m + 1) / 2) {
    case 1:
      scan_cell_regs<1>(xs, ys, zs, ranges, range_count, xyz, m, h2, lists, out);
      break;
    case 2:
      scan_cell_regs<2>(xs, ys, zs, ranges, range_count, xyz, m, h2, lists, out);
      break;
    case 3:
      scan_cell_regs<3>(xs, ys, zs, ranges, range_count, xyz, m, h2, lists, out);
      break;
    default:
      scan_cell_regs<4>(xs, ys, zs, ranges, range_count, xyz, m, h2, lists, out);
      break;
  }
}

// load_transposed for two particles' groups at once: field k of a's records in the low half of
// out[k], of b's in the high half. The shuffles are the same ladder within each 256-bit half.
[[gnu::always_inline]] inline void load_transposed2(const ForceRecord* records, const std::uint32_t* ia,
                                                    const std::uint32_t* ib, f16 out[8]) {
  typedef float f8_alias __attribute__((vector_size(32), may_alias));
  f16 r[8];
  for (int l = 0; l < 8; ++l)
    r[l] =
        join(*reinterpret_cast<const f8_alias*>(&records[ia[l]]), *reinterpret_cast<const f8_alias*>(&records[ib[l]]));
  f16 t[8], u[8];
  for (int q = 0; q < 4; ++q) {
    t[2 * q] =
        __builtin_shufflevector(r[2 * q], r[2 * q + 1], 0, 16, 1, 17, 4, 20, 5, 21, 8, 24, 9, 25, 12, 28, 13, 29);
    t[2 * q + 1] =
        __builtin_shufflevector(r[2 * q], r[2 * q + 1], 2, 18, 3, 19, 6, 22, 7, 23, 10, 26, 11, 27, 14, 30, 15, 31);
  }
  for (int q = 0; q < 2; ++q) {
    const int a = 4 * q;
    u[a + 0] = __builtin_shufflevector(t[a + 0], t[a + 2], 0, 1, 16, 17, 4, 5, 20, 21, 8, 9, 24, 25, 12, 13, 28, 29);
    u[a + 1] = __builtin_shufflevector(t[a + 0], t[a + 2], 2, 3, 18, 19, 6, 7, 22, 23, 10, 11, 26, 27, 14, 15, 30, 31);
    u[a + 2] = __builtin_shufflevector(t[a + 1], t[a + 3], 0, 1, 16, 17, 4, 5, 20, 21, 8, 9, 24, 25, 12, 13, 28, 29);
    u[a + 3] = __builtin_shufflevector(t[a + 1], t[a + 3], 2, 3, 18, 19, 6, 7, 22, 23, 10, 11, 26, 27, 14, 15, 30, 31);
  }
  for (int k = 0; k < 4; ++k) {
    out[k] = __builtin_shufflevector(u[k], u[k + 4], 0, 1, 2, 3, 16, 17, 18, 19, 8, 9, 10, 11, 24, 25, 26, 27);
    out[k + 4] = __builtin_shufflevector(u[k], u[k + 4], 4, 5, 6, 7, 20, 21, 22, 23, 12, 13, 14, 15, 28, 29, 30, 31);
  }
}

// The group loop of force_sums_pair, with cohesion on or off at compile time: with it off, the
// neighbour indices are needed only for the record loads, and without the run-time test and the
// per-group choice of list GCC 12 kept all sixteen indices and addresses on the stack.
template <bool Cohesion>
[[gnu::always_inline]] inline void force_groups_pair(const ForceInputs& in, const ForceSelf<f16>& self, f16 h, f16 tail,
                                                     const std::uint32_t* list_a, std::size_t n_a,
                                                     const std::uint32_t* self_a, const std::uint32_t* list_b,
                                                     std::size_t n_b, const std::uint32_t* self_b, f16 acc[9]) {
  const auto group = [&](const std::uint32_t* ja, const std::uint32_t* jb) {
    f16 f[8];
    load_transposed2(in.records, ja, jb, f);
    if constexpr (Cohesion) {
      force_terms<f16, i16>(self, f, join(gather8(in.rho, ja), gather8(in.rho, jb)), h, tail, true, acc);
    } else {
      force_terms<f16, i16>(self, f, h, h, tail, false, acc);
    }
  };
  // Both lists side by side; then the longer one alone, the other half against the particle
  // itself, which adds exactly zero (as its padding does): each half ends with its own call's sums.
  const std::size_t both = n_a < n_b ? n_a : n_b;
  std::size_t t = 0;
  for (; t < both; t += lanes) group(list_a + t, list_b + t);
  for (; t < n_a; t += lanes) group(list_a + t, self_b);
  for (; t < n_b; t += lanes) group(self_a, list_b + t);
}

void force_sums_pair(const ForceInputs& in, std::uint32_t a, const std::uint32_t* list_a, std::size_t n_a,
                     std::uint32_t b, const std::uint32_t* list_b, std::size_t n_b, ForceSums out[2]) {
  const ForceRecord &ra = in.records[a], &rb = in.records[b];
  const ForceSelf<f16> self{halves(ra.x, rb.x),
                            halves(ra.y, rb.y),
                            halves(ra.z, rb.z),
                            halves(ra.vx, rb.vx),
                            halves(ra.vy, rb.vy),
                            halves(ra.vz, rb.vz),
                            halves(in.pressure[a], in.pressure[b]),
                            halves(in.rho[a], in.rho[b])};
  const f16 h = halves(in.h, in.h), tail = halves(in.coh_tail, in.coh_tail);
  f16 acc[9];
  for (f16& v : acc) v = f16{};
  const std::uint32_t self_a[lanes] = {a, a, a, a, a, a, a, a}, self_b[lanes] = {b, b, b, b, b, b, b, b};
  if (in.cohesion)
    force_groups_pair<true>(in, self, h, tail, list_a, n_a, self_a, list_b, n_b, self_b, acc);
  else
    force_groups_pair<false>(in, self, h, tail, list_a, n_a, self_a, list_b, n_b, self_b, acc);
  // lane_sums8 of both particles' accumulators at once: the same tree in each 256-bit half.
  const auto pair_sums2 = [](f16 x, f16 y) {
    return __builtin_shufflevector(x, y, 0, 2, 4, 6, 16, 18, 20, 22, 8, 10, 12, 14, 24, 26, 28, 30) +
           __builtin_shufflevector(x, y, 1, 3, 5, 7, 17, 19, 21, 23, 9, 11, 13, 15, 25, 27, 29, 31);
  };
  const f16 s01 = pair_sums2(acc[0], acc[1]), s23 = pair_sums2(acc[2], acc[3]);
  const f16 s45 = pair_sums2(acc[4], acc[5]), s67 = pair_sums2(acc[6], acc[7]);
  const f16 sums = pair_sums2(pair_sums2(s01, s23), pair_sums2(s45, s67));
  // The ninth accumulator's two lane sums as the same tree, three vector steps instead of fourteen
  // scalar adds: (0+1), (2+3), ... then their pairs, then the whole, in each half.
  typedef float f4 __attribute__((vector_size(16)));
  const f8 c1 = __builtin_shufflevector(acc[8], acc[8], 0, 2, 4, 6, 8, 10, 12, 14) +
                __builtin_shufflevector(acc[8], acc[8], 1, 3, 5, 7, 9, 11, 13, 15);
  const f4 c2 = __builtin_shufflevector(c1, c1, 0, 2, 4, 6) + __builtin_shufflevector(c1, c1, 1, 3, 5, 7);
  const float cohesion_z[2] = {c2[0] + c2[1], c2[2] + c2[3]};
  for (int half = 0; half < 2; ++half) {
    const int o = 8 * half;
    const float cz = cohesion_z[half];
    out[half] = ForceSums{{sums[o + 0], sums[o + 1], sums[o + 2]},
                          {sums[o + 3], sums[o + 4], sums[o + 5]},
                          {sums[o + 6], sums[o + 7], cz}};
  }
}

// Four particles with short lists (see SimdKernels::force_sums_quad): particle q's first four
// list entries in lanes 4q .. 4q + 3, loaded and transposed as load_transposed2 does two groups.
void force_sums_quad(const ForceInputs& in, const std::uint32_t* particles, const std::uint32_t* const* lists,
                     ForceSums out[4]) {
  const std::uint32_t lo[lanes] = {lists[0][0], lists[0][1], lists[0][2], lists[0][3],
                                   lists[1][0], lists[1][1], lists[1][2], lists[1][3]};
  const std::uint32_t hi[lanes] = {lists[2][0], lists[2][1], lists[2][2], lists[2][3],
                                   lists[3][0], lists[3][1], lists[3][2], lists[3][3]};
  // A value of each particle in its own four lanes.
  const auto quarters = [&](auto field) {
    const float a = field(particles[0]), b = field(particles[1]), c = field(particles[2]), d = field(particles[3]);
    return f16{a, a, a, a, b, b, b, b, c, c, c, c, d, d, d, d};
  };
  const ForceRecord* rec = in.records;
  const ForceSelf<f16> self{
      quarters([&](std::uint32_t i) { return rec[i].x; }),       quarters([&](std::uint32_t i) { return rec[i].y; }),
      quarters([&](std::uint32_t i) { return rec[i].z; }),       quarters([&](std::uint32_t i) { return rec[i].vx; }),
      quarters([&](std::uint32_t i) { return rec[i].vy; }),      quarters([&](std::uint32_t i) { return rec[i].vz; }),
      quarters([&](std::uint32_t i) { return in.pressure[i]; }), quarters([&](std::uint32_t i) { return in.rho[i]; })};
  const f16 h = halves(in.h, in.h), tail = halves(in.coh_tail, in.coh_tail);
  f16 acc[9];
  for (f16& v : acc) v = f16{};
  f16 f[8];
  load_transposed2(in.records, lo, hi, f);
  if (in.cohesion)
    force_terms<f16, i16>(self, f, join(gather8(in.rho, lo), gather8(in.rho, hi)), h, tail, true, acc);
  else
    force_terms<f16, i16>(self, f, h, h, tail, false, acc);
  // Adjacent lanes of two vectors summed: x's eight pairs, then y's.
  const auto pairs = [](f16 x, f16 y) {
    return __builtin_shufflevector(x, y, 0, 2, 4, 6, 8, 10, 12, 14, 16, 18, 20, 22, 24, 26, 28, 30) +
           __builtin_shufflevector(x, y, 1, 3, 5, 7, 9, 11, 13, 15, 17, 19, 21, 23, 25, 27, 29, 31);
  };
  // Two levels: each accumulator's four quarter sums (0+1)+(2+3), four accumulators per vector.
  const f16 s0 = pairs(pairs(acc[0], acc[1]), pairs(acc[2], acc[3]));
  const f16 s1 = pairs(pairs(acc[4], acc[5]), pairs(acc[6], acc[7]));
  const f16 s2 = pairs(pairs(acc[8], acc[8]), pairs(acc[8], acc[8]));
  for (int q = 0; q < 4; ++q)
    out[q] = ForceSums{{s0[q], s0[4 + q], s0[8 + q]}, {s0[12 + q], s1[q], s1[4 + q]}, {s1[8 + q], s1[12 + q], s2[q]}};
}
#endif

}  // namespace

#if defined(XF_SIMD_WIDE)
const BenchKernels kernels{XF_SIMD_NAME,     &scan,       &force_sums, &scan_cell, &force_sums_pair,
                           &force_sums_quad, &move_in_box};
#else
const BenchKernels kernels{XF_SIMD_NAME, &scan, &force_sums, nullptr, nullptr, nullptr, &move_in_box};
#endif

}  // namespace xf::fluid::bench::detail::XF_SIMD_NS
