#include "xf/fluid/sph.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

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

SphSolver::SphSolver(const SphParams& params) { set_params(params); }

void SphSolver::set_params(const SphParams& params) {
  params_ = params;
  kernels_ = Kernels::make(params.support_radius);
}

void SphSolver::compute(const SphParticles& in, const SphForces& out, WorkerPool* pool) {
  const std::size_t n = in.n;
  pairs_ = 0;
  if (n == 0) return;

  // --- 1. neighbours: counting sort, then copy into sorted order so that every neighbour loop
  //        below walks memory that is grouped by cell.
  grid_.build(in.x, in.y, in.z, n, kernels_.h);
  for (auto* v : {&x_, &y_, &z_, &vx_, &vy_, &vz_, &rho_, &inv_rho_, &p_, &p_over_rho_}) v->resize(n);
  // Eight readable floats past the end: the candidate loop reads whole groups of eight.
  for (auto* v : {&x_, &y_, &z_}) v->resize(n + 8, 0.0f);
  nb_offset_.resize(n);
  nb_count_.resize(n);
  blocks_.resize((n + block_size - 1) / block_size);
  const std::uint32_t* order = grid_.order().data();
  for_blocks(pool, n, block_size, [&](std::size_t b, std::size_t e) {
    for (std::size_t k = b; k < e; ++k) {
      const std::uint32_t i = order[k];
      x_[k] = in.x[i];
      y_[k] = in.y[i];
      z_[k] = in.z[i];
      vx_[k] = in.vx[i];
      vy_[k] = in.vy[i];
      vz_[k] = in.vz[i];
    }
  });

  // --- 1+2. neighbour lists and density, pressure (one pass: the distance test is shared).
  for_blocks(pool, n, block_size, [&](std::size_t b, std::size_t e) { neighbours_and_density(b, e); });

  // --- 3+4. non-pressure forces and pressure, accelerations scattered back to caller order.
  for_blocks(pool, n, block_size, [&](std::size_t b, std::size_t e) { forces(b, e, out); });

  for (std::size_t k = 0; k < n; ++k) pairs_ += nb_count_[k];
}

