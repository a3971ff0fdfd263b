#include "xf/fluid/sph.hpp"

#include "simd_kernels.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include "xf/fluid/fit.hpp"

namespace xf::fluid {

float mass_for_spacing(float rest_density, float spacing) { return rest_density * spacing * spacing * spacing; }

float mass_for_lattice(float rest_density, float spacing, float support_radius) {
  const Kernels k = Kernels::make(support_radius);
  const int reach = static_cast<int>(std::ceil(support_radius / spacing));
  double sum = 0.0;
  for (int a = -reach; a <= reach; ++a)
    for (int b = -reach; b <= reach; ++b)
      for (int c = -reach; c <= reach; ++c) {
        const double r2 = (double(a) * a + double(b) * b + double(c) * c) * double(spacing) * spacing;
        sum += k.poly6_w(static_cast<float>(r2));
      }
  return static_cast<float>(rest_density / sum);
}

float stable_substep(const SphParams& p, float max_speed) {
  const float h = p.support_radius;
  const float c = std::sqrt(std::max(p.stiffness, 0.0f));
  float dt = 0.4f * h / std::max(c + std::max(max_speed, 0.0f), 1e-6f);
  if (p.viscosity > 0.0f) dt = std::min(dt, 0.125f * h * h * p.rest_density / p.viscosity);
  if (p.max_acceleration > 0.0f) dt = std::min(dt, 0.25f * std::sqrt(h / p.max_acceleration));
  return dt;
}

SphSolver::SphSolver(const SphParams& params) {
  set_params(params);
  set_simd(SimdLevel::best);
}

void SphSolver::set_params(const SphParams& params) {
  params_ = params;
  kernels_ = Kernels::make(params.support_radius);
}

namespace detail {
const SimdKernels& widest_kernels() {
  if (const SimdKernels* wide = avx512_kernels()) return *wide;
  if (const SimdKernels* avx2 = avx2_kernels()) return *avx2;
  return baseline_kernels();
}
}  // namespace detail

void SphSolver::set_simd(SimdLevel level) {
  const detail::SimdKernels* wide = detail::avx512_kernels();
  const detail::SimdKernels* avx2 = detail::avx2_kernels();
  simd_ = &detail::baseline_kernels();
  if (level == SimdLevel::baseline) return;
  if (avx2 != nullptr) simd_ = avx2;
  if (level != SimdLevel::avx2 && wide != nullptr) simd_ = wide;
}

const char* SphSolver::simd_name() const { return simd_->name; }

void SphSolver::report_overfull(std::uint32_t sorted, Overfull what) const {
  const std::string h = std::to_string(kernels_.h);
  const std::string limit =
      what == Overfull::candidates ? "more than " + std::to_string(max_candidates_per_particle) +
                                         " particles in the cells of side h = " + h + " around it"
      : what == Overfull::neighbours
          ? "more than " + std::to_string(max_neighbours_per_particle) + " neighbours within h = " + h
          : "more than " + std::to_string(max_pairs_per_particle) + " neighbours within h = " + h + " ahead of it";
  throw std::length_error("SphSolver::compute: particle " + std::to_string(grid_.order()[sorted]) + " has " + limit +
                          ": the particles are piled far denser than any rest spacing (no state was changed)");
}

void SphSolver::compute(const SphParticles& in, const SphForces& out, WorkerPool* pool) {
  const std::size_t n = in.n;
  pairs_ = candidates_ = 0;
  if (n == 0) {
    grid_.build(in.positions(), 0, kernels_.h);  // an empty grid: grid() and result() describe this call
    return;
  }
  // Sorted slots are 32-bit (the scan does its lane arithmetic in int32): far beyond any cap.
  if (n > max_particles)
    throw std::length_error("SphSolver::compute: " + std::to_string(n) + " particles, more than the " +
                            std::to_string(max_particles) + " one solve can index");

  // --- 1. neighbours: counting sort, then copy into sorted order so that every neighbour loop
  //        below walks memory that is grouped by cell.
  grid_.build(in.positions(), n, kernels_.h, pool, simd_->cell_coords, simd_->bounds);
  // Eight readable floats past the end: the candidate loop reads whole groups of eight (the
  // slots past n are never written, so they keep the zeros a first resize gives them).
  for (auto* v : {&x_, &y_, &z_}) fit(*v, n + detail::lanes);
  for (auto* v : {&rho_, &p_}) fit(*v, n);
  fit(records_, n);
  const bool lists = method_ == SphMethod::neighbour_lists;
  if (lists) {
    fit(nb_offset_, n);
    blocks_.resize((n + block_size - 1) / block_size);
    shared_lists_ = runs_serially(pool, n, block_size);
  }
  const std::uint32_t* order = grid_.order().data();
  // read(base, i): the value of input particle i in the array at `base` (positions and velocities
  // share one layout); packed arrays are indexed directly, the hot case of a free-fluid solve.
  const auto copy_sorted = [&](auto read) {
    for_blocks(pool, n, block_size, [&](std::size_t b, std::size_t e) {
      for (std::size_t k = b; k < e; ++k) {
        const std::uint32_t i = order[k];
        detail::ForceRecord& rec = records_[k];
        rec.x = read(in.x, i);
        rec.y = read(in.y, i);
        rec.z = read(in.z, i);
        rec.vx = read(in.vx, i);
        rec.vy = read(in.vy, i);
        rec.vz = read(in.vz, i);
        x_[k] = rec.x;
        y_[k] = rec.y;
        z_[k] = rec.z;
      }
    });
  };
  if (const PointArrays layout = in.positions(); layout.packed())
    copy_sorted([](const float* base, std::uint32_t i) { return base[i]; });
  else
    copy_sorted([&layout](const float* base, std::uint32_t i) { return layout.read(base, i); });

  density_ = {params_.particle_mass * kernels_.poly6, params_.stiffness, params_.rest_density,
              params_.clamp_negative_pressure};
  const float m = params_.particle_mass;
  scales_.pressure = 0.5f * m * kernels_.spiky_grad;
  scales_.viscosity = params_.viscosity * m * kernels_.visc_lap;
  scales_.cohesion = -params_.cohesion * m * 2.0f * params_.rest_density * kernels_.cohesion;
  if (lists) {
    // --- 1+2. neighbour lists and density, pressure (one pass: the distance test is shared).
    for_blocks(pool, n, block_size, [&](std::size_t b, std::size_t e) { neighbours_and_density(b, e); });
    for (const NeighbourBlock& blk : blocks_)
      if (blk.overfull != no_particle) report_overfull(blk.overfull, blk.why);
    // --- 3+4. non-pressure forces and pressure, in sorted order ...
    for_blocks(pool, n, block_size, [&](std::size_t b, std::size_t e) { forces(b, e); });
    candidates_ = 0;
    for (const NeighbourBlock& blk : blocks_) {
      pairs_ += blk.pairs;
      candidates_ += blk.candidates;
    }
  } else {
    compute_pairs(pool);  // --- 1–4 pair by pair
  }

  // ... gathered back into the caller's order (contiguous writes per thread), where the caller
  // gave arrays for them (otherwise result() reads them where they are).
  if (out.ax != nullptr && out.ay != nullptr && out.az != nullptr) {
    const std::uint32_t* rank = grid_.rank().data();
    const float *ax_sorted = x_.data(), *ay_sorted = y_.data(), *az_sorted = z_.data();  // see sph.hpp
    for_blocks(pool, n, 1024, [&](std::size_t b, std::size_t e) {
      for (std::size_t i = b; i < e; ++i) {
        const std::uint32_t k = rank[i];
        out.ax[i] = ax_sorted[k];
        out.ay[i] = ay_sorted[k];
        out.az[i] = az_sorted[k];
        if (out.density != nullptr) out.density[i] = rho_[k];
        if (out.pressure != nullptr) out.pressure[i] = p_[k];
      }
    });
  }
}

// The per-particle ends of the two passes, inline in their callers (three call sites each; on a
// face, where a particle has a handful of neighbours, a call per particle would show).
inline std::uint32_t SphSolver::finish_density(std::size_t k, const detail::ScanResult& found, std::uint32_t* list,
                                               std::size_t list_offset) {
  constexpr auto lanes = static_cast<std::uint32_t>(detail::lanes);
  // Padding to a multiple of 8 with the particle itself (contributes exactly 0 to the forces).
  // A particle with no neighbour keeps no list (the force pass skips it).
  const auto self = static_cast<std::uint32_t>(k);
  const std::uint32_t padded = found.count == 1 ? 0u : (found.count + lanes - 1) / lanes * lanes;
  // One fixed-size fill (the list has a group of room past its end) instead of a short loop: a
  // fixed count the compiler writes as one broadcast and whole-register stores (a copy from an
  // array on the stack waited on the array's element-wise stores).
  std::uint32_t* pad = list + found.count;
  for (std::size_t e = 0; e < detail::lanes; ++e) pad[e] = self;
  nb_offset_[k] = static_cast<std::uint32_t>(list_offset);
  equation_of_state(k, found.poly6_sum);
  return padded;
}

inline void SphSolver::equation_of_state(std::size_t k, float poly6_sum) {
  // ρ_i = m Σ_j W_poly6(r_ij), the particle's own W(0) among the terms.
  const float rho = density_.mass_poly6 * poly6_sum;
  float p = density_.stiffness * (rho - density_.rest_density);
  if (density_.clamp) p = std::max(p, 0.0f);
  rho_[k] = rho;
  p_[k] = p;
  const float inv_rho = 1.0f / rho;
  records_[k].inv_rho = inv_rho;
  records_[k].p_over_rho = p * inv_rho;
}

inline void SphSolver::finish_forces(std::size_t slot, std::size_t k, bool alone, const detail::ForceSums& s,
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

inline void SphSolver::finish_acceleration(float a[3]) const {
  const float a_max = params_.max_acceleration;
  if (a_max > 0.0f) {
    const float a2 = a[0] * a[0] + a[1] * a[1] + a[2] * a[2];
    if (a2 > a_max * a_max) {
      const float scale = a_max / std::sqrt(a2);
      for (int c = 0; c < 3; ++c) a[c] *= scale;
    }
  }
  for (int c = 0; c < 3; ++c) a[c] = a[c] + params_.gravity[static_cast<std::size_t>(c)];
}

void SphSolver::neighbours_and_density(std::size_t begin, std::size_t end) {
  constexpr auto lanes = static_cast<std::uint32_t>(detail::lanes);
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
  const auto stop = [&](std::size_t k, Overfull why) {
    blk.overfull = static_cast<std::uint32_t>(k);
    blk.why = why;
  };

  // The block's cells, worked out once per particle.
  std::array<std::int32_t, block_size> cx, cy, cz;
  const std::size_t count = end - begin;
  grid_.cells_of(x_.data() + begin, y_.data() + begin, z_.data() + begin, count, simd_->cell_coords, cx.data(),
                 cy.data(), cz.data());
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
        stop(k, Overfull::candidates);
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
    const std::size_t batch = simd_->scan_cell != nullptr ? 1 + following(c) : 1;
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
      simd_->scan_cell(x_.data(), y_.data(), z_.data(), ranges.data(), range_count, xyz_of.data(), batch, h2,
                       lists.data(), found.data());
      for (std::size_t q = 0; q < batch; ++q) {
        std::uint32_t* to = data.data() + used;
        // Forward, a group at a time (the source lies above the destination, and both have a
        // group of room past the entries).
        if (to != lists[q])
          for (std::uint32_t e = 0; e < found[q].count; e += 2 * lanes)  // two groups per copy
            std::memcpy(to + e, lists[q] + e, 2 * lanes * sizeof(std::uint32_t));
        if (found[q].count - 1 > max_neighbours_per_particle) {
          stop(k + q, Overfull::neighbours);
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
        simd_->scan(x_.data(), y_.data(), z_.data(), ranges.data(), range_count, x_[k], y_[k], z_[k], h2, list);
    if (found.count - 1 > max_neighbours_per_particle) {
      stop(k, Overfull::neighbours);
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

void SphSolver::forces(std::size_t begin, std::size_t end) {
  if (end - begin > block_size)  // (compute() hands out blocks of block_size: the buffer below)
    throw std::logic_error("SphSolver::forces: a block of more than block_size particles");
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
    if (simd_->force_sums_pair == nullptr) {
      finish(k, false, simd_->force_sums(in, k, list(k), padded(k)));
    } else if (waiting == none) {
      waiting = k;
    } else {
      detail::ForceSums s[2];
      simd_->force_sums_pair(in, waiting, list(waiting), padded(waiting), k, list(k), padded(k), s);
      finish(waiting, false, s[0]);
      finish(k, false, s[1]);
      waiting = none;
    }
  };
  const auto is_short = [&](std::size_t k, std::uint32_t n) {
    const std::uint32_t* l = list(k);
    return n == detail::lanes && l[4] == k && l[5] == k && l[6] == k && l[7] == k;
  };
  for (std::size_t k = begin; k < end; ++k) {
    const std::uint32_t n_k = padded(k);
    const auto i = static_cast<std::uint32_t>(k);
    if (n_k == 0) {
      finish(k, true, detail::ForceSums{});
    } else if (simd_->force_sums_quad != nullptr && is_short(k, n_k)) {
      quad[quads++] = i;
      if (quads == quad.size()) {
        const std::array<const std::uint32_t*, 4> lists{list(quad[0]), list(quad[1]), list(quad[2]), list(quad[3])};
        detail::ForceSums s[4];
        simd_->force_sums_quad(in, quad.data(), lists.data(), s);
        for (std::size_t q = 0; q < quad.size(); ++q) finish(quad[q], false, s[q]);
        quads = 0;
      }
    } else {
      single_or_pair(i);
    }
  }
  for (std::size_t q = 0; q < quads; ++q) single_or_pair(quad[q]);  // the last few short ones
  if (waiting != none) finish(waiting, false, simd_->force_sums(in, waiting, list(waiting), padded(waiting)));
  // The scan's coordinate arrays are free now (the sums read records_): the accelerations go there.
  float* to[3] = {x_.data(), y_.data(), z_.data()};
  for (std::size_t c = 0; c < 3; ++c) std::copy(acc[c].begin(), acc[c].begin() + (end - begin), to[c] + begin);
}

void SphSolver::find_pairs(std::size_t begin, std::size_t end, PairBlock& out) {
  constexpr std::size_t lanes = detail::lanes;
  const float h2 = kernels_.h2;
  std::size_t used = 0;
  std::uint64_t examined = 0;
  // Room for `need` pairs, each array grown by an eighth (like the neighbour lists): the pair
  // buffers stop growing once the faces are full.
  // (Bounded: each particle keeps at most max_pairs_per_particle pairs, and asks for room for its
  // candidates, at most every particle, besides.)
  auto reserve = [&](std::size_t need) {
    if (need <= out.i.size()) return;
    const std::size_t room = need + need / 8;
    // (reserve first: resize alone would at least double the capacity)
    for (auto* v : {&out.i, &out.j}) {
      v->reserve(room);
      v->resize(room);
    }
    out.fx.reserve(room);  // fy, fz only where the forces are kept (see compute_pairs)
    out.fx.resize(room);
  };
  // A particle over a limit stops the block (compute_pairs reports it on the caller's thread).
  out.overfull = no_particle;
  const auto stop = [&](std::uint32_t sorted, Overfull why) {
    out.overfull = sorted;
    out.why = why;
    out.used = used;
    out.candidates = examined;
  };
  // The ranges ahead of a bucket (its later slots are the kernel's own first range).
  std::array<IndexRange, NeighbourGrid::max_forward_ranges> ranges{};
  std::size_t range_count = 0;
  std::uint32_t ahead = 0;  // the slots of `ranges`
  IndexRange own{};
  // Bucket by bucket (the sorted order): a bucket's cells all have the same ranges ahead.
  std::uint32_t bucket = begin < end ? grid_.bucket_of_slot(static_cast<std::uint32_t>(begin)) : 0u;
  for (std::size_t k = begin; k < end;) {
    while (grid_.bucket_end(bucket) <= k) ++bucket;  // past the empty ones
    range_count = grid_.forward_ranges_of_bucket(bucket, ranges, own, &ahead);
    // The bucket's particles in runs, each scanned by one kernel call: as many as fit `run_room`
    // entries of room at their most (all their candidates), so that piled particles are met one at
    // a time and stopped before any buffer grows with the square of their count.
    constexpr std::uint32_t run_room = 1024;
    const auto bucket_done = static_cast<std::uint32_t>(std::min<std::size_t>(end, grid_.bucket_end(bucket)));
    while (k < bucket_done) {
      const auto first = static_cast<std::uint32_t>(k);
      const std::uint32_t later = own.end - (first + 1);  // the run's first particle has the most
      if (later + ahead > max_candidates_per_particle) return stop(first, Overfull::candidates);
      constexpr auto group = static_cast<std::uint32_t>(lanes);
      std::uint32_t last = first + 1, candidates = later + ahead, room = candidates + group;
      while (last < bucket_done && room + own.end - (last + 1) + ahead + group <= run_room) {
        candidates += own.end - (last + 1) + ahead;
        room += own.end - (last + 1) + ahead + group;
        ++last;
      }
      reserve(used + room + lanes);
      // The later slots of its own bucket (and the +x cell's), then the cells ahead: every
      // candidate is a pair met once (see NeighbourGrid::forward_ranges).
      const detail::AheadRun found =
          simd_->scan_ahead_run(x_.data(), y_.data(), z_.data(), first, last, own.end, ranges.data(), range_count, h2,
                                max_pairs_per_particle, out.i.data() + used, out.j.data() + used, out.fx.data() + used);
      used += found.count;
      examined += candidates;
      if (found.overfull != detail::AheadRun::no_particle) return stop(found.overfull, Overfull::pairs);
      k = last;
    }
  }
  // pair_forces reads and writes whole groups of eight: the slots past the last pair point at
  // particle `begin` (any valid one: their values are never used).
  reserve(used + lanes);
  for (std::size_t q = used; q < used + lanes; ++q) out.i[q] = out.j[q] = static_cast<std::uint32_t>(begin);
  out.used = used;
  out.candidates = examined;
}

void SphSolver::compute_pairs(WorkerPool* pool) {
  const std::size_t n = grid_.size();
  // One block on one thread (a face's solve); on the threads one per block_size particles. The
  // blocks' pairs follow each other in the order one block would have found them all.
  const bool serial = runs_serially(pool, n, block_size);
  const std::size_t blocks = serial ? 1 : (n + block_size - 1) / block_size;
  if (pair_blocks_.size() < blocks) pair_blocks_.resize(blocks);
  if (serial)
    find_pairs(0, n, pair_blocks_[0]);
  else
    for_blocks(pool, n, block_size,
               [&](std::size_t b, std::size_t e) { find_pairs(b, e, pair_blocks_[b / block_size]); });
  // A particle over a limit stopped its block's search: the first one in sorted order is
  // reported here, on the caller's thread, whatever the thread count.
  for (std::size_t b = 0; b < blocks; ++b)
    if (const PairBlock& pb = pair_blocks_[b]; pb.overfull != no_particle) report_overfull(pb.overfull, pb.why);

  // Densities: each particle's own h⁶, then every pair's term added to both, in pair order.
  const float h2 = kernels_.h2;
  float* sum = rho_.data();
  std::fill(sum, sum + n, h2 * h2 * h2);
  std::uint64_t pairs = 0, candidates = 0;
  for (std::size_t b = 0; b < blocks; ++b) {
    const PairBlock& pb = pair_blocks_[b];
    const std::uint32_t *first_of = pb.i.data(), *second_of = pb.j.data();
    const float* w = pb.fx.data();
    for (std::size_t q = 0; q < pb.used; ++q) {
      sum[first_of[q]] += w[q];
      sum[second_of[q]] += w[q];
    }
    pairs += pb.used;
    candidates += pb.candidates;
  }
  for_blocks(pool, n, 1024, [&](std::size_t b, std::size_t e) {
    for (std::size_t k = b; k < e; ++k) equation_of_state(k, sum[k]);  // ρ_k replaces its sum
  });

  // The pairs' forces, added to both particles on one thread in pair order, into the scan's
  // coordinate arrays (free now: see sph.hpp); then each particle's cap and gravity.
  const detail::PairForceInputs in{
      records_.data(),          rho_.data(),      kernels_.h,        kernels_.h2 * kernels_.h2 * kernels_.h2 / 64.0f,
      params_.cohesion != 0.0f, scales_.pressure, scales_.viscosity, scales_.cohesion};
  float *ax = x_.data(), *ay = y_.data(), *az = z_.data();
  std::fill(ax, ax + n, 0.0f);
  std::fill(ay, ay + n, 0.0f);
  std::fill(az, az + n, 0.0f);
  const auto add_up = [&](const std::uint32_t* first_of, const std::uint32_t* second_of, const float* fx,
                          const float* fy, const float* fz, std::size_t count) {
    for (std::size_t q = 0; q < count; ++q) {
      const std::uint32_t i = first_of[q], j = second_of[q];
      ax[i] += fx[q];
      ay[i] += fy[q];
      az[i] += fz[q];
      ax[j] -= fx[q];
      ay[j] -= fy[q];
      az[j] -= fz[q];
    }
  };
  if (blocks == 1) {
    // On one thread each run of pairs is added up as soon as its forces are worked out: no buffer
    // of all the pairs' forces (a face's solve, where the working set counts per particle).
    constexpr std::size_t run = 64;
    alignas(32) std::array<float, run> fx{}, fy{}, fz{};
    const PairBlock& pb = pair_blocks_[0];
    for (std::size_t t = 0; t < pb.used; t += run) {
      const std::size_t count = std::min(run, pb.used - t);
      simd_->pair_forces(in, pb.i.data() + t, pb.j.data() + t, count, fx.data(), fy.data(), fz.data());
      add_up(pb.i.data() + t, pb.j.data() + t, fx.data(), fy.data(), fz.data(), count);
    }
  } else {
    // On the threads, block by block, kept; then added up in block order (the same pairs in the
    // same order, each force the same bits: the result of one thread).
    for_items(pool, blocks, [&](std::size_t b, unsigned) {
      PairBlock& pb = pair_blocks_[b];
      for (auto* v : {&pb.fy, &pb.fz}) fit(*v, pb.fx.size());
      simd_->pair_forces(in, pb.i.data(), pb.j.data(), pb.used, pb.fx.data(), pb.fy.data(), pb.fz.data());
    });
    for (std::size_t b = 0; b < blocks; ++b) {
      const PairBlock& pb = pair_blocks_[b];
      add_up(pb.i.data(), pb.j.data(), pb.fx.data(), pb.fy.data(), pb.fz.data(), pb.used);
    }
  }
  for_blocks(pool, n, 1024, [&](std::size_t b, std::size_t e) {
    for (std::size_t k = b; k < e; ++k) {
      float a[3] = {ax[k], ay[k], az[k]};
      finish_acceleration(a);
      ax[k] = a[0];
      ay[k] = a[1];
      az[k] = a[2];
    }
  });
  pairs_ = 2 * pairs;  // ordered pairs, as the neighbour lists count them
  candidates_ = candidates;
}

std::size_t SphSolver::scratch_bytes() const {
  std::size_t bytes = 0;
  for (const auto* v : {&x_, &y_, &z_, &rho_, &p_}) bytes += v->capacity() * sizeof(float);
  bytes += records_.capacity() * sizeof(detail::ForceRecord);
  bytes += nb_offset_.capacity() * sizeof(std::uint32_t);
  for (const NeighbourBlock& b : blocks_) bytes += b.data.capacity() * sizeof(std::uint32_t);
  for (const PairBlock& b : pair_blocks_) {
    bytes += (b.i.capacity() + b.j.capacity()) * sizeof(std::uint32_t);
    bytes += (b.fx.capacity() + b.fy.capacity() + b.fz.capacity()) * sizeof(float);
  }
  return bytes + grid_.scratch_bytes();
}

void ParticleArrays::resize(std::size_t n) {
  for (auto* v : {&x, &y, &z, &vx, &vy, &vz, &ax, &ay, &az, &density, &pressure}) v->resize(n, 0.0f);
}

void ParticleArrays::push(float px, float py, float pz) {
  resize(size() + 1);
  x.back() = px;
  y.back() = py;
  z.back() = pz;
}

void add_block(ParticleArrays& p, std::array<float, 3> lo, std::array<float, 3> hi, float spacing) {
  const auto count = [&](int a) { return static_cast<int>(std::floor((hi[a] - lo[a]) / spacing + 1e-4f)); };
  const int nx = count(0), ny = count(1), nz = count(2);
  p.x.reserve(p.size() + static_cast<std::size_t>(nx) * ny * nz);
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
        p.push(lo[0] + (static_cast<float>(i) + 0.5f) * spacing, lo[1] + (static_cast<float>(j) + 0.5f) * spacing,
               lo[2] + (static_cast<float>(k) + 0.5f) * spacing);
}

namespace {
detail::BoxStep step_of(float dt, const Box& box) { return {dt, box.lo.data(), box.hi.data(), box.restitution}; }
}  // namespace

void integrate_in_box(float dt, const Box& box, std::size_t n, const float* ax, const float* ay, const float* az,
                      float* x, float* y, float* z, float* vx, float* vy, float* vz, WorkerPool* pool) {
  const detail::BoxStep step = step_of(dt, box);
  float *pos[3] = {x, y, z}, *vel[3] = {vx, vy, vz};
  for_blocks(pool, n, 1024, [&](std::size_t b, std::size_t e) {
    const float* acc[3] = {ax + b, ay + b, az + b};
    detail::widest_kernels().move_in_box(step, nullptr, acc, b, e, pos, vel);
  });
}

void integrate_in_box(float dt, const Box& box, const SphSolver& solver, std::size_t n, float* x, float* y, float* z,
                      float* vx, float* vy, float* vz, WorkerPool* pool) {
  const detail::BoxStep step = step_of(dt, box);
  float *pos[3] = {x, y, z}, *vel[3] = {vx, vy, vz};
  constexpr std::size_t block = 1024;
  for_blocks(pool, n, block, [&](std::size_t b, std::size_t e) {
    // The block's accelerations gathered into the caller's order first (through the solver's ranks).
    std::array<std::array<float, block>, 3> gathered;
    for (std::size_t axis = 0; axis < 3; ++axis)
      for (std::size_t i = b; i < e; ++i) gathered[axis][i - b] = solver.acceleration(static_cast<int>(axis), i);
    const float* acc[3] = {gathered[0].data(), gathered[1].data(), gathered[2].data()};
    solver.simd_->move_in_box(step, nullptr, acc, b, e, pos, vel);
  });
}

void integrate_in_box_sorted(float dt, const Box& box, const SphSolver& solver, ParticleArrays& p,
                             ParticleArrays& spare, WorkerPool* pool) {
  const std::size_t n = p.size();
  if (solver.grid().size() != n)
    throw std::invalid_argument("integrate_in_box_sorted: the solver's last compute() took " +
                                std::to_string(solver.grid().size()) + " particles, the arrays hold " +
                                std::to_string(n) + " (nothing was moved)");
  spare.resize(n);
  const detail::BoxStep step = step_of(dt, box);
  float *pos[3] = {spare.x.data(), spare.y.data(), spare.z.data()},
        *vel[3] = {spare.vx.data(), spare.vy.data(), spare.vz.data()};
  const SphSolver::SortedResults r = solver.sorted_results();
  const std::array<std::pair<const float*, float*>, 5> results{{{r.ax, spare.ax.data()},
                                                                {r.ay, spare.ay.data()},
                                                                {r.az, spare.az.data()},
                                                                {r.density, spare.density.data()},
                                                                {r.pressure, spare.pressure.data()}}};
  // In the solver's blocks (its threads' shares). Each particle's position and velocity are read
  // from the solver's sorted copy of them (the same floats as in p, copied exactly), next to its
  // acceleration: contiguous in both, and in the cache of the thread that copied them.
  for_blocks(pool, n, SphSolver::block_size, [&](std::size_t b, std::size_t e) {
    const float* acc[3] = {r.ax + b, r.ay + b, r.az + b};
    solver.simd_->move_in_box(step, solver.records_.data(), acc, b, e, pos, vel);
    // The results go along with the particles.
    for (const auto& [from, to] : results) std::copy(from + b, from + e, to + b);
  });
  std::swap(p, spare);
}

}  // namespace xf::fluid
