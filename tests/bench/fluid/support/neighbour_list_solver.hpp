#pragma once
// The SPH step by per-particle neighbour lists, for the dam-break benchmark (S1) and the tests that
// compare it with the library's solver: the same physics as xf::fluid::SphSolver (its sort, sorted
// copies, equation of state and results), other bits. Each particle lists its neighbours and sums
// over its own list in SIMD lanes (a dense fluid, ~28 neighbours each); the library finds each pair
// once, which is what a face's few drops want.
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "xf/fluid/sph.hpp"

namespace xf::fluid::bench {

namespace detail {
struct BenchKernels;
struct ScanResult;
struct ForceSums;
}  // namespace detail

class NeighbourListSolver : public SphSolver {
 public:
  // Most neighbours one particle may list (~33 in a bulk at rest spacing h/2, ~270 at h/4;
  // std::length_error beyond): the lists' memory stays bounded whatever the input.
  static constexpr std::uint32_t max_neighbours_per_particle = 1024;

  using SphSolver::SphSolver;
  // As SphSolver::compute, by neighbour lists.
  void compute(const SphParticles& in, const SphForces& out, WorkerPool* pool = nullptr);
  // SphSolver::scratch_bytes and the neighbour lists.
  [[nodiscard]] std::size_t scratch_bytes() const;

 private:
  enum class Why { candidates, neighbours };
  // A block's neighbour lists. On threads each block writes a buffer of its own; when the blocks
  // run one after the other they all append to the first block's, so the buffer's slack is held once.
  struct NeighbourBlock {
    std::vector<std::uint32_t> data;  // capacity; this block's lists end at `used`
    std::size_t used = 0;
    std::uint64_t pairs = 0, candidates = 0;  // of this block's particles
    std::uint32_t overfull = no_particle;     // the sorted particle that broke a limit (it stopped the block)
    Why why = Why::candidates;
  };
  [[nodiscard]] std::vector<std::uint32_t>& lists_of(std::size_t block) {
    return blocks_[shared_lists_ ? 0 : block].data;
  }
  void neighbours_and_density(std::size_t begin, std::size_t end);
  // After the scan of sorted particle k (its list at `list`, found.count entries): padding, list
  // bookkeeping, density and pressure. Returns the list's padded length.
  std::uint32_t finish_density(std::size_t k, const detail::ScanResult& found, std::uint32_t* list,
                               std::size_t list_offset);
  // After the force sums of sorted particle k (`alone`: it has no neighbour, s is zero): its
  // acceleration, into slot `slot` of the block's arrays (forces() stores them).
  using BlockAccelerations = std::array<std::array<float, block_size>, 3>;
  void finish_forces(std::size_t slot, std::size_t k, bool alone, const detail::ForceSums& s,
                     BlockAccelerations& out) const;
  void forces(std::size_t begin, std::size_t end);
  [[noreturn]] void report_neighbours(std::uint32_t sorted) const;

  const detail::BenchKernels* lists_ = nullptr;
  bool shared_lists_ = false;  // this compute()'s blocks run in order on one thread
  // Where each particle's list starts in its block's lists; its padded length is where the next
  // one starts (a particle with no neighbour has an empty list).
  std::vector<std::uint32_t> nb_offset_;
  std::vector<NeighbourBlock> blocks_;
};

}  // namespace xf::fluid::bench