// --- The two hot loops ---------------------------------------------------------------------------
// Written as fixed 8-lane loops over small arrays so that GCC vectorises them (SSE2 on any x86-64,
// AVX2 where the CPU has it, picked at load time by target_clones) without -ffast-math: every lane
// accumulates its own sum in a fixed order and the lanes are added in a fixed order at the end, so
// the result is the same bit pattern whichever instruction set runs it. The clones never use FMA
// (-ffp-contract=off), and sqrt and division are correctly rounded in every one of them.
namespace {

constexpr std::size_t lanes = 8;

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(__SANITIZE_ADDRESS__)
#define XF_FLUID_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define XF_FLUID_CLONES
#endif

// Eight floats / ints as one value (GCC/Clang vector extension: lowered to AVX2, SSE2 pairs or
// scalar code, with the same per-lane IEEE results in every case).
typedef float f8 __attribute__((vector_size(32)));
typedef std::int32_t i8 __attribute__((vector_size(32)));

[[gnu::always_inline]] inline f8 load8(const float* p) {
  f8 v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
[[gnu::always_inline]] inline void store8(float* p, f8 v) { std::memcpy(p, &v, sizeof v); }
[[gnu::always_inline]] inline f8 splat(float v) { return f8{v, v, v, v, v, v, v, v}; }
[[gnu::always_inline]] inline float lane_sum(f8 a) { return ((a[0] + a[1]) + (a[2] + a[3])) + ((a[4] + a[5]) + (a[6] + a[7])); }
[[gnu::always_inline]] inline f8 select(i8 mask, f8 a, f8 b) { return mask ? a : b; }

// Tests the candidates of ranges[0, range_count) against (xi, yi, zi) eight at a time and appends
// those within h, except `self`, to list, with their squared distances to r2 (both compact, in
// candidate order). Returns how many it appended. Reads up to 7 coordinates past a range's end (the
// coordinate arrays have room); lanes past the range are not used. One call per particle, not per
// range: on a face most ranges hold a handful of particles and a call through the clone's
// dispatcher per range would cost more than the distances.
XF_FLUID_CLONES
std::uint32_t candidate_neighbours(const float* xs, const float* ys, const float* zs, const IndexRange* ranges,
                                   std::size_t range_count, float xi, float yi, float zi, float h2,
                                   std::uint32_t self, float* r2, std::uint32_t* list) {
  const f8 px = splat(xi), py = splat(yi), pz = splat(zi), lim = splat(h2);
  std::uint32_t count = 0;
  for (std::size_t r = 0; r < range_count; ++r) {
    const std::uint32_t b = ranges[r].begin, n = ranges[r].end - ranges[r].begin;
    for (std::uint32_t t = 0; t < n; t += lanes) {
      const f8 dx = px - load8(xs + b + t), dy = py - load8(ys + b + t), dz = pz - load8(zs + b + t);
      const f8 d2 = dx * dx + dy * dy + dz * dz;
      // Branch-free compaction: every lane is written at `count`, which advances only for a hit, so
      // the unpredictable "is this one a neighbour" never becomes a branch (the buffers have room
      // for the overshoot).
      const i8 in = d2 < lim;  // −1 where within h
      float d2s[lanes];
      std::int32_t hit[lanes];
      store8(d2s, d2);
      std::memcpy(hit, &in, sizeof hit);
      const std::uint32_t valid = n - t < lanes ? n - t : lanes;  // lanes past the range belong to other cells
      for (std::uint32_t l = 0; l < valid; ++l) {
        const std::uint32_t j = b + t + l;
        list[count] = j;
        r2[count] = d2s[l];
        count += static_cast<std::uint32_t>(hit[l] & 1) & static_cast<std::uint32_t>(j != self);
      }
    }
  }
  return count;
}

// Σ max(h² − r², 0)³ over n (a multiple of 8, padded with r² = h²) squared distances.
XF_FLUID_CLONES
float poly6_sum(const float* r2, std::size_t n, float h2) {
  f8 acc = splat(0.0f);
  const f8 lim = splat(h2), zero = splat(0.0f);
  for (std::size_t t = 0; t < n; t += lanes) {
    f8 d = lim - load8(r2 + t);
    d = select(d > zero, d, zero);
    acc += d * d * d;
  }
  return lane_sum(acc);
}

struct ForceInputs {
  const float *x, *y, *z, *vx, *vy, *vz, *inv_rho, *p_over_rho, *rho;
  float h, h2, coh_tail;
  bool cohesion;
};
struct ForceSums {
  float p[3], v[3], c[3];
};

[[gnu::always_inline]] inline f8 gather8(const float* base, const std::uint32_t* idx) {
  return f8{base[idx[0]], base[idx[1]], base[idx[2]], base[idx[3]],
            base[idx[4]], base[idx[5]], base[idx[6]], base[idx[7]]};
}

// Sums over one particle's neighbour list (padded to a multiple of 8 with the particle itself,
// which contributes exactly zero: r = 0 gives 1/r := 0 and v_j − v_i = 0).
XF_FLUID_CLONES
ForceSums neighbour_sums(const ForceInputs& in, std::uint32_t i, const std::uint32_t* list, std::size_t n) {
  const f8 xi = splat(in.x[i]), yi = splat(in.y[i]), zi = splat(in.z[i]);
  const f8 vxi = splat(in.vx[i]), vyi = splat(in.vy[i]), vzi = splat(in.vz[i]);
  const f8 pi_ = splat(in.p_over_rho[i] * in.rho[i]), rhoi = splat(in.rho[i]);
  const f8 h = splat(in.h), zero = splat(0.0f), one = splat(1.0f), two = splat(2.0f), tail = splat(in.coh_tail);
  f8 pax = zero, pay = zero, paz = zero, vax = zero, vay = zero, vaz = zero, cax = zero, cay = zero, caz = zero;
  for (std::size_t t = 0; t < n; t += lanes) {
    const std::uint32_t* j = list + t;
    const f8 dx = xi - gather8(in.x, j), dy = yi - gather8(in.y, j), dz = zi - gather8(in.z, j);
    const f8 r2 = dx * dx + dy * dy + dz * dz;
    f8 r;
    for (std::size_t l = 0; l < lanes; ++l) r[l] = std::sqrt(r2[l]);
    const i8 positive = r > zero;
    const f8 inv_r = select(positive, one / select(positive, r, one), zero);
    const f8 hr = h - r;
    const f8 inv_rho_j = gather8(in.inv_rho, j);
    // pressure  (p_i/ρ_j + p_j/ρ_j)(h − r)²/r · (x_i − x_j)
    const f8 sp = (pi_ * inv_rho_j + gather8(in.p_over_rho, j)) * hr * hr * inv_r;
    pax += sp * dx;
    pay += sp * dy;
    paz += sp * dz;
    // viscosity (v_j − v_i)/ρ_j (h − r)
    const f8 sv = inv_rho_j * hr;
    vax += sv * (gather8(in.vx, j) - vxi);
    vay += sv * (gather8(in.vy, j) - vyi);
    vaz += sv * (gather8(in.vz, j) - vzi);
    if (in.cohesion) {
      // Akinci 2013 cohesion: K_ij C(r) r̂ without constants, K_ij ∝ 1/(ρ_i + ρ_j)
      const f8 hr3 = hr * hr * hr, r3 = r2 * r;
      const f8 c = select(two * r > h, hr3 * r3, two * hr3 * r3 - tail);
      const f8 sc = c * inv_r / (rhoi + gather8(in.rho, j));
      cax += sc * dx;
      cay += sc * dy;
      caz += sc * dz;
    }
  }
  return ForceSums{{lane_sum(pax), lane_sum(pay), lane_sum(paz)},
                   {lane_sum(vax), lane_sum(vay), lane_sum(vaz)},
                   {lane_sum(cax), lane_sum(cay), lane_sum(caz)}};
}

}  // namespace

void SphSolver::neighbours_and_density(std::size_t begin, std::size_t end) {
  const float h2 = kernels_.h2;
  const float mass_poly6 = params_.particle_mass * kernels_.poly6;
  const float k_stiff = params_.stiffness, rho0 = params_.rest_density;
  const bool clamp = params_.clamp_negative_pressure;
  NeighbourBlock& blk = blocks_[begin / block_size];
  blk.used = 0;

  std::array<IndexRange, NeighbourGrid::max_ranges> ranges{};
  std::size_t range_count = 0, candidates = 0;
  std::array<std::int32_t, 3> cached{std::numeric_limits<std::int32_t>::min(), 0, 0};

  for (std::size_t k = begin; k < end; ++k) {
    // Particles of one cell are consecutive in sorted order and share the 27-cell ranges.
    const auto cell = grid_.cell_of(k);
    if (cell != cached) {
      range_count = grid_.neighbour_ranges(cell[0], cell[1], cell[2], ranges);
      cached = cell;
      candidates = 0;
      for (std::size_t r = 0; r < range_count; ++r) candidates += ranges[r].end - ranges[r].begin;
      if (blk.r2.size() < candidates + 2 * lanes) {
        blk.r2.resize(candidates + 2 * lanes);
      }
    }
    // List capacity: every candidate plus the padding to a multiple of 8.
    if (blk.used + candidates + lanes > blk.data.size())
      blk.data.resize(std::max(blk.data.size() * 2, blk.used + candidates + lanes));

    // The neighbour list (r < h, self excluded) in candidate order, range by range, with the
    // squared distances beside it for the density sum.
    const float xi = x_[k], yi = y_[k], zi = z_[k];
    const auto self = static_cast<std::uint32_t>(k);
    std::uint32_t* list = blk.data.data() + blk.used;
    const std::uint32_t count = candidate_neighbours(x_.data(), y_.data(), z_.data(), ranges.data(), range_count, xi,
                                                     yi, zi, h2, self, blk.r2.data(), list);
    // Padding to a multiple of 8: the particle itself in the list (contributes exactly 0 to the
    // forces) and r² = h² in the distances (W = 0).
    const std::uint32_t padded = (count + 7u) / 8u * 8u;
    for (std::uint32_t q = count; q < padded; ++q) {
      list[q] = self;
      blk.r2[q] = h2;
    }
    // Density: ρ_i = m (W_poly6(0) + Σ_j W_poly6(r_ij)), the particle's own term first.
    const float rho = mass_poly6 * (h2 * h2 * h2 + poly6_sum(blk.r2.data(), padded, h2));
    nb_offset_[k] = static_cast<std::uint32_t>(blk.used);
    nb_count_[k] = count;
    blk.used += padded;

    float p = k_stiff * (rho - rho0);
    if (clamp) p = std::max(p, 0.0f);
    rho_[k] = rho;
    inv_rho_[k] = 1.0f / rho;
    p_[k] = p;
    p_over_rho_[k] = p / rho;
  }
}

void SphSolver::forces(std::size_t begin, std::size_t end, const SphForces& out) {
  const float m = params_.particle_mass;
  const float a_max = params_.max_acceleration;
  const ForceInputs in{x_.data(),       y_.data(),          z_.data(),    vx_.data(),
                       vy_.data(),      vz_.data(),         inv_rho_.data(), p_over_rho_.data(),
                       rho_.data(),     kernels_.h,         kernels_.h2,  kernels_.h2 * kernels_.h2 * kernels_.h2 / 64.0f,
                       params_.cohesion != 0.0f};
  const NeighbourBlock& blk = blocks_[begin / block_size];
  const std::uint32_t* order = grid_.order().data();
  for (std::size_t k = begin; k < end; ++k) {
    const std::uint32_t padded = (nb_count_[k] + 7u) / 8u * 8u;
    const ForceSums s = neighbour_sums(in, static_cast<std::uint32_t>(k), blk.data.data() + nb_offset_[k], padded);
    const float rhoi = rho_[k];
    // a_i = f_i / ρ_i with the kernel constants folded back in:
    //   pressure  −(m/2) Σ (...) ∇W_spiky = +(m/2) spiky_grad Σ (...)(h−r)²/r (x_i − x_j)
    //   viscosity μ m visc_lap Σ (v_j − v_i)/ρ_j (h − r)
    //   cohesion  −γ m 2ρ0 C Σ C(r)/(ρ_i+ρ_j) r̂   (Akinci's force over m_i)
    const float ps = 0.5f * m * kernels_.spiky_grad / rhoi;
    const float vs = params_.viscosity * m * kernels_.visc_lap / rhoi;
    const float cs = -params_.cohesion * m * 2.0f * params_.rest_density * kernels_.cohesion;
    float a[3];
    for (int c = 0; c < 3; ++c) a[c] = ps * s.p[c] + vs * s.v[c] + cs * s.c[c];
    if (a_max > 0.0f) {
      const float a2 = a[0] * a[0] + a[1] * a[1] + a[2] * a[2];
      if (a2 > a_max * a_max) {
        const float scale = a_max / std::sqrt(a2);
        for (float& v : a) v *= scale;
      }
    }
    const std::uint32_t i = order[k];
    out.ax[i] = a[0] + params_.gravity[0];
    out.ay[i] = a[1] + params_.gravity[1];
    out.az[i] = a[2] + params_.gravity[2];
    if (out.density != nullptr) out.density[i] = rhoi;
    if (out.pressure != nullptr) out.pressure[i] = p_[k];
  }
}

std::size_t SphSolver::scratch_bytes() const {
  std::size_t bytes = 0;
  for (const auto* v : {&x_, &y_, &z_, &vx_, &vy_, &vz_, &rho_, &inv_rho_, &p_, &p_over_rho_}) bytes += v->capacity() * sizeof(float);
  bytes += (nb_offset_.capacity() + nb_count_.capacity()) * sizeof(std::uint32_t);
  for (const NeighbourBlock& b : blocks_) bytes += b.data.capacity() * sizeof(std::uint32_t) + b.r2.capacity() * sizeof(float);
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

void integrate_in_box(float dt, const Box& box, std::size_t n, const float* ax, const float* ay, const float* az,
                      float* x, float* y, float* z, float* vx, float* vy, float* vz, WorkerPool* pool) {
  auto axis = [&](float& pos, float& vel, float acc, float lo, float hi) {
    vel += dt * acc;
    pos += dt * vel;
    if (!(pos >= lo)) {  // also catches NaN
      pos = lo;
      vel = vel < 0.0f ? -box.restitution * vel : vel;
    } else if (pos > hi) {
      pos = hi;
      vel = vel > 0.0f ? -box.restitution * vel : vel;
    }
    if (!std::isfinite(vel)) vel = 0.0f;
  };
  for_blocks(pool, n, 1024, [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i) {
      axis(x[i], vx[i], ax[i], box.lo[0], box.hi[0]);
      axis(y[i], vy[i], ay[i], box.lo[1], box.hi[1]);
      axis(z[i], vz[i], az[i], box.lo[2], box.hi[2]);
    }
  });
}

}  // namespace xf::fluid
