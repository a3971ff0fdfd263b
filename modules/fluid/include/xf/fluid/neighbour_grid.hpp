#pragma once
// Uniform neighbour grid built by a stable counting sort (no hash-map iteration order anywhere).
// Cells of side h map to buckets so that the three cells of a row are consecutive buckets: a
// particle's 27 cells are at most 9 contiguous ranges of the sorted arrays, the nine rows around a
// cell never share a bucket (checked at compile time), and memory is O(n). Compact particles get a
// dense (z, y, x) layout instead, with no collisions. The sorted order, every range and the
// neighbours' order are functions of the positions alone. Design: docs/design.md, Fluid.
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace xf::jobs {
class WorkerPool;
}  // namespace xf::jobs

namespace xf::fluid {

using jobs::WorkerPool;

struct IndexRange {
  std::uint32_t begin = 0, end = 0;  // [begin, end) in sorted order
};

// Integer cell coordinates of n points, floor(v · inv_cell) clamped to ±limit: NeighbourGrid's
// arithmetic in a compiled copy of the SPH hot loops (the same exact operations, so the same
// integers; 16 points per instruction in the AVX-512 copy instead of one).
using CellCoordsFn = void (*)(const float* x, const float* y, const float* z, std::size_t n, float inv_cell,
                              float limit, std::int32_t* cx, std::int32_t* cy, std::int32_t* cz);

// Where n points' coordinates are: point i's x is the float `stride` bytes times element(i) past
// `x` (likewise y, z), element(i) = index[i], or i without an index. Packed float arrays have
// stride sizeof(float) (or 0) and no index; an array of structures, or a subset of one (a face's
// particles among the world's Particle components), is read where it is.
struct PointArrays {
  const float* x = nullptr;
  const float* y = nullptr;
  const float* z = nullptr;
  std::size_t stride = 0;  // bytes; 0: sizeof(float)
  const std::uint32_t* index = nullptr;

  [[nodiscard]] bool packed() const { return (stride == 0 || stride == sizeof(float)) && index == nullptr; }
  [[nodiscard]] float read(const float* base, std::size_t i) const {
    const std::size_t e = index != nullptr ? index[i] : i;
    return *reinterpret_cast<const float*>(reinterpret_cast<const char*>(base) +
                                           e * (stride == 0 ? sizeof(float) : stride));
  }
};

// The box of n >= 1 points, {min x, min y, min z, max x, max y, max z} (exact: the same in every
// compiled copy).
using BoundsFn = void (*)(const float* x, const float* y, const float* z, std::size_t n, float* box);

class NeighbourGrid {
 public:
  static constexpr std::size_t max_ranges = 18;
  // Fewest particles for which build() looks for the dense layout (a face's solve fits one core's
  // cache and gains nothing from it).
  static constexpr std::size_t min_dense_particles = 4096;

  // Sorts n particles given by coordinate arrays. Positions must be finite (the caller checks).
  // With a pool, the per-particle passes run on its threads, and from min_slice particles per
  // thread the counting sort too (sort_on_threads); the result does not depend on the thread count.
  // `coords` works out the cells (null: cell_of(), one particle at a time).
  // `bounds` finds the box of packed positions (null: one point at a time).
  void build(const PointArrays& points, std::size_t n, float cell, WorkerPool* pool = nullptr,
             CellCoordsFn coords = nullptr, BoundsFn bounds = nullptr);
  // The same for packed float arrays.
  void build(const float* x, const float* y, const float* z, std::size_t n, float cell, WorkerPool* pool = nullptr,
             CellCoordsFn coords = nullptr, BoundsFn bounds = nullptr) {
    build(PointArrays{x, y, z}, n, cell, pool, coords, bounds);
  }
  // Whether build() may lay the cells out densely (the default) or always hashes them (to compare
  // the two: they give the same neighbours in the same order). Takes effect at the next build().
  void allow_dense_layout(bool allowed) { dense_allowed_ = allowed; }
  // Whether the last build() laid the cells out densely.
  [[nodiscard]] bool dense() const { return dense_; }

