#include "xf/skin/color.hpp"

#include <cmath>
#include <numbers>
#include <string>

namespace xf::skin {

Colorimetry::Colorimetry(const SpectralData& data, double first_nm, double last_nm, double step_nm) {
  if (!(step_nm > 0.0) || !(last_nm >= first_nm))
    throw SpectraError("colorimetry grid: need step > 0 and last >= first (got " + std::to_string(first_nm) + ".." +
                       std::to_string(last_nm) + " step " + std::to_string(step_nm) + ")");
  const auto n = static_cast<std::size_t>(std::floor((last_nm - first_nm) / step_nm + 1e-9)) + 1;
  wavelength_nm_.reserve(n);
  weights_.reserve(n);
  glm::dvec3 sum{0.0};
  for (std::size_t i = 0; i < n; ++i) {
    const double nm = first_nm + static_cast<double>(i) * step_nm;
    const double s = data.d65.at(0, nm);
    const glm::dvec3 w{s * data.cmf.at(0, nm), s * data.cmf.at(1, nm), s * data.cmf.at(2, nm)};
    wavelength_nm_.push_back(nm);
    weights_.push_back(w);
    sum += w;
  }
  // Normalise by the white's Y (the step cancels in the ratio, so it is left out).
  for (auto& w : weights_) w /= sum.y;
  white_ = sum / sum.y;
}

glm::dvec3 Colorimetry::xyz(std::span<const double> reflectance) const {
  if (reflectance.size() != weights_.size())
    throw std::invalid_argument("Colorimetry::xyz: spectrum has " + std::to_string(reflectance.size()) +
                                " samples, grid has " + std::to_string(weights_.size()));
  glm::dvec3 xyz{0.0};
  for (std::size_t i = 0; i < weights_.size(); ++i) xyz += reflectance[i] * weights_[i];
  return xyz;
}

namespace {
// IEC 61966-2-1 XYZ → linear sRGB. glm matrices are column-major: each group of three below is one
// column of the printed matrix.
const glm::dmat3 xyz_to_rgb{3.2406, -0.9689, 0.0557, -1.5372, 1.8758, -0.2040, -0.4986, 0.0415, 1.0570};
// Its exact inverse (not the separately rounded printed one), so XYZ → RGB → XYZ is the identity
// and table errors are never confused with matrix rounding.
const glm::dmat3 rgb_to_xyz = glm::inverse(xyz_to_rgb);
}  // namespace

glm::dvec3 xyz_to_linear_srgb(glm::dvec3 xyz) { return xyz_to_rgb * xyz; }
glm::dvec3 linear_srgb_to_xyz(glm::dvec3 rgb) { return rgb_to_xyz * rgb; }

double srgb_encode(double linear) {
  const double c = std::fmin(1.0, std::fmax(0.0, linear));
  return c <= 0.0031308 ? 12.92 * c : 1.055 * std::pow(c, 1.0 / 2.4) - 0.055;
}

glm::dvec3 srgb_encode(glm::dvec3 linear) {
  return {srgb_encode(linear.x), srgb_encode(linear.y), srgb_encode(linear.z)};
}

double srgb_decode(double encoded) {
  const double c = std::fmin(1.0, std::fmax(0.0, encoded));
  return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}

namespace {
double lab_f(double t) {
  constexpr double delta = 6.0 / 29.0;
  return t > delta * delta * delta ? std::cbrt(t) : t / (3.0 * delta * delta) + 4.0 / 29.0;
}
}  // namespace

glm::dvec3 xyz_to_lab(glm::dvec3 xyz, glm::dvec3 white) {
  const double fx = lab_f(xyz.x / white.x), fy = lab_f(xyz.y / white.y), fz = lab_f(xyz.z / white.z);
  return {116.0 * fy - 16.0, 500.0 * (fx - fy), 200.0 * (fy - fz)};
}

double delta_e76(glm::dvec3 lab1, glm::dvec3 lab2) { return glm::length(lab1 - lab2); }

double ita_degrees(glm::dvec3 lab) { return std::atan2(lab.x - 50.0, lab.z) * 180.0 / std::numbers::pi; }

ItaClass ita_class(double ita) {
  if (ita > 55.0) return ItaClass::very_light;
  if (ita > 41.0) return ItaClass::light;
  if (ita > 28.0) return ItaClass::intermediate;
  if (ita > 10.0) return ItaClass::tan;
  if (ita > -30.0) return ItaClass::brown;
  return ItaClass::dark;
}

const char* ita_class_name(ItaClass c) {
  switch (c) {
    case ItaClass::very_light:
      return "very light";
    case ItaClass::light:
      return "light";
    case ItaClass::intermediate:
      return "intermediate";
    case ItaClass::tan:
      return "tan";
    case ItaClass::brown:
      return "brown";
    case ItaClass::dark:
      return "dark";
  }
  return "?";
}

}  // namespace xf::skin
