#include "xf/fluid/neighbour_grid.hpp"

#include <algorithm>
#include <cmath>

namespace xf::fluid {

namespace {
// Cell coordinate, clamped so that far-away particles (a drop that fell a long way) cannot overflow
// the integer arithmetic; clamped particles share an edge cell and still pass the distance test.
std::int32_t cell_coord(float v, float inv_cell) {
  const float c = std::floor(v * inv_cell);
  constexpr float limit = 1.0e8f;
  return static_cast<std::int32_t>(std::clamp(c, -limit, limit));
}
}  // namespace

void NeighbourGrid::build(const float* x, const float* y, const float* z, std::size_t n, float cell) {
  std::size_t buckets = 64;
  while (buckets < 2 * n) buckets *= 2;
  mask_ = static_cast<std::uint32_t>(buckets - 1);
  start_.assign(buckets + 1, 0);
  bucket_.resize(n);
  order_.resize(n);
  cx_.resize(n);
  cy_.resize(n);
  cz_.resize(n);

  const float inv_cell = 1.0f / cell;
  rank_.resize(n);
  // Pass 1: cell and bucket per particle, counted (the cell kept in input order for now).
  for (std::size_t i = 0; i < n; ++i) {
    const std::int32_t ix = cell_coord(x[i], inv_cell);
    const std::int32_t iy = cell_coord(y[i], inv_cell);
    const std::int32_t iz = cell_coord(z[i], inv_cell);
    const std::uint32_t b = (row(iy, iz) + static_cast<std::uint32_t>(ix)) & mask_;
    bucket_[i] = b;
    cx_[i] = ix;
    cy_[i] = iy;
    cz_[i] = iz;
    ++start_[b + 1];
  }
  // Pass 2: prefix sum -> first slot of each bucket.
  for (std::size_t b = 0; b < buckets; ++b) start_[b + 1] += start_[b];
  // Pass 3: stable placement (input order inside a bucket).
  cursor_.assign(start_.begin(), start_.end() - 1);
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t k = cursor_[bucket_[i]]++;
    order_[k] = static_cast<std::uint32_t>(i);
    rank_[i] = k;
  }
  // Cells into sorted order (bucket_ is free again: reused as the staging copy).
  for (auto* c : {&cx_, &cy_, &cz_}) {
    std::vector<std::int32_t>& v = *c;
    for (std::size_t k = 0; k < n; ++k) bucket_[k] = static_cast<std::uint32_t>(v[order_[k]]);
    for (std::size_t k = 0; k < n; ++k) v[k] = static_cast<std::int32_t>(bucket_[k]);
  }
}

std::size_t NeighbourGrid::neighbour_ranges(std::int32_t cx, std::int32_t cy, std::int32_t cz,
                                            std::array<IndexRange, max_ranges>& out) const {
  const std::uint32_t buckets = mask_ + 1;
  std::size_t count = 0;
  auto add = [&](std::uint32_t first_bucket, std::uint32_t end_bucket) {  // [first, end) buckets, no wrap
    const std::uint32_t b = start_[first_bucket], e = start_[end_bucket];
    if (b != e) out[count++] = IndexRange{b, e};
  };
  // The nine rows' three-bucket windows, in row order (a window that wraps around the end of the
  // table is two ranges). Empty ones are dropped at once: on a face most are empty.
  for (std::int32_t dz = -1; dz <= 1; ++dz)
    for (std::int32_t dy = -1; dy <= 1; ++dy) {
      const std::uint32_t f = (row(cy + dy, cz + dz) + static_cast<std::uint32_t>(cx) - 1u) & mask_;
      if (f + 3u <= buckets) {
        add(f, f + 3u);
      } else {
        add(f, buckets);
        add(0, (f + 3u) & mask_);
      }
    }
  // A candidate would be visited twice only where two rows hash onto a shared, non-empty bucket,
  // i.e. where two of these slot ranges overlap. The common case: none do.
  // Bitwise, not short-circuit: the answer is almost always "no", and branches on each pair cost
  // more than the comparisons themselves.
  unsigned overlap = 0;
  for (std::size_t i = 0; i < count; ++i)
    for (std::size_t j = i + 1; j < count; ++j)
      overlap |= static_cast<unsigned>(out[i].begin < out[j].end) & static_cast<unsigned>(out[j].begin < out[i].end);
  if (overlap == 0) return count;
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
