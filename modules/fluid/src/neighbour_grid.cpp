#include "xf/fluid/neighbour_grid.hpp"

#include <algorithm>
#include <cmath>

#include "xf/fluid/fit.hpp"
#include "xf/jobs/worker_pool.hpp"

namespace xf::fluid {

using jobs::for_blocks;

void NeighbourGrid::cells_of(const float* x, const float* y, const float* z, std::size_t n, CellCoordsFn coords,
                             std::int32_t* cx, std::int32_t* cy, std::int32_t* cz) const {
  if (coords != nullptr) {
    coords(x, y, z, n, inv_cell_, coord_limit, cx, cy, cz);
    return;
  }
  for (std::size_t i = 0; i < n; ++i) {
    cx[i] = cell_coord(x[i]);
    cy[i] = cell_coord(y[i]);
    cz[i] = cell_coord(z[i]);
  }
}

void NeighbourGrid::choose_layout(const PointArrays& points, std::size_t n, WorkerPool* pool, BoundsFn bounds) {
  step_y_ = row_prime_y;
  step_z_ = row_prime_z;
  origin_ = 0;
  dense_ = false;
  if (!dense_allowed_ || n < min_dense_particles) return;
  // The box of the positions, a partial box per block merged in block order (min and max are
  // exact: the same box for any thread count). floor and the clamp keep order, so the cells of its
  // corners bound every particle's cell.
  constexpr std::size_t block = 4096;
  fit(block_boxes_, (n + block - 1) / block);
  for_blocks(pool, n, block, [&](std::size_t b, std::size_t e) {
    float* box = block_boxes_[b / block].data();
    if (bounds != nullptr && points.packed()) {
      bounds(points.x + b, points.y + b, points.z + b, e - b, box);
      return;
    }
    for (std::size_t i = b; i < e; ++i) {
      const float v[3] = {points.read(points.x, i), points.read(points.y, i), points.read(points.z, i)};
      for (std::size_t a = 0; a < 3; ++a) {
        box[a] = i == b ? v[a] : std::min(box[a], v[a]);
        box[3 + a] = i == b ? v[a] : std::max(box[3 + a], v[a]);
      }
    }
  });
  std::array<float, 6> box = block_boxes_[0];
  for (std::size_t q = 1; q < (n + block - 1) / block; ++q)
    for (std::size_t a = 0; a < 3; ++a) {
      box[a] = std::min(box[a], block_boxes_[q][a]);
      box[3 + a] = std::max(box[3 + a], block_boxes_[q][3 + a]);
    }
  const std::array<std::int32_t, 3> lo = cell_of(box[0], box[1], box[2]), hi = cell_of(box[3], box[4], box[5]);
  // The padded box: one empty cell on every side, so that every occupied cell's 26 neighbours have
  // buckets of their own and no row's window wraps around the table. (Coordinates are clamped to
  // ±1e8, so each side fits 64 bits, and each product is tested before the next one is formed.)
  const std::uint64_t buckets = std::uint64_t{mask_} + 1;
  std::array<std::uint64_t, 3> side{};
  for (std::size_t a = 0; a < 3; ++a) side[a] = static_cast<std::uint64_t>(std::int64_t{hi[a]} - lo[a] + 3);
  if (side[0] > buckets || side[1] > buckets || side[2] > buckets || side[0] * side[1] > buckets ||
      side[0] * side[1] * side[2] > buckets)
    return;  // the hash
  dense_ = true;
  // The table shrinks to the smallest that holds the padded box: fewer buckets to clear and to
  // sum up in the counting sort, the serial part of the build.
  const std::uint64_t cells = side[0] * side[1] * side[2];
  std::uint64_t fitting = min_buckets;
  while (fitting < cells) fitting *= 2;
  mask_ = static_cast<std::uint32_t>(fitting - 1);
  step_y_ = static_cast<std::uint32_t>(side[0]);
  step_z_ = static_cast<std::uint32_t>(side[0] * side[1]);
  // bucket = (cx − lo_x + 1) + P (cy − lo_y + 1) + Q (cz − lo_z + 1), in the unsigned arithmetic of
  // the hash (B divides 2^32, so the wrap-around changes nothing mod B).
  origin_ = static_cast<std::uint32_t>(1 - lo[0]) + step(1 - lo[1], 1 - lo[2]);
}

void NeighbourGrid::buckets_of(const PointArrays& points, std::size_t begin, std::size_t end, CellCoordsFn coords,
                               std::uint32_t* bucket) const {
  constexpr std::size_t chunk = 256;
  std::array<std::int32_t, chunk> cx, cy, cz;
  std::array<float, chunk> px, py, pz;  // a chunk of points that are not packed, gathered
  for (std::size_t s = begin; s < end; s += chunk) {
    const std::size_t m = std::min(chunk, end - s);
    if (points.packed()) {
      cells_of(points.x + s, points.y + s, points.z + s, m, coords, cx.data(), cy.data(), cz.data());
    } else {
      for (std::size_t q = 0; q < m; ++q) {
        px[q] = points.read(points.x, s + q);
        py[q] = points.read(points.y, s + q);
        pz[q] = points.read(points.z, s + q);
      }
      cells_of(px.data(), py.data(), pz.data(), m, coords, cx.data(), cy.data(), cz.data());
    }
    for (std::size_t q = 0; q < m; ++q) bucket[s + q] = (row(cy[q], cz[q]) + static_cast<std::uint32_t>(cx[q])) & mask_;
  }
}

void NeighbourGrid::build(const PointArrays& points, std::size_t n, float cell, WorkerPool* pool, CellCoordsFn coords,
                          BoundsFn bounds) {
  std::size_t buckets = min_buckets;
  while (buckets < 2 * n) buckets *= 2;
  mask_ = static_cast<std::uint32_t>(buckets - 1);
  for (auto* v : {&order_, &rank_}) fit(*v, n);
  inv_cell_ = 1.0f / cell;
  choose_layout(points, n, pool, bounds);  // (the dense layout may take a smaller table)
  buckets = std::size_t{mask_} + 1;
  // Each particle's bucket is kept in rank_ until its rank overwrites it.
  std::uint32_t* bucket = rank_.data();
  const bool on_threads = pool != nullptr && pool->threads() > 1 && n >= pool->threads() * min_slice;
  if (on_threads && sort_on_threads(points, n, *pool, coords)) return;
  // Pass 1: bucket of every particle (on the threads; done already where sort_on_threads gave up).
  if (!on_threads)
    for_blocks(pool, n, 2048, [&](std::size_t b, std::size_t e) { buckets_of(points, b, e, coords, bucket); });

  start_.assign(buckets + 2, 0);  // one more than the B + 1 read: see pass 3
  // Pass 2: counts, one entry up, and their prefix sum: start_[b + 1] = first slot of bucket b.
  for (std::size_t i = 0; i < n; ++i) ++start_[bucket[i] + 2];
  for (std::size_t b = 2; b <= buckets; ++b) start_[b] += start_[b - 1];
  // Pass 3: stable placement (input order inside a bucket), start_[b + 1] serving as bucket b's
  // cursor: once b is placed it holds where bucket b + 1 begins, so afterwards start_[b] is the
  // first slot of bucket b for every b (start_[0] = 0, start_[B] = n) with no pass to shift it.
  // Each particle's bucket is read before its rank overwrites it.
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t k = start_[bucket[i] + 1]++;
    order_[k] = static_cast<std::uint32_t>(i);
    rank_[i] = k;
  }
  start_[buckets + 1] = static_cast<std::uint32_t>(n);  // (scratch until here; as sort_on_threads leaves it)
}