  [[nodiscard]] std::size_t size() const { return order_.size(); }
  // order()[k] = input index of the particle in sorted slot k.
  [[nodiscard]] const std::vector<std::uint32_t>& order() const { return order_; }
  // rank()[i] = sorted slot of input particle i (the inverse of order()): results are gathered back
  // into the caller's order through it, so each thread writes a contiguous stretch of the output
  // (scattering through order() would have two threads writing the same cache lines).
  [[nodiscard]] const std::vector<std::uint32_t>& rank() const { return rank_; }
  // Integer cell coordinates of a point (of the last build's cell size): floor(v / cell), clamped so
  // that far-away particles (a drop that fell a long way) cannot overflow the integer arithmetic;
  // clamped particles share an edge cell and still pass the distance test. Computed from a
  // particle's coordinates when needed rather than stored per particle (12 bytes each).
  [[nodiscard]] std::array<std::int32_t, 3> cell_of(float x, float y, float z) const {
    return {cell_coord(x), cell_coord(y), cell_coord(z)};
  }
  // cell_of() of n points at once, into three arrays, through `coords` (null: cell_of()).
  void cells_of(const float* x, const float* y, const float* z, std::size_t n, CellCoordsFn coords, std::int32_t* cx,
                std::int32_t* cy, std::int32_t* cz) const;

  // The candidate ranges of the 27 cells around cell (cx, cy, cz), pairwise disjoint, in row
  // order; returns how many. With `candidates`, the number of slots they hold is stored there.
  std::size_t neighbour_ranges(std::int32_t cx, std::int32_t cy, std::int32_t cz,
                               std::array<IndexRange, max_ranges>& out, std::uint32_t* candidates = nullptr) const;

  // The half of the 27 cells that lie ahead of cell (cx, cy, cz) in (z, y, x) order — the cell at
  // +x, the row of three at +y, the nine at +z — as candidate ranges (pairwise disjoint, at most
  // max_forward_ranges), and in `own` the cell's own bucket followed by the +x cell's (the next
  // bucket, so the next slots; where the table wraps around, `own` is the own bucket alone and the
  // +x cell one of the ranges). Of two neighbouring cells exactly one lies ahead of the other, and
  // no two of the 27 cells share a bucket (rows_lie_apart), so a particle that scans these ranges
  // and the slots of `own` after its own meets each of its neighbours from one side only: every
  // pair once (SphSolver). With `candidates`, the number of slots the ranges hold (`own`
  // not counted) is stored there.
  static constexpr std::size_t max_forward_ranges = 9;
  std::size_t forward_ranges(std::int32_t cx, std::int32_t cy, std::int32_t cz,
                             std::array<IndexRange, max_forward_ranges>& out, IndexRange& own,
                             std::uint32_t* candidates = nullptr) const {
    return forward_ranges_of_bucket((row(cy, cz) + static_cast<std::uint32_t>(cx)) & mask_, out, own, candidates);
  }
  // The same for a cell given by its bucket: the windows are a function of the bucket alone (the
  // row hash is linear), so every cell of a bucket has the same ones, and a pass in sorted order
  // (bucket after bucket) works them out once per bucket without the cells' coordinates.
  std::size_t forward_ranges_of_bucket(std::uint32_t bucket, std::array<IndexRange, max_forward_ranges>& out,
                                       IndexRange& own, std::uint32_t* candidates = nullptr) const;
  // The bucket whose slots hold sorted slot k (k < size()), and where a bucket's slots end.
  [[nodiscard]] std::uint32_t bucket_of_slot(std::uint32_t k) const;
  [[nodiscard]] std::uint32_t bucket_end(std::uint32_t bucket) const { return start_[bucket + 1]; }

  // Fewest buckets a grid has: the smallest table for which the nine rows around every cell lie
  // apart (see the top of this file).
  static constexpr std::size_t min_buckets = 128;
  // Whether the windows of the nine rows around any cell are disjoint in a table of `buckets`
  // (a power of two) buckets: every difference (Δy P + Δz Q) mod B is 3 or more either way.
  [[nodiscard]] static constexpr bool rows_lie_apart(std::uint64_t buckets) {
    const auto mask = static_cast<std::uint32_t>(buckets - 1);
    for (std::int32_t dz = -2; dz <= 2; ++dz)
      for (std::int32_t dy = -2; dy <= 2; ++dy)
        if ((dy != 0 || dz != 0) && ((row_offset(dy, dz) + 2u) & mask) < 5u)
          return false;  // within 2 either way, mod B
    return true;
  }

  [[nodiscard]] std::size_t bucket_count() const { return mask_ + 1; }
  [[nodiscard]] std::size_t scratch_bytes() const {
    std::size_t entries =
        start_.capacity() + order_.capacity() + rank_.capacity() + ranges_.capacity() + range_first_.capacity();
    for (const SortSlice& s : slices_) entries += s.cursor.capacity();
    return entries * sizeof(std::uint32_t) + slices_.capacity() * sizeof(SortSlice);
  }
  // Fewest particles per thread for which build() sorts on the threads (fewer: on the caller, as
  // a face's solve always does).
  static constexpr std::size_t min_slice = 2048;

