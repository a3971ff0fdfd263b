#include "xf/fluid/sph.hpp"

#include "simd_kernels.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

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

SimdLevel simd_level_for(SimdLevel wanted) {
  // __builtin_cpu_supports here alone: every compiled copy (the library's and the benchmarks') is
  // picked through this function.
  static const bool avx2 = detail::avx2_kernels() != nullptr && __builtin_cpu_supports("avx2");
  static const bool avx512 = detail::avx512_kernels() != nullptr && __builtin_cpu_supports("avx512f") &&
                             __builtin_cpu_supports("avx512vl") && __builtin_cpu_supports("avx512dq") &&
                             __builtin_cpu_supports("avx512bw") && __builtin_cpu_supports("popcnt");
  if (wanted == SimdLevel::baseline || !avx2) return SimdLevel::baseline;
  if (wanted == SimdLevel::avx2 || !avx512) return SimdLevel::avx2;
  return SimdLevel::avx512;
}

void SphSolver::set_simd(SimdLevel level) {
  level_ = simd_level_for(level);
  simd_ = &detail::pick(level_, detail::baseline_kernels(), detail::avx2_kernels(), detail::avx512_kernels());
}

const char* SphSolver::simd_name() const { return simd_->name; }

CellCoordsFn SphSolver::cell_coords() const { return simd_->cell_coords; }

void SphSolver::report_overfull(std::uint32_t sorted, Overfull what) const {
  const std::string h = std::to_string(kernels_.h);
  const std::string limit = what == Overfull::candidates ? "more than " + std::to_string(max_candidates_per_particle) +
                                                               " particles in the cells of side h = " + h + " around it"
                                                         : "more than " + std::to_string(max_pairs_per_particle) +
                                                               " neighbours within h = " + h + " ahead of it";
  throw std::length_error("SphSolver::compute: particle " + std::to_string(grid_.order()[sorted]) + " has " + limit +
                          ": the particles are piled far denser than any rest spacing (no state was changed)");
}

void SphSolver::compute(const SphParticles& in, const SphForces& out, WorkerPool* pool) {
  if (!sort_particles(in, pool)) return;
  compute_pairs(pool);  // neighbours, density, pressure, forces, pair by pair
  write_results(out, pool);
}

bool SphSolver::sort_particles(const SphParticles& in, WorkerPool* pool) {
  const std::size_t n = in.n;
  pairs_ = candidates_ = 0;
  if (n == 0) {
    grid_.build(in.positions(), 0, kernels_.h);  // an empty grid: grid() and result() describe this call
    return false;
  }
  // Sorted slots are 32-bit (the scan does its lane arithmetic in int32): far beyond any cap.
  if (n > max_particles)
    throw std::length_error("SphSolver::compute: " + std::to_string(n) + " particles, more than the " +
                            std::to_string(max_particles) + " one solve can index");

  // The counting sort, then a copy into sorted order, so that the neighbour search walks memory
  // grouped by cell.
  grid_.build(in.positions(), n, kernels_.h, pool, simd_->cell_coords, simd_->bounds);
  // Eight readable floats past the end: the candidate loop reads whole groups of eight (the
  // slots past n are never written, so they keep the zeros a first resize gives them).
  for (auto* v : {&x_, &y_, &z_}) fit(*v, n + detail::lanes);
  for (auto* v : {&rho_, &p_}) fit(*v, n);
  fit(records_, n);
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
  return true;
}

void SphSolver::write_results(const SphForces& out, WorkerPool* pool) {
  const std::size_t n = grid_.size();
  // Gathered back into the caller's order (contiguous writes per thread), where the caller gave
  // arrays for them (otherwise result() reads them where they are).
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

void SphSolver::find_pairs(std::size_t begin, std::size_t end, PairBlock& out) {
  constexpr std::size_t lanes = detail::lanes;
  const float h2 = kernels_.h2;
  std::size_t used = 0;
  std::uint64_t examined = 0;
  // Room for `need` pairs, each array grown by an eighth (not doubled): the pair buffers stop
  // growing once the faces are full.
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
  pairs_ = 2 * pairs;  // ordered pairs: (i, j) and (j, i)
  candidates_ = candidates;
}

std::size_t SphSolver::scratch_bytes() const {
  std::size_t bytes = 0;
  for (const auto* v : {&x_, &y_, &z_, &rho_, &p_}) bytes += v->capacity() * sizeof(float);
  bytes += records_.capacity() * sizeof(detail::ForceRecord);
  for (const PairBlock& b : pair_blocks_) {
    bytes += (b.i.capacity() + b.j.capacity()) * sizeof(std::uint32_t);
    bytes += (b.fx.capacity() + b.fy.capacity() + b.fz.capacity()) * sizeof(float);
  }
  return bytes + grid_.scratch_bytes();
}

}  // namespace xf::fluid