bool NeighbourGrid::sort_on_threads(const PointArrays& points, std::size_t n, WorkerPool& pool, CellCoordsFn coords) {
  // The same stable counting sort, the same result, in one contiguous slice of the input per
  // thread. A slice counts its particles into a window of its own, only as wide as the buckets it
  // meets; a particle's slot is the first slot of its bucket, plus the bucket's particles of the
  // slices before its own, plus those before it in its slice (input order, as one thread places
  // them). Input kept in sorted order (a free fluid moved into the solver's order each step)
  // gives each slice its own stretch of buckets: every pass then works in its own thread's cache, where
  // the serial sort read the other thread's half of the buckets from the other core.
  const std::size_t buckets = std::size_t{mask_} + 1;
  const std::size_t count = pool.threads();
  fit(slices_, count);
  std::uint32_t* bucket = rank_.data();
  const auto first_of = [&](std::size_t s) { return n * s / count; };
  // 1. Each slice's buckets, their window [lo, hi] and their counts. A window wider than its
  //    share of 2B entries (input in no order, on many threads: every slice meets nearly every
  //    bucket) is not counted: the threads' windows together would cost threads × B entries and
  //    as much work in passes 3 and 4, where the serial sort needs B. Then build() sorts serially
  //    from the buckets found here (the same result).
  const std::size_t widest = std::max<std::size_t>(2 * buckets / count, 1);
  jobs::for_items(&pool, count, [&](std::size_t s, unsigned) {
    SortSlice& slice = slices_[s];
    const std::size_t begin = first_of(s), end = first_of(s + 1);
    buckets_of(points, begin, end, coords, bucket);
    std::uint32_t lo = static_cast<std::uint32_t>(buckets), hi = 0;
    for (std::size_t i = begin; i < end; ++i) {
      lo = std::min(lo, bucket[i]);
      hi = std::max(hi, bucket[i]);
    }
    if (begin == end) lo = hi = 0;  // (no slice is empty from min_slice particles on; kept valid anyway)
    slice.lo = lo;
    slice.counted = std::size_t{hi} - lo + 1 <= widest;
    if (!slice.counted) return;
    fit(slice.cursor, std::size_t{hi} - lo + 1);
    std::fill(slice.cursor.begin(), slice.cursor.end(), 0u);
    for (std::size_t i = begin; i < end; ++i) ++slice.cursor[bucket[i] - lo];
  });
  for (std::size_t s = 0; s < count; ++s)
    if (!slices_[s].counted) return false;
  // 2. The buckets split into one range per thread, each starting halfway between the highest
  //    bucket of the slice before and the lowest of its own (kept ascending): for sorted input a
  //    range's buckets are its own slice's, for input in no order the split is about even.
  fit(ranges_, count + 1);
  ranges_[0] = 0;
  for (std::size_t r = 1; r < count; ++r) {
    const SortSlice& before = slices_[r - 1];
    const std::uint64_t before_hi = before.lo + before.cursor.size() - 1;
    ranges_[r] = std::max(ranges_[r - 1], static_cast<std::uint32_t>((before_hi + slices_[r].lo + 1) / 2));
  }
  ranges_[count] = static_cast<std::uint32_t>(buckets);
  // The window of slice s within buckets [b0, b1), as indices into its cursor array.
  const auto overlap = [&](std::size_t s, std::uint32_t b0, std::uint32_t b1) {
    const SortSlice& slice = slices_[s];
    const std::uint32_t lo = std::max(b0, slice.lo);
    const std::uint32_t hi = std::min(b1, static_cast<std::uint32_t>(slice.lo + slice.cursor.size()));
    return std::array<std::uint32_t, 2>{lo - slice.lo, hi > lo ? hi - slice.lo : lo - slice.lo};
  };
  // 3. How many particles each range holds, then where each range's slots begin.
  fit(range_first_, count + 1);
  jobs::for_items(&pool, count, [&](std::size_t r, unsigned) {
    std::uint32_t total = 0;
    for (std::size_t s = 0; s < count; ++s) {
      const auto [a, b] = overlap(s, ranges_[r], ranges_[r + 1]);
      for (std::uint32_t q = a; q < b; ++q) total += slices_[s].cursor[q];
    }
    range_first_[r + 1] = total;
  });
  range_first_[0] = 0;
  for (std::size_t r = 1; r <= count; ++r) range_first_[r] += range_first_[r - 1];
  // 4. Every bucket's first slot, and each slice's cursor in it (the counts replaced by them).
  fit(start_, buckets + 2);
  jobs::for_items(&pool, count, [&](std::size_t r, unsigned) {
    std::uint32_t next = range_first_[r];
    // Only the buckets some slice's window covers need the slices' cursors; the empty ones around
    // them (the padded box's first and last cells, the table past the box) start where the next
    // particle would.
    std::uint32_t first = ranges_[r + 1], last = ranges_[r];
    for (std::size_t s = 0; s < count; ++s) {
      const auto [a, b] = overlap(s, ranges_[r], ranges_[r + 1]);
      if (a == b) continue;
      first = std::min(first, slices_[s].lo + a);
      last = std::max(last, slices_[s].lo + b);
    }
    if (first >= last) first = last = ranges_[r + 1];
    std::fill(start_.begin() + ranges_[r], start_.begin() + first, next);
    for (std::uint32_t b = first; b < last; ++b) {
      start_[b] = next;
      for (std::size_t s = 0; s < count; ++s) {
        SortSlice& slice = slices_[s];
        if (b < slice.lo || b - slice.lo >= slice.cursor.size()) continue;
        const std::uint32_t here = slice.cursor[b - slice.lo];
        slice.cursor[b - slice.lo] = next;
        next += here;
      }
    }
    std::fill(start_.begin() + last, start_.begin() + ranges_[r + 1], next);
  });
  start_[buckets] = start_[buckets + 1] = static_cast<std::uint32_t>(n);
  // 5. Placement, each slice in input order.
  jobs::for_items(&pool, count, [&](std::size_t s, unsigned) {
    SortSlice& slice = slices_[s];
    for (std::size_t i = first_of(s); i < first_of(s + 1); ++i) {
      const std::uint32_t k = slice.cursor[bucket[i] - slice.lo]++;
      order_[k] = static_cast<std::uint32_t>(i);
      rank_[i] = k;
    }
  });
  return true;
}

