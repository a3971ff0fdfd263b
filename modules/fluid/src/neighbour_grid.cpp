#include "xf/fluid/neighbour_grid.hpp"

#include <algorithm>
#include <cmath>

#include "xf/fluid/fit.hpp"
#include "xf/fluid/parallel.hpp"

namespace xf::fluid {

namespace {

// Whether any two of the ranges overlap. Bitwise, not short-circuit: the answer is almost always
// "no", and a branch on each pair costs more than the comparisons themselves.
bool any_overlap(const IndexRange* r, std::size_t n) {
  unsigned overlap = 0;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j)
      overlap |= static_cast<unsigned>(r[i].begin < r[j].end) & static_cast<unsigned>(r[j].begin < r[i].end);
  return overlap != 0;
}
}  // namespace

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

void NeighbourGrid::build(const PointArrays& points, std::size_t n, float cell, WorkerPool* pool, CellCoordsFn coords) {
  std::size_t buckets = 64;
  while (buckets < 2 * n) buckets *= 2;
  mask_ = static_cast<std::uint32_t>(buckets - 1);
  start_.assign(buckets + 2, 0);  // one more than the B + 1 read: see pass 3
  for (auto* v : {&order_, &rank_}) fit(*v, n);
  inv_cell_ = 1.0f / cell;

  // Pass 1: bucket of every particle (independent per particle), kept in rank_ until pass 3.
  std::uint32_t* bucket = rank_.data();
  for_blocks(pool, n, 2048, [&](std::size_t b, std::size_t e) {
    constexpr std::size_t chunk = 256;
    std::array<std::int32_t, chunk> cx, cy, cz;
    std::array<float, chunk> px, py, pz;  // a chunk of points that are not packed, gathered
    for (std::size_t s = b; s < e; s += chunk) {
      const std::size_t m = std::min(chunk, e - s);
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
  });
  // Pass 2: counts, one entry up, and their prefix sum: start_[b + 1] = first slot of bucket b.
  for (std::size_t i = 0; i < n; ++i) ++start_[bucket[i] + 2];
  for (std::size_t b = 2; b <= buckets; ++b) start_[b] += start_[b - 1];
  // Pass 3: stable placement (input order inside a bucket), start_[b + 1] serving as bucket b's
  // cursor: once b is placed it holds where bucket b + 1 begins, so afterwards start_[b] is the
  // first slot of bucket b for every b (start_[0] = 0, start_[B] = n) with no pass to shift it
  // (the counting is the serial part of the build). Each particle's bucket is read before its
  // rank overwrites it.
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t k = start_[bucket[i] + 1]++;
    order_[k] = static_cast<std::uint32_t>(i);
    rank_[i] = k;
  }
}

void NeighbourGrid::add_window(std::uint32_t first, std::uint32_t count, std::array<IndexRange, max_ranges>& out,
                               std::size_t& n) const {
  // Buckets [first, first + count) mod B: one range, or two where the window wraps around.
  const std::uint32_t buckets = mask_ + 1;
  // Written unconditionally, kept only if non-empty: on a face most rows are empty in a pattern no
  // branch predictor learns (at most 17 earlier ranges, so the slot is always inside `out`).
  auto add = [&](std::uint32_t b0, std::uint32_t b1) {
    const std::uint32_t b = start_[b0], e = start_[b1];
    out[n] = IndexRange{b, e};
    n += static_cast<std::size_t>(b != e);
  };
  if (first + count <= buckets) {
    add(first, first + count);
  } else {
    add(first, buckets);
    add(0, (first + count) & mask_);
  }
}

std::size_t NeighbourGrid::neighbour_ranges(std::int32_t cx, std::int32_t cy, std::int32_t cz,
                                            std::array<IndexRange, max_ranges>& out, RowsApart* rows) const {
  std::size_t count = 0;
  // The nine rows' three-bucket windows, in row order. Empty ones are dropped at once: on a face
  // most are empty.
  std::array<std::uint32_t, 9> row_hash;
  for (std::int32_t dz = -1, r = 0; dz <= 1; ++dz)
    for (std::int32_t dy = -1; dy <= 1; ++dy, ++r) {
      row_hash[static_cast<std::size_t>(r)] = row(cy + dy, cz + dz);
      add_window((row_hash[static_cast<std::size_t>(r)] + static_cast<std::uint32_t>(cx) - 1u) & mask_, 3u, out, count);
    }
  // A candidate would be visited twice only where two rows hash onto a shared, non-empty bucket,
  // i.e. where two of these slot ranges overlap. The common case: none do. Two windows of three
  // buckets share none when their starts differ by 3 or more (mod B); the difference of two
  // starts is that of the rows' hashes, the same for every cell of the row. Windows apart means
  // ranges apart (the buckets' slots are in bucket order); windows that meet may still give
  // ranges that do not (the shared buckets empty), so then the ranges themselves decide, as
  // without `rows`: the answer, and so the candidate order, is the same either way.
  if (rows != nullptr) {
    if (!rows->known || rows->cy != cy || rows->cz != cz) {
      unsigned meet = 0;
      for (std::size_t i = 0; i < row_hash.size(); ++i)
        for (std::size_t j = i + 1; j < row_hash.size(); ++j) {
          // Within 2 either way, mod B: (a − b + 2) mod B < 5.
          meet |= static_cast<unsigned>(((row_hash[i] - row_hash[j] + 2u) & mask_) < 5u);
        }
      *rows = RowsApart{cy, cz, true, meet == 0};
    }
    if (rows->apart) return count;
  }
  if (!any_overlap(out.data(), count)) return count;
  // Merge overlaps (rows that hash onto shared buckets) so no candidate is visited twice. Insertion
  // sort: at most 18 entries.
  for (std::size_t i = 1; i < count; ++i) {
    const IndexRange r = out[i];
    std::size_t j = i;
    while (j > 0 && out[j - 1].begin > r.begin) {
      out[j] = out[j - 1];
      --j;
    }
    out[j] = r;
  }
  std::size_t merged = 0;
  for (std::size_t i = 1; i < count; ++i) {
    if (out[i].begin <= out[merged].end) {
      out[merged].end = std::max(out[merged].end, out[i].end);
    } else {
      out[++merged] = out[i];
    }
  }
  return merged + 1;
}

}  // namespace xf::fluid
