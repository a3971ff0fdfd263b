#include "xf/fluid/sph.hpp"

#include <algorithm>
#include <cmath>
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
  if (params_.cohesion != 0.0f)
    for_blocks(pool, n, block_size, [&](std::size_t b, std::size_t e) { forces<true>(b, e, out); });
  else
    for_blocks(pool, n, block_size, [&](std::size_t b, std::size_t e) { forces<false>(b, e, out); });

  for (const auto& blk : blocks_) pairs_ += blk.used;
}

void SphSolver::neighbours_and_density(std::size_t begin, std::size_t end) {
  const float h2 = kernels_.h2;
  const float mass_poly6 = params_.particle_mass * kernels_.poly6;
  const float k_stiff = params_.stiffness, rho0 = params_.rest_density;
  const bool clamp = params_.clamp_negative_pressure;
  NeighbourBlock& blk = blocks_[begin / block_size];
  blk.used = 0;

  std::array<IndexRange, NeighbourGrid::max_ranges> ranges{};
  std::size_t range_count = 0;
  std::array<std::int32_t, 3> cached{std::numeric_limits<std::int32_t>::min(), 0, 0};
  const float* xs = x_.data();
  const float* ys = y_.data();
  const float* zs = z_.data();

  for (std::size_t k = begin; k < end; ++k) {
    // Particles of one cell are consecutive in sorted order and share the 27-cell ranges.
    const auto cell = grid_.cell_of(k);
    if (cell != cached) {
      range_count = grid_.neighbour_ranges(cell[0], cell[1], cell[2], ranges);
      cached = cell;
    }
    std::size_t candidates = 0;
    for (std::size_t r = 0; r < range_count; ++r) candidates += ranges[r].end - ranges[r].begin;
    if (blk.used + candidates > blk.data.size()) blk.data.resize(std::max(blk.data.size() * 2, blk.used + candidates));

    const float xi = xs[k], yi = ys[k], zi = zs[k];
    std::uint32_t* list = blk.data.data() + blk.used;
    std::uint32_t count = 0;
    float sum = 0.0f;
    const auto self = static_cast<std::uint32_t>(k);
    for (std::size_t r = 0; r < range_count; ++r) {
      for (std::uint32_t j = ranges[r].begin; j < ranges[r].end; ++j) {
        const float dx = xi - xs[j], dy = yi - ys[j], dz = zi - zs[j];
        const float r2 = dx * dx + dy * dy + dz * dz;
        // Branch-free: W_poly6 via max(h² − r², 0) (self included at r = 0), and the list append
        // by writing always and advancing only on a hit.
        const float d = std::max(h2 - r2, 0.0f);
        sum += d * d * d;
        list[count] = j;
        count += static_cast<std::uint32_t>((r2 < h2) & (j != self));
      }
    }
    nb_offset_[k] = static_cast<std::uint32_t>(blk.used);
    nb_count_[k] = count;
    blk.used += count;

    const float rho = mass_poly6 * sum;
    float p = k_stiff * (rho - rho0);
    if (clamp) p = std::max(p, 0.0f);
    rho_[k] = rho;
    inv_rho_[k] = 1.0f / rho;
    p_[k] = p;
    p_over_rho_[k] = p / rho;
  }
}