inline void NeighbourGrid::add_window(std::uint32_t first, std::uint32_t count, IndexRange* out, std::size_t& n,
                                      std::uint32_t& slots) const {
  // Buckets [first, first + count) mod B: one range, or two where the window wraps around.
  const std::uint32_t buckets = mask_ + 1;
  // Written unconditionally, kept only if non-empty: on a face most rows are empty in a pattern no
  // branch predictor learns (the callers' arrays have room for every window's two ranges).
  auto add = [&](std::uint32_t b0, std::uint32_t b1) {
    const std::uint32_t b = start_[b0], e = start_[b1];
    out[n] = IndexRange{b, e};
    n += static_cast<std::size_t>(b != e);
    slots += e - b;
  };
  if (first + count <= buckets) {
    add(first, first + count);
  } else {
    add(first, buckets);
    add(0, (first + count) & mask_);
  }
}

std::size_t NeighbourGrid::neighbour_ranges(std::int32_t cx, std::int32_t cy, std::int32_t cz,
                                            std::array<IndexRange, max_ranges>& out, std::uint32_t* candidates) const {
  std::size_t count = 0;
  std::uint32_t slots = 0;
  // The nine rows' three-bucket windows, in row order; they lie apart (rows_lie_apart), so the
  // ranges are disjoint as they come. Empty ones are dropped at once: on a face most are empty.
  const std::uint32_t first = row(cy, cz) + static_cast<std::uint32_t>(cx) - 1u;
  for (std::int32_t dz = -1; dz <= 1; ++dz)
    for (std::int32_t dy = -1; dy <= 1; ++dy) add_window((first + step(dy, dz)) & mask_, 3u, out.data(), count, slots);
  if (candidates != nullptr) *candidates = slots;
  return count;
}

