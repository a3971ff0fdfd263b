// Embedded data and the colour pipeline: the check values of modules/skin/data/SOURCES.md, parser
// errors, the D65 white point, sRGB and CIELAB conversions.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <xf/skin/color.hpp>
#include <xf/skin/skin_model.hpp>
#include <xf/skin/spectra.hpp>

namespace {

using namespace xf::skin;

TEST(SkinData, AllFilesEmbeddedWithSources) {
  const auto names = embedded_file_names();
  for (const char* n :
       {"prahl_hemoglobin_molar_extinction.tsv", "CIE_xyz_1931_2deg.csv", "CIE_std_illum_D65.csv", "SOURCES.md"})
    EXPECT_NE(std::find(names.begin(), names.end(), n), names.end()) << n;
  EXPECT_NE(embedded_file("SOURCES.md").find("Prahl"), std::string_view::npos);
  EXPECT_THROW((void)embedded_file("nope.csv"), SpectraError);
}

TEST(SkinData, TablesHaveTheirPublishedRanges) {
  const SpectralData& d = embedded_spectra();
  EXPECT_EQ(d.hemoglobin.first_nm(), 250.0);
  EXPECT_EQ(d.hemoglobin.last_nm(), 1000.0);
  EXPECT_EQ(d.cmf.first_nm(), 360.0);
  EXPECT_EQ(d.cmf.last_nm(), 830.0);
  EXPECT_EQ(d.d65.first_nm(), 300.0);
  EXPECT_EQ(d.d65.last_nm(), 830.0);
  EXPECT_DOUBLE_EQ(d.d65.at(0, 560.0), 100.0);  // "D65(560) = 100"
  EXPECT_EQ(d.cmf.column_names.size(), 3u);
}

// SOURCES.md: at 150 g/L, in mm^-1: 542 nm oxy 28.5 / deoxy 25.8; 576 nm 29.7 / 21.5;
// 600 nm 1.71 / 7.86; 660 nm 0.17 / 1.73 (printed to 3 significant figures).
TEST(SkinData, WholeBloodAbsorptionMatchesSourcesCheckValues) {
  const SpectrumTable& hb = embedded_spectra().hemoglobin;
  struct Check {
    double nm, oxy, deoxy;
  };
  for (const Check c :
       {Check{542, 28.5, 25.8}, Check{576, 29.7, 21.5}, Check{600, 1.71, 7.86}, Check{660, 0.17, 1.73}}) {
    const double oxy = blood_absorption_per_mm(hb.at(0, c.nm));
    const double deoxy = blood_absorption_per_mm(hb.at(1, c.nm));
    EXPECT_NEAR(oxy, c.oxy, 0.006 * c.oxy + 0.005) << c.nm;
    EXPECT_NEAR(deoxy, c.deoxy, 0.006 * c.deoxy + 0.005) << c.nm;
  }
}

TEST(SkinData, AbsorptionLawsInMillimetres) {
  const SkinModel model;
  const auto& w = model.wavelengths();
  const auto& k = model.coefficients();
  for (std::size_t i = 0; i < w.size(); i += 10) {
    const double nm = w[i];
    // Baseline: Jacques' cm^-1 form divided by 10 is the seed's eq. 15 in mm^-1.
    EXPECT_NEAR(k.baseline[i], (0.244 + 85.3 * std::exp(-(nm - 154.0) / 66.2)) / 10.0, 1e-12);
    // Melanin: Jacques' cm^-1 laws (6.6e11 λ^-3.33, 2.9e15 λ^-4.75) / 10.
    EXPECT_NEAR(k.eumelanin[i], 6.6e11 * std::pow(nm, -3.33) / 10.0, 1e-9 * k.eumelanin[i]);
    EXPECT_NEAR(k.pheomelanin[i], 2.9e15 * std::pow(nm, -4.75) / 10.0, 1e-9 * k.pheomelanin[i]);
  }
  // Orders of magnitude that say the units are right: melanin tens of mm^-1 in the blue-green,
  // baseline well under 1 mm^-1 in the visible, scattering a few mm^-1 (Jacques 2013: 46 cm^-1 at 500 nm).
  const std::size_t at500 = 24;  // 380 + 24 * 5
  ASSERT_EQ(w[at500], 500.0);
  EXPECT_GT(k.eumelanin[at500], 30.0);
  EXPECT_LT(k.eumelanin[at500], 150.0);
  EXPECT_LT(k.baseline[at500], 0.2);
  EXPECT_NEAR(k.reduced_scattering[at500], 4.60, 1e-12);
}

TEST(SkinData, ParserReportsFileAndLine) {
  const auto expect_error = [](std::string_view text, const char* fragment) {
    try {
      (void)parse_spectrum_table(text, "t.csv", ',', 1, 1);
      ADD_FAILURE() << "no error for: " << text;
    } catch (const SpectraError& e) {
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
  };
  expect_error("nm,P\n400,1\n401,x\n", "t.csv:3: expected a number");
  expect_error("nm,P\n400,1\n399,2\n", "t.csv:3: wavelengths must increase");
  expect_error("nm,P\n400,1,2\n401,2\n", "t.csv:2: row has 3 fields");
  expect_error("nm\n400\n401\n", "t.csv:1: header has 1 columns");
  expect_error("nm,P\n400,1\n\n401,2\n", "t.csv:3: blank line inside");
  expect_error("nm,P\n400,1\n", "fewer than two data rows");
  expect_error("nm,P\n400,nan\n401,1\n", "expected a number");
  expect_error("", "missing header");
  // CR line ends and trailing blank lines are fine.
  const SpectrumTable t = parse_spectrum_table("nm,P\r\n400,1\r\n402,3\r\n\r\n", "t.csv", ',', 1, 1);
  EXPECT_DOUBLE_EQ(t.at(0, 401.0), 2.0);
  EXPECT_THROW((void)t.at(0, 399.0), SpectraError);
  EXPECT_THROW((void)t.at(0, std::nan("")), SpectraError);
  EXPECT_THROW((void)t.at(3, 400.0), SpectraError);
}

// SOURCES.md: D65 against the CMFs gives xy = (0.31273, 0.32902) and, through the IEC 61966-2-1
// matrix, linear sRGB (1.0000, 1.0001, 0.9998) for Y = 1.
TEST(SkinColor, D65WhitePoint) {
  const Colorimetry full(embedded_spectra(), 360.0, 830.0, 1.0);
  const glm::dvec3 w = full.white();
  EXPECT_DOUBLE_EQ(w.y, 1.0);
  const double sum = w.x + w.y + w.z;
  EXPECT_NEAR(w.x / sum, 0.31273, 5e-6);
  EXPECT_NEAR(w.y / sum, 0.32902, 5e-6);
  const glm::dvec3 rgb = xyz_to_linear_srgb(w);
  EXPECT_NEAR(rgb.x, 1.0000, 5e-5);
  EXPECT_NEAR(rgb.y, 1.0001, 5e-5);
  EXPECT_NEAR(rgb.z, 0.9998, 5e-5);
  // The model's own 380–780 nm, 5 nm grid stays within 1e-3 of that white, and a perfect reflector
  // is L* = 100, a* = b* = 0 against the grid's own white.
  const SkinModel model;
  const glm::dvec3 g = model.colorimetry().white();
  EXPECT_NEAR(g.x / (g.x + g.y + g.z), 0.31273, 1e-3);
  EXPECT_NEAR(g.y / (g.x + g.y + g.z), 0.32902, 1e-3);
  const std::vector<double> ones(model.samples(), 1.0);
  const SkinColor white = model.color_of_xyz(model.colorimetry().xyz(ones));
  EXPECT_NEAR(white.lab.x, 100.0, 1e-9);
  EXPECT_NEAR(white.lab.y, 0.0, 1e-9);
  EXPECT_NEAR(white.lab.z, 0.0, 1e-9);
  EXPECT_NEAR(white.srgb.x, 1.0, 1e-3);
}

TEST(SkinColor, SrgbTransferAndMatrices) {
  EXPECT_NEAR(srgb_encode(0.0031308), 0.04045, 1e-5);
  EXPECT_DOUBLE_EQ(srgb_encode(1.0), 1.0);
  EXPECT_DOUBLE_EQ(srgb_encode(0.0), 0.0);
  EXPECT_NEAR(srgb_encode(0.5), 0.735357, 1e-5);
  EXPECT_DOUBLE_EQ(srgb_encode(2.0), 1.0);  // clipped
  EXPECT_DOUBLE_EQ(srgb_encode(-1.0), 0.0);
  for (double v = 0.0; v <= 1.0; v += 0.05) EXPECT_NEAR(srgb_decode(srgb_encode(v)), v, 1e-12);
  const glm::dvec3 xyz{0.3, 0.25, 0.2};
  const glm::dvec3 back = linear_srgb_to_xyz(xyz_to_linear_srgb(xyz));
  EXPECT_NEAR(back.x, xyz.x, 1e-12);
  EXPECT_NEAR(back.z, xyz.z, 1e-12);
}

TEST(SkinColor, LabAndIta) {
  const glm::dvec3 white{0.95047, 1.0, 1.08883};
  const glm::dvec3 grey = xyz_to_lab(0.18 * white, white);
  EXPECT_NEAR(grey.x, 49.496, 1e-3);
  EXPECT_NEAR(grey.y, 0.0, 1e-9);
  // Dark end of CIELAB's piecewise curve: L* = 903.3 Y for Y <= 0.008856.
  EXPECT_NEAR(xyz_to_lab(0.001 * white, white).x, 0.9033, 1e-3);
  EXPECT_NEAR(ita_degrees({50.0 + 10.0, 0.0, 10.0}), 45.0, 1e-12);
  EXPECT_NEAR(ita_degrees({50.0 - 10.0, 0.0, 10.0}), -45.0, 1e-12);
  EXPECT_EQ(ita_class(56.0), ItaClass::very_light);
  EXPECT_EQ(ita_class(55.0), ItaClass::light);
  EXPECT_EQ(ita_class(41.0), ItaClass::intermediate);
  EXPECT_EQ(ita_class(28.0), ItaClass::tan);
  EXPECT_EQ(ita_class(10.0), ItaClass::brown);
  EXPECT_EQ(ita_class(-30.0), ItaClass::dark);
  EXPECT_DOUBLE_EQ(delta_e76({1, 2, 3}, {1, 2, 3}), 0.0);
  EXPECT_DOUBLE_EQ(delta_e76({0, 0, 0}, {3, 4, 0}), 5.0);
}

TEST(SkinColor, ColorimetryRejectsBadGrids) {
  EXPECT_THROW(Colorimetry(embedded_spectra(), 380.0, 780.0, 0.0), SpectraError);
  EXPECT_THROW(Colorimetry(embedded_spectra(), 780.0, 380.0, 5.0), SpectraError);
  EXPECT_THROW(Colorimetry(embedded_spectra(), 200.0, 780.0, 5.0), SpectraError);  // outside the CMFs
  const Colorimetry c(embedded_spectra(), 380.0, 780.0, 10.0);
  EXPECT_EQ(c.size(), 41u);
  EXPECT_THROW((void)c.xyz(std::vector<double>(40, 0.5)), std::invalid_argument);
}

}  // namespace
