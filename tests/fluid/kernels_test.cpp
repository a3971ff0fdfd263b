// Kernel tests: normalisation (∫W dV = 1 over the support), gradient antisymmetry and agreement with
// a finite difference of the kernel, support (zero at and beyond h).
#include <gtest/gtest.h>

#include <cmath>

#include "xf/fluid/kernels.hpp"

namespace {

using xf::fluid::Kernels;

// ∫ 4π r² f(r) dr over [0, h] by composite Simpson in double (the kernel evaluated in float).
template <class F>
double radial_integral(double h, F f) {
  constexpr int n = 4000;  // even
  const double step = h / n;
  double sum = 0.0;
  for (int i = 0; i <= n; ++i) {
    const double r = i * step;
    const double w = (i == 0 || i == n) ? 1.0 : (i % 2 == 1 ? 4.0 : 2.0);
    sum += w * 4.0 * 3.14159265358979323846 * r * r * f(static_cast<float>(r));
  }
  return sum * step / 3.0;
}

class KernelTest : public ::testing::TestWithParam<float> {};

TEST_P(KernelTest, Poly6IntegratesToOne) {
  const Kernels k = Kernels::make(GetParam());
  EXPECT_NEAR(radial_integral(k.h, [&](float r) { return k.poly6_w(r * r); }), 1.0, 0.01);
}

TEST_P(KernelTest, SpikyIntegratesToOne) {
  const Kernels k = Kernels::make(GetParam());
  EXPECT_NEAR(radial_integral(k.h, [&](float r) { return k.spiky_w(r); }), 1.0, 0.01);
}

TEST_P(KernelTest, ViscosityIntegratesToOne) {
  const Kernels k = Kernels::make(GetParam());
  EXPECT_NEAR(radial_integral(k.h, [&](float r) { return k.viscosity_w(r); }), 1.0, 0.01);
}

TEST_P(KernelTest, Poly6IntegratesToOneOnALattice) {
  // A 3D Riemann sum, independent of the radial formula above.
  const Kernels k = Kernels::make(GetParam());
  const int n = 40;
  const double s = 2.0 * k.h / n;
  double sum = 0.0;
  for (int a = -n; a <= n; ++a)
    for (int b = -n; b <= n; ++b)
      for (int c = -n; c <= n; ++c) sum += k.poly6_w(static_cast<float>((a * a + b * b + c * c) * s * s));
  EXPECT_NEAR(sum * s * s * s, 1.0, 0.01);
}

TEST_P(KernelTest, ZeroOutsideSupport) {
  const Kernels k = Kernels::make(GetParam());
  EXPECT_EQ(k.poly6_w(k.h2), 0.0f);
  EXPECT_EQ(k.poly6_w(4.0f * k.h2), 0.0f);
  EXPECT_EQ(k.spiky_w(k.h), 0.0f);
  EXPECT_EQ(k.viscosity_laplacian(1.5f * k.h), 0.0f);
  EXPECT_EQ(k.cohesion_c(k.h), 0.0f);
  float g[3];
  k.spiky_gradient(k.h, 0.0f, 0.0f, g);
  EXPECT_EQ(g[0], 0.0f);
  EXPECT_GT(k.poly6_w(0.0f), 0.0f);
}

TEST_P(KernelTest, SpikyGradientIsAntisymmetricAndMatchesFiniteDifference) {
  const Kernels k = Kernels::make(GetParam());
  const float offsets[][3] = {{0.3f, 0.1f, -0.2f}, {-0.05f, 0.6f, 0.2f}, {0.5f, -0.5f, 0.4f}, {0.01f, 0.0f, 0.02f}};
  for (const auto& o : offsets) {
    const float dx = o[0] * k.h, dy = o[1] * k.h, dz = o[2] * k.h;
    float g[3], gm[3];
    k.spiky_gradient(dx, dy, dz, g);
    k.spiky_gradient(-dx, -dy, -dz, gm);
    for (int c = 0; c < 3; ++c) EXPECT_EQ(g[c], -gm[c]);
    // dW/dr along r̂ from a central difference of W_spiky (double step for accuracy).
    const double r = std::sqrt(double(dx) * dx + double(dy) * dy + double(dz) * dz);
    const double e = 1e-4 * k.h;
    const double dwdr = (k.spiky_w(static_cast<float>(r + e)) - double(k.spiky_w(static_cast<float>(r - e)))) / (2 * e);
    const double radial = (g[0] * dx + g[1] * dy + g[2] * dz) / r;
    EXPECT_NEAR(radial, dwdr, 2e-3 * std::abs(dwdr) + 1e-3);
  }
}

TEST_P(KernelTest, ViscosityLaplacianIsPositiveAndMatchesTheKernel) {
  // ∇²W = W'' + 2W'/r for a radial function; check at a few radii by finite differences.
  const Kernels k = Kernels::make(GetParam());
  for (const float q : {0.2f, 0.5f, 0.8f}) {
    const double r = q * k.h, e = 0.02 * k.h;  // float kernel: a wide step keeps rounding noise out
    auto w = [&](double x) { return double(k.viscosity_w(static_cast<float>(x))); };
    const double lap = (w(r + e) - 2 * w(r) + w(r - e)) / (e * e) + 2.0 / r * (w(r + e) - w(r - e)) / (2 * e);
    EXPECT_NEAR(k.viscosity_laplacian(static_cast<float>(r)), lap, 0.03 * std::abs(lap));
    EXPECT_GT(k.viscosity_laplacian(static_cast<float>(r)), 0.0f);
  }
}

TEST_P(KernelTest, CohesionIsRepulsiveNearAndAttractiveFar) {
  // Akinci 2013: C < 0 close in (repulsion keeps particles apart), C > 0 beyond about h/4... h/2.
  const Kernels k = Kernels::make(GetParam());
  EXPECT_LT(k.cohesion_c(0.05f * k.h), 0.0f);
  EXPECT_GT(k.cohesion_c(0.6f * k.h), 0.0f);
  // Continuous at h/2.
  EXPECT_NEAR(k.cohesion_c(0.5f * k.h - 1e-6f * k.h), k.cohesion_c(0.5f * k.h + 1e-6f * k.h),
              1e-3 * std::abs(k.cohesion_c(0.5f * k.h)));
}

INSTANTIATE_TEST_SUITE_P(Radii, KernelTest, ::testing::Values(0.002f, 0.02f, 1.0f));

}  // namespace