template <bool kCohesion>
void SphSolver::forces(std::size_t begin, std::size_t end, const SphForces& out) {
  const float h = kernels_.h;
  const float m = params_.particle_mass;
  const float mu = params_.viscosity;
  const float a_max = params_.max_acceleration;
  const float coh_scale = -params_.cohesion * m * 2.0f * params_.rest_density;  // −γ m_j · 2ρ0, /(ρi+ρj) per pair
  const float coh_tail = kernels_.h2 * kernels_.h2 * kernels_.h2 / 64.0f;
  const NeighbourBlock& blk = blocks_[begin / block_size];
  const std::uint32_t* order = grid_.order().data();
  const float* xs = x_.data();
  const float* ys = y_.data();
  const float* zs = z_.data();
  const float* vxs = vx_.data();
  const float* vys = vy_.data();
  const float* vzs = vz_.data();
  const float* inv_rho = inv_rho_.data();
  const float* p_over_rho = p_over_rho_.data();
  const float* rho = rho_.data();

  for (std::size_t k = begin; k < end; ++k) {
    const float xi = xs[k], yi = ys[k], zi = zs[k];
    const float vxi = vxs[k], vyi = vys[k], vzi = vzs[k];
    const float pi_ = p_[k], rhoi = rho[k];
    // Accumulators, kernel constants folded out of the loop:
    //   pressure  Σ (p_i/ρ_j + p_j/ρ_j) (h − r)²/r · (x_i − x_j)
    //   viscosity Σ (v_j − v_i)/ρ_j (h − r)
    //   cohesion  Σ K_ij C(r)/r · (x_i − x_j)  (without the constant)
    float pax = 0.0f, pay = 0.0f, paz = 0.0f;
    float vax = 0.0f, vay = 0.0f, vaz = 0.0f;
    float cax = 0.0f, cay = 0.0f, caz = 0.0f;
    const std::uint32_t* list = blk.data.data() + nb_offset_[k];
    const std::uint32_t count = nb_count_[k];
    for (std::uint32_t t = 0; t < count; ++t) {
      const std::uint32_t j = list[t];
      const float dx = xi - xs[j], dy = yi - ys[j], dz = zi - zs[j];
      const float r2 = dx * dx + dy * dy + dz * dz;
      // Coincident particles (r = 0) exert no force along an undefined direction.
      const float r = std::sqrt(r2);
      const float inv_r = r > 0.0f ? 1.0f / r : 0.0f;
      const float hr = h - r;
      const float sp = (pi_ * inv_rho[j] + p_over_rho[j]) * hr * hr * inv_r;
      pax += sp * dx;
      pay += sp * dy;
      paz += sp * dz;
      const float sv = inv_rho[j] * hr;
      vax += sv * (vxs[j] - vxi);
      vay += sv * (vys[j] - vyi);
      vaz += sv * (vzs[j] - vzi);
      if constexpr (kCohesion) {
        const float hr3 = hr * hr * hr, r3 = r2 * r;
        const float c = 2.0f * r > h ? hr3 * r3 : 2.0f * hr3 * r3 - coh_tail;
        const float sc = c * inv_r / (rhoi + rho[j]);
        cax += sc * dx;
        cay += sc * dy;
        caz += sc * dz;
      }
    }
    // a_i = f_i / ρ_i:  pressure −m/2 Σ(...)·(−spiky_grad) = +m spiky_grad/2 Σ ..., viscosity μ m visc_lap Σ ...
    const float ps = 0.5f * m * kernels_.spiky_grad / rhoi;
    const float vs = mu * m * kernels_.visc_lap / rhoi;
    float ax = ps * pax + vs * vax;
    float ay = ps * pay + vs * vay;
    float az = ps * paz + vs * vaz;
    if constexpr (kCohesion) {
      const float cs = coh_scale * kernels_.cohesion;
      ax += cs * cax;
      ay += cs * cay;
      az += cs * caz;
    }
    if (a_max > 0.0f) {
      const float a2 = ax * ax + ay * ay + az * az;
      if (a2 > a_max * a_max) {
        const float s = a_max / std::sqrt(a2);
        ax *= s;
        ay *= s;
        az *= s;
      }
    }
    const std::uint32_t i = order[k];
    out.ax[i] = ax + params_.gravity[0];
    out.ay[i] = ay + params_.gravity[1];
    out.az[i] = az + params_.gravity[2];
    if (out.density != nullptr) out.density[i] = rhoi;
    if (out.pressure != nullptr) out.pressure[i] = pi_;
  }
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
