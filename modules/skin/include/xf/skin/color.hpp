#pragma once
// Spectrum → CIE XYZ (CIE 1931 2° observer, illuminant D65) → linear sRGB → sRGB (IEC 61966-2-1),
// and XYZ → CIELAB (CIE 15, D65 white of the same integration) with the ITA° skin-tone angle.
#include <glm/glm.hpp>
#include <span>
#include <vector>

#include "xf/skin/spectra.hpp"

namespace xf::skin {

// Weights for integrating a reflectance spectrum sampled on a uniform wavelength grid:
// XYZ = sum_i R(lambda_i) * weight_i, normalised so a perfect white reflector has Y = 1.
class Colorimetry {
 public:
  // Grid first_nm, first_nm + step_nm, ..., last_nm (inclusive); SpectraError if the data does
  // not cover it or the grid is empty.
  Colorimetry(const SpectralData& data, double first_nm, double last_nm, double step_nm);

  [[nodiscard]] const std::vector<double>& wavelengths() const { return wavelength_nm_; }
  [[nodiscard]] std::size_t size() const { return wavelength_nm_.size(); }
  [[nodiscard]] const std::vector<glm::dvec3>& weights() const { return weights_; }
  // XYZ of the perfect white reflector (R = 1 everywhere): D65's white, Y = 1.
  [[nodiscard]] glm::dvec3 white() const { return white_; }
  // `reflectance` must have size() samples.
  [[nodiscard]] glm::dvec3 xyz(std::span<const double> reflectance) const;

 private:
  std::vector<double> wavelength_nm_;
  std::vector<glm::dvec3> weights_;
  glm::dvec3 white_{0.0};
};

// IEC 61966-2-1 (sRGB) XYZ → linear RGB matrix as printed there (4 decimals), and its exact inverse.
glm::dvec3 xyz_to_linear_srgb(glm::dvec3 xyz);
glm::dvec3 linear_srgb_to_xyz(glm::dvec3 rgb);
// The sRGB transfer function (piecewise: linear below 0.0031308, 1/2.4 power above); input is
// clamped to [0, 1] first (out-of-gamut values are clipped, not wrapped).
double srgb_encode(double linear);
glm::dvec3 srgb_encode(glm::dvec3 linear);
double srgb_decode(double encoded);

glm::dvec3 xyz_to_lab(glm::dvec3 xyz, glm::dvec3 white);  // (L*, a*, b*)
double delta_e76(glm::dvec3 lab1, glm::dvec3 lab2);
// Individual typology angle ITA° = atan((L* - 50) / b*) in degrees (Chardon et al. 1991), the
// skin-colour classification used for Fitzpatrick-like classes. For b* <= 0 (not skin) the angle is
// taken from atan2 so it stays defined.
double ita_degrees(glm::dvec3 lab);

enum class ItaClass { very_light, light, intermediate, tan, brown, dark };
// Del Bino et al. (2006) classes: very light > 55°, light 41–55°, intermediate 28–41°,
// tan 10–28°, brown −30–10°, dark < −30°.
ItaClass ita_class(double ita_deg);
const char* ita_class_name(ItaClass c);

}  // namespace xf::skin