std::uint32_t NeighbourGrid::bucket_of_slot(std::uint32_t k) const {
  // The last bucket that begins at or before k (start_ ascends; empty buckets share their start
  // with the next, and upper_bound passes them).
  const auto first = start_.begin(), last = first + static_cast<std::ptrdiff_t>(mask_) + 2;
  return static_cast<std::uint32_t>(std::upper_bound(first, last, k) - first) - 1u;
}

std::size_t NeighbourGrid::forward_ranges_of_bucket(std::uint32_t bucket,
                                                    std::array<IndexRange, max_forward_ranges>& out, IndexRange& own,
                                                    std::uint32_t* candidates) const {
  std::size_t count = 0;
  std::uint32_t slots = 0;
  // The cell at +x is the next bucket: the slots right after the own bucket's, unless the table
  // wraps around there (then it is bucket 0, a range of its own).
  if (bucket < mask_) {
    own = IndexRange{start_[bucket], start_[bucket + 2]};
  } else {
    own = IndexRange{start_[bucket], start_[bucket + 1]};
    add_window(0u, 1u, out.data(), count, slots);
  }
  const std::uint32_t first = bucket - 1u;  // the row's cell at −x
  add_window((first + step(1, 0)) & mask_, 3u, out.data(), count, slots);
  for (std::int32_t dy = -1; dy <= 1; ++dy) add_window((first + step(dy, 1)) & mask_, 3u, out.data(), count, slots);
  if (candidates != nullptr) *candidates = slots;
  return count;
}

}  // namespace xf::fluid