 private:
  static constexpr float coord_limit = 1.0e8f;
  [[nodiscard]] std::int32_t cell_coord(float v) const {
    const float c = __builtin_floorf(v * inv_cell_);
    return static_cast<std::int32_t>(c < -coord_limit ? -coord_limit : (c > coord_limit ? coord_limit : c));
  }
  // Teschner et al. 2003's spatial-hash primes, summed instead of xor-ed: linear, so the nine rows
  // around a cell are a fixed pattern of offsets (rows_lie_apart).
  static constexpr std::uint32_t row_prime_y = 19349663u, row_prime_z = 83492791u;
  // P y + Q z in the 32-bit arithmetic of the hash (wrapping, as unsigned does).
  [[nodiscard]] static constexpr std::uint32_t row_offset(std::int32_t y, std::int32_t z) {
    return static_cast<std::uint32_t>(y) * row_prime_y + static_cast<std::uint32_t>(z) * row_prime_z;
  }
  // The offset between rows (dy, dz) apart in this build's layout: row_offset() for the hash.
  [[nodiscard]] std::uint32_t step(std::int32_t dy, std::int32_t dz) const {
    return static_cast<std::uint32_t>(dy) * step_y_ + static_cast<std::uint32_t>(dz) * step_z_;
  }
  [[nodiscard]] std::uint32_t row(std::int32_t cy, std::int32_t cz) const { return (step(cy, cz) + origin_) & mask_; }
  // The layout of this build: dense where the particles' box fits the table (see the top of this
  // file), else the hash.
  void choose_layout(const PointArrays& points, std::size_t n, WorkerPool* pool, BoundsFn bounds);
  // The buckets of points [begin, end) into bucket[begin, end).
  void buckets_of(const PointArrays& points, std::size_t begin, std::size_t end, CellCoordsFn coords,
                  std::uint32_t* bucket) const;
  // build()'s counting sort on the pool's threads (the same order, ranks and starts). Returns
  // false, with every particle's bucket found, where the input is in too little order for it.
  bool sort_on_threads(const PointArrays& points, std::size_t n, WorkerPool& pool, CellCoordsFn coords);

  // Inline (always): called four to nine times per cell.
  [[gnu::always_inline]] inline void add_window(std::uint32_t first, std::uint32_t count, IndexRange* out,
                                                std::size_t& n, std::uint32_t& slots) const;

  std::uint32_t mask_ = 0;
  // row(cy, cz) = (P cy + Q cz + origin) mod B: the hash's primes, or the dense box's P and Q.
  std::uint32_t step_y_ = row_prime_y, step_z_ = row_prime_z, origin_ = 0;
  bool dense_allowed_ = true, dense_ = false;
  std::vector<std::array<float, 6>> block_boxes_;  // choose_layout()'s partial boxes, one per block
  // sort_on_threads(): per slice of the input its lowest bucket and, for each bucket from there,
  // first its count, then its cursor; the threads' bucket ranges; where each range's slots begin.
  struct SortSlice {
    std::uint32_t lo = 0;
    bool counted = false;  // its window was narrow enough to count into
    std::vector<std::uint32_t> cursor;
  };
  std::vector<SortSlice> slices_;
  std::vector<std::uint32_t> ranges_, range_first_;
  float inv_cell_ = 1.0f;
  std::vector<std::uint32_t>
      start_;  // bucket -> first sorted slot (B + 1 of them; one more entry is the sort's scratch)
  std::vector<std::uint32_t> order_, rank_;  // rank_ holds each particle's bucket while sorting
};

// Every table a grid can have (128 buckets up to 2^31, for SphSolver::max_particles): the nine rows
// around a cell lie apart, so neighbour_ranges() never needs to merge ranges.
constexpr bool rows_lie_apart_in_every_table() {
  for (std::uint64_t buckets = NeighbourGrid::min_buckets; buckets <= (std::uint64_t{1} << 31); buckets *= 2)
    if (!NeighbourGrid::rows_lie_apart(buckets)) return false;
  return true;
}
static_assert(rows_lie_apart_in_every_table(), "the row primes must keep the nine rows around a cell apart");

}  // namespace xf::fluid
