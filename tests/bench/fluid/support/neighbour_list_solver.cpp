#include "neighbour_list_solver.hpp"

#include <algorithm>
#include <bit>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>

#include "bench_kernels.hpp"
#include "xf/fluid/fit.hpp"

namespace xf::fluid::bench {

void NeighbourListSolver::compute(const SphParticles& in, const SphForces& out, WorkerPool* pool) {
  if (!sort_particles(in, pool)) return;
  const std::size_t n = grid_.size();
  lists_ = &detail::bench_kernels(simd_level());
  fit(nb_offset_, n);
  blocks_.resize((n + block_size - 1) / block_size);
  shared_lists_ = runs_serially(pool, n, block_size);
  // Neighbour lists and density, pressure (one pass: the distance test is shared).
  for_blocks(pool, n, block_size, [&](std::size_t b, std::size_t e) { neighbours_and_density(b, e); });
  for (const NeighbourBlock& blk : blocks_)
    if (blk.overfull != no_particle) {
      if (blk.why == Why::candidates) report_overfull(blk.overfull, Overfull::candidates);
      report_neighbours(blk.overfull);
    }
  // Non-pressure forces and pressure, in sorted order.
  for_blocks(pool, n, block_size, [&](std::size_t b, std::size_t e) { forces(b, e); });
  candidates_ = 0;
  for (const NeighbourBlock& blk : blocks_) {
    pairs_ += blk.pairs;
    candidates_ += blk.candidates;
  }
  write_results(out, pool);
}

void NeighbourListSolver::report_neighbours(std::uint32_t sorted) const {
  throw std::length_error("SphSolver::compute: particle " + std::to_string(grid_.order()[sorted]) + " has more than " +
                          std::to_string(max_neighbours_per_particle) +
                          " neighbours within h = " + std::to_string(kernels_.h) +
                          ": the particles are piled far denser than any rest spacing (no state was changed)");
}

std::size_t NeighbourListSolver::scratch_bytes() const {
  std::size_t bytes = SphSolver::scratch_bytes() + nb_offset_.capacity() * sizeof(std::uint32_t);
  for (const NeighbourBlock& b : blocks_) bytes += b.data.capacity() * sizeof(std::uint32_t);
  return bytes;
}

// The per-particle ends of the two passes, inline in their callers (three call sites each; on a
// face, where a particle has a handful of neighbours, a call per particle would show).
inline std::uint32_t NeighbourListSolver::finish_density(std::size_t k, const detail::ScanResult& found,
                                                         std::uint32_t* list, std::size_t list_offset) {
  constexpr auto lanes = static_cast<std::uint32_t>(fluid::detail::lanes);
  // Padding to a multiple of 8 with the particle itself (contributes exactly 0 to the forces).
  // A particle with no neighbour keeps no list (the force pass skips it).
  const auto self = static_cast<std::uint32_t>(k);
  const std::uint32_t padded = found.count == 1 ? 0u : (found.count + lanes - 1) / lanes * lanes;
  // One fixed-size fill (the list has a group of room past its end) instead of a short loop: a
  // fixed count the compiler writes as one broadcast and whole-register stores (a copy from an
  // array on the stack waited on the array's element-wise stores).
  std::uint32_t* pad = list + found.count;
  for (std::size_t e = 0; e < fluid::detail::lanes; ++e) pad[e] = self;
  nb_offset_[k] = static_cast<std::uint32_t>(list_offset);
  equation_of_state(k, found.poly6_sum);
  return padded;
}

inline void NeighbourListSolver::finish_forces(std::size_t slot, std::size_t k, bool alone, const detail::ForceSums& s,
                                               BlockAccelerations& out) const {
  if (alone) {
    for (std::size_t c = 0; c < 3; ++c) out[c][slot] = 0.0f + params_.gravity[c];
    return;
  }
  const float inv_rhoi = records_[k].inv_rho;
  // a_i = f_i / ρ_i with the kernel constants folded back in (scales_):
  //   pressure  −(m/2) Σ (...) ∇W_spiky = +(m/2) spiky_grad Σ (...)(h−r)²/r (x_i − x_j)
  //   viscosity μ m visc_lap Σ (v_j − v_i)/ρ_j (h − r)
  //   cohesion  −γ m 2ρ0 C Σ C(r)/(ρ_i+ρ_j) r̂   (Akinci's force over m_i)
  const float ps = scales_.pressure * inv_rhoi;
  const float vs = scales_.viscosity * inv_rhoi;
  const float cs = scales_.cohesion;
  float a[3];
  for (int c = 0; c < 3; ++c) a[c] = ps * s.p[c] + vs * s.v[c] + cs * s.c[c];
  finish_acceleration(a);
  for (std::size_t c = 0; c < 3; ++c) out[c][slot] = a[c];
}

void NeighbourListSolver::neighbours_and_density(std::size_t begin, std::size_t end) {
  constexpr auto lanes = static_cast<std::uint32_t>(fluid::detail::lanes);
  const float h2 = kernels_.h2;
  // The block's fill level is kept in a local and stored once at the end: neighbouring blocks'
  // bookkeeping shares cache lines, and two threads updating it per particle would fight over them.
  NeighbourBlock& blk = blocks_[begin / block_size];
  std::vector<std::uint32_t>& data = lists_of(begin / block_size);
  // Shared lists: this block's follow the previous block's (the blocks run in order).
  std::size_t used = shared_lists_ && begin > 0 ? blocks_[begin / block_size - 1].used : 0;
  std::uint64_t pairs = 0, examined = 0;

  std::array<IndexRange, NeighbourGrid::max_ranges> ranges{};
  std::size_t range_count = 0;
  std::uint32_t candidates = 0;
  // List capacity for `particles` particles of the current cell: each needs room for every
  // candidate plus one group of overshoot, then the padding.
  auto reserve = [&](std::size_t particles) {
    // Grown by an eighth, not doubled (vector's own growth): the lists are a large part of the
    // working set, which counts in the memory per particle, and they stop growing after warm-up.
    if (const std::size_t need = used + particles * (candidates + 3 * lanes); need > data.size()) {
      // List offsets are 32-bit: particles piled into a few cells (every pair a neighbour) could
      // need more entries than that long before a solve runs out of particles.
      if (need > std::numeric_limits<std::uint32_t>::max() - need / 8)
        throw std::length_error("SphSolver::compute: neighbour lists of more than 2^32 entries (" +
                                std::to_string(need) + "): the particles are packed far denser than the rest spacing");
      data.reserve(need + need / 8);
      data.resize(need + need / 8);
    }
  };
  const auto position = [&](std::size_t k) { return std::array<float, 3>{x_[k], y_[k], z_[k]}; };
  // A particle over a limit stops the block (compute() reports it on the caller's thread).
  blk.overfull = no_particle;
  const auto stop = [&](std::size_t k, Why why) {
    blk.overfull = static_cast<std::uint32_t>(k);
    blk.why = why;
  };

  // The block's cells, worked out once per particle.
  std::array<std::int32_t, block_size> cx, cy, cz;
  const std::size_t count = end - begin;
  grid_.cells_of(x_.data() + begin, y_.data() + begin, z_.data() + begin, count, cell_coords(), cx.data(), cy.data(),
                 cz.data());
  // Bit c of `same` (word c / 64): block particle c lies in the cell of particle c − 1. Particles of
  // one cell are consecutive in sorted order and share the 27-cell ranges; on a face most cells
  // hold one or two, and comparing cells particle by particle in the loop below was a branch the
  // predictor kept missing. A spare word of zeros past the block: a run's cell_batch − 1 bits are
  // read across a word boundary anywhere.
  static_assert(detail::cell_batch >= 1 && detail::cell_batch <= 64);
  std::array<std::uint64_t, block_size / 64 + 2> same{};
  // (Without a branch per particle: `&&` here compiled to three, mispredicted on a face.)
  for (std::size_t q = 1; q < count; ++q) {
    const std::int32_t differ = (cx[q] ^ cx[q - 1]) | (cy[q] ^ cy[q - 1]) | (cz[q] ^ cz[q - 1]);
    same[q / 64] |= static_cast<std::uint64_t>(differ == 0) << (q % 64);
  }
  // How many of the particles right after c share its cell (at most cell_batch − 1).
  const auto following = [&](std::size_t c) {
    const std::size_t q = c + 1, w = q / 64, shift = q % 64;
    std::uint64_t bits = same[w] >> shift;
    if (shift != 0) bits |= same[w + 1] << (64 - shift);
    return static_cast<std::size_t>(std::countr_one(bits & ((std::uint64_t{1} << (detail::cell_batch - 1)) - 1)));
  };

  for (std::size_t k = begin; k < end;) {
    const std::size_t c = k - begin;
    if (((same[c / 64] >> (c % 64)) & 1u) == 0) {  // a new cell: its ranges
      range_count = grid_.neighbour_ranges(cx[c], cy[c], cz[c], ranges, &candidates);
      if (candidates > max_candidates_per_particle) {  // piled particles: reported by compute()
        stop(k, Why::candidates);
        break;
      }
    }
    // Each list holds the neighbours (r < h, the particle itself included) in candidate order; the
    // scan also sums the density terms of the same test.
    if (candidates == 1) {
      // A particle alone in its 27 cells (a lone drop on a face) is its own only candidate: the
      // scan's answer is known — itself, and its own (h² − 0)³ in the sum, computed as the scan
      // computes it (the other lanes add exact zeros), so skipping the call changes no bit.
      reserve(1);
      used += finish_density(k, detail::ScanResult{1u, h2 * h2 * h2}, data.data() + used, used);
      examined += 1;
      ++k;
      continue;
    }
    const std::size_t batch = lists_->scan_cell != nullptr ? 1 + following(c) : 1;
    if (batch > 1) {
      // The cell's particles together (the AVX-512 copy runs them side by side). Particle q's list
      // is written at its own room and then moved down to follow the previous one's padded end.
      reserve(batch);
      const std::size_t room = candidates + 3 * lanes;
      std::array<std::array<float, 3>, detail::cell_batch> xyz{};
      std::array<const float*, detail::cell_batch> xyz_of{};
      std::array<std::uint32_t*, detail::cell_batch> lists{};
      for (std::size_t q = 0; q < batch; ++q) {
        xyz[q] = position(k + q);
        xyz_of[q] = xyz[q].data();
        lists[q] = data.data() + used + q * room;
      }
      std::array<detail::ScanResult, detail::cell_batch> found{};
      lists_->scan_cell(x_.data(), y_.data(), z_.data(), ranges.data(), range_count, xyz_of.data(), batch, h2,
                        lists.data(), found.data());
      for (std::size_t q = 0; q < batch; ++q) {
        std::uint32_t* to = data.data() + used;
        // Forward, a group at a time (the source lies above the destination, and both have a
        // group of room past the entries).
        if (to != lists[q])
          for (std::uint32_t e = 0; e < found[q].count; e += 2 * lanes)  // two groups per copy
            std::memcpy(to + e, lists[q] + e, 2 * lanes * sizeof(std::uint32_t));
        if (found[q].count - 1 > max_neighbours_per_particle) {
          stop(k + q, Why::neighbours);
          break;
        }
        used += finish_density(k + q, found[q], to, used);
        pairs += found[q].count - 1;
      }
      if (blk.overfull != no_particle) break;
      examined += batch * candidates;
      k += batch;
      continue;
    }
    reserve(1);
    std::uint32_t* list = data.data() + used;
    const detail::ScanResult found =
        lists_->scan(x_.data(), y_.data(), z_.data(), ranges.data(), range_count, x_[k], y_[k], z_[k], h2, list);
    if (found.count - 1 > max_neighbours_per_particle) {
      stop(k, Why::neighbours);
      break;
    }
    used += finish_density(k, found, list, used);
    pairs += found.count - 1;
    examined += candidates;
    ++k;
  }
  blk.used = used;
  blk.pairs = pairs;
  blk.candidates = examined;
}

void NeighbourListSolver::forces(std::size_t begin, std::size_t end) {
  if (end - begin > block_size)  // (compute() hands out blocks of block_size: the buffer below)
    throw std::logic_error("NeighbourListSolver::forces: a block of more than block_size particles");
  const detail::ForceInputs in{
      records_.data(),         rho_.data(), p_.data(), kernels_.h, kernels_.h2 * kernels_.h2 * kernels_.h2 / 64.0f,
      params_.cohesion != 0.0f};
  const NeighbourBlock& blk = blocks_[begin / block_size];
  const std::uint32_t* data = lists_of(begin / block_size).data();
  // A block's lists follow each other, so a list's padded length is where the next one starts
  // (the block's fill level after its last particle); a particle with no neighbour has none.
  const auto padded = [&](std::size_t k) {
    return (k + 1 < end ? nb_offset_[k + 1] : static_cast<std::uint32_t>(blk.used)) - nb_offset_[k];
  };
  const auto list = [&](std::size_t k) { return data + nb_offset_[k]; };
  // The block's accelerations are collected here and stored at the end, in one burst per axis
  // (stores amid the sums' loads waited in the store queue).
  BlockAccelerations acc;
  const auto finish = [&](std::size_t k, bool alone, const detail::ForceSums& s) {
    finish_forces(k - begin, k, alone, s, acc);
  };
  // Each particle's sums go through whichever kernel fits (all give it the bits of its own
  // force_sums call): a particle alone in its sphere (its sums would be exactly +0: its own list
  // entry contributes 0) skips them; where the copy has them, a short list (one group whose last
  // four entries are the particle itself: a drop of a few on a face) waits for three more, and any
  // other list for one more (force_sums_quad, force_sums_pair).
  constexpr std::uint32_t none = std::numeric_limits<std::uint32_t>::max();
  std::array<std::uint32_t, 4> quad{};
  std::size_t quads = 0;
  std::uint32_t waiting = none;  // a particle waiting for a partner in force_sums_pair
  const auto single_or_pair = [&](std::uint32_t k) {
    if (lists_->force_sums_pair == nullptr) {
      finish(k, false, lists_->force_sums(in, k, list(k), padded(k)));
    } else if (waiting == none) {
      waiting = k;
    } else {
      detail::ForceSums s[2];
      lists_->force_sums_pair(in, waiting, list(waiting), padded(waiting), k, list(k), padded(k), s);
      finish(waiting, false, s[0]);
      finish(k, false, s[1]);
      waiting = none;
    }
  };
  const auto is_short = [&](std::size_t k, std::uint32_t n) {
    const std::uint32_t* l = list(k);
    return n == fluid::detail::lanes && l[4] == k && l[5] == k && l[6] == k && l[7] == k;
  };
  for (std::size_t k = begin; k < end; ++k) {
    const std::uint32_t n_k = padded(k);
    const auto i = static_cast<std::uint32_t>(k);
    if (n_k == 0) {
      finish(k, true, detail::ForceSums{});
    } else if (lists_->force_sums_quad != nullptr && is_short(k, n_k)) {
      quad[quads++] = i;
      if (quads == quad.size()) {
        const std::array<const std::uint32_t*, 4> lists{list(quad[0]), list(quad[1]), list(quad[2]), list(quad[3])};
        detail::ForceSums s[4];
        lists_->force_sums_quad(in, quad.data(), lists.data(), s);
        for (std::size_t q = 0; q < quad.size(); ++q) finish(quad[q], false, s[q]);
        quads = 0;
      }
    } else {
      single_or_pair(i);
    }
  }
  for (std::size_t q = 0; q < quads; ++q) single_or_pair(quad[q]);  // the last few short ones
  if (waiting != none) finish(waiting, false, lists_->force_sums(in, waiting, list(waiting), padded(waiting)));
  // The scan's coordinate arrays are free now (the sums read records_): the accelerations go there.
  float* to[3] = {x_.data(), y_.data(), z_.data()};
  for (std::size_t c = 0; c < 3; ++c) std::copy(acc[c].begin(), acc[c].begin() + (end - begin), to[c] + begin);
}

}  // namespace xf::fluid::bench
