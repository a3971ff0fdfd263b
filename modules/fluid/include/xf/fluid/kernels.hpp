#pragma once
// SPH smoothing kernels of Müller, Charypar & Gross 2003, "Particle-Based Fluid Simulation for
// Interactive Applications", plus the cohesion kernel of
// Akinci, Akinci & Teschner 2013, "Versatile Surface Tension and Adhesion for SPH Fluids".
// All take the support radius h; every kernel is zero for r >= h.
//
//   poly6      W(r)      = 315 / (64 π h^9) (h² − r²)³             density (eq. 2)
//   spiky      ∇W(r)     = −45 / (π h^6) (h − r)² r̂                pressure force (eq. 10)
//   viscosity  ∇²W(r)    =  45 / (π h^6) (h − r)                    viscosity force (eq. 13)
//   cohesion   C(r)      =  32 / (π h^9) {(h−r)³r³, r > h/2;  2(h−r)³r³ − h^6/64, 0 < r ≤ h/2}
//
// The coefficients are precomputed once per parameter set (Kernels), because the hot loops in
// sph.cpp fold them outside the per-pair work.
#include <cmath>

namespace xf::fluid {

inline constexpr float pi = 3.14159265358979323846f;

struct Kernels {
  float h = 0.0f;
  float h2 = 0.0f;
  float poly6 = 0.0f;       // 315 / (64 π h^9)
  float spiky_grad = 0.0f;  // 45 / (π h^6): |∇W_spiky| = spiky_grad (h − r)²
  float visc_lap = 0.0f;    // 45 / (π h^6): ∇²W_visc = visc_lap (h − r)
  float cohesion = 0.0f;    // 32 / (π h^9)

  static Kernels make(float support_radius) {
    Kernels k;
    const double h = support_radius;
    k.h = support_radius;
    k.h2 = support_radius * support_radius;
    k.poly6 = static_cast<float>(315.0 / (64.0 * 3.14159265358979323846 * std::pow(h, 9)));
    k.spiky_grad = static_cast<float>(45.0 / (3.14159265358979323846 * std::pow(h, 6)));
    k.visc_lap = k.spiky_grad;
    k.cohesion = static_cast<float>(32.0 / (3.14159265358979323846 * std::pow(h, 9)));
    return k;
  }

  // W_poly6 as a function of r² (no square root needed for density).
  [[nodiscard]] float poly6_w(float r2) const {
    if (r2 >= h2) return 0.0f;
    const float d = h2 - r2;
    return poly6 * d * d * d;
  }
  // ∇W_spiky at offset (dx, dy, dz) = x_i − x_j with r = |d| > 0; returns the vector through out[3].
  void spiky_gradient(float dx, float dy, float dz, float out[3]) const {
    const float r = std::sqrt(dx * dx + dy * dy + dz * dz);
    if (r >= h || r <= 0.0f) {
      out[0] = out[1] = out[2] = 0.0f;
      return;
    }
    const float hr = h - r;
    const float s = -spiky_grad * hr * hr / r;
    out[0] = s * dx;
    out[1] = s * dy;
    out[2] = s * dz;
  }
  // W_spiky itself, 15 / (π h^6) (h − r)³, for the normalisation test of its gradient's kernel.
  [[nodiscard]] float spiky_w(float r) const {
    if (r >= h || r < 0.0f) return 0.0f;
    const float hr = h - r;
    return spiky_grad / 3.0f * hr * hr * hr;
  }
  // W_viscosity, 15 / (2 π h³) (−r³/2h³ + r²/h² + h/2r − 1), and its Laplacian.
  [[nodiscard]] float viscosity_w(float r) const {
    if (r >= h || r <= 0.0f) return 0.0f;
    const float q = r / h;
    return 15.0f / (2.0f * pi * h * h * h) * (-0.5f * q * q * q + q * q + 0.5f / q - 1.0f);
  }
  [[nodiscard]] float viscosity_laplacian(float r) const {
    if (r >= h || r < 0.0f) return 0.0f;
    return visc_lap * (h - r);
  }
  [[nodiscard]] float cohesion_c(float r) const {
    if (r >= h || r <= 0.0f) return 0.0f;
    const float hr3 = (h - r) * (h - r) * (h - r);
    const float r3 = r * r * r;
    if (2.0f * r > h) return cohesion * hr3 * r3;
    const float h3 = h * h * h;
    return cohesion * (2.0f * hr3 * r3 - h3 * h3 / 64.0f);
  }
};

}  // namespace xf::fluid
