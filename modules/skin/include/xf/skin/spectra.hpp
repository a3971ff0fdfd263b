#pragma once
// Measured spectra the skin model stands on, carried in modules/skin/data/ with their sources
// (data/SOURCES.md) and embedded in the library at build time:
//   - prahl_hemoglobin_molar_extinction.tsv: molar extinction of HbO2 and Hb (Prahl, OMLC), cm^-1/M
//   - CIE_xyz_1931_2deg.csv: CIE 1931 2° colour-matching functions
//   - CIE_std_illum_D65.csv: CIE standard illuminant D65 (relative power, D65(560) = 100)
// The text is parsed on first use; a malformed table is a SpectraError naming file and line.
#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace xf::skin {

struct SpectraError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// A table of spectra sampled at increasing wavelengths: column c's value at wavelength_nm[i] is
// values[c][i].
struct SpectrumTable {
  std::string source;                     // file name it was parsed from
  std::vector<std::string> column_names;  // value columns (the header's names after "wavelength")
  std::vector<double> wavelength_nm;
  std::vector<std::vector<double>> values;

  // Linear interpolation of column `column` at `nm`; SpectraError outside the sampled range.
  [[nodiscard]] double at(std::size_t column, double nm) const;
  [[nodiscard]] double first_nm() const { return wavelength_nm.front(); }
  [[nodiscard]] double last_nm() const { return wavelength_nm.back(); }
};

// Parses delimited text: `header_rows` lines of headers (the first names the columns), then rows
// of `1 + value_columns` numbers, wavelengths strictly increasing. Blank trailing lines and CR line
// ends are accepted; anything else malformed throws SpectraError("<source>:<line>: ...").
SpectrumTable parse_spectrum_table(std::string_view text, std::string_view source, char separator,
                                   std::size_t header_rows, std::size_t value_columns);

struct SpectralData {
  SpectrumTable hemoglobin;  // columns: HbO2, Hb molar extinction [cm^-1 / (mol/L)]
  SpectrumTable cmf;         // columns: xbar, ybar, zbar
  SpectrumTable d65;         // column: relative spectral power
};

// The embedded data, parsed once (thread-safe static initialisation).
const SpectralData& embedded_spectra();

// Raw text of an embedded file by name ("SOURCES.md", ...); SpectraError if there is none.
std::string_view embedded_file(std::string_view name);
std::vector<std::string_view> embedded_file_names();

}  // namespace xf::skin
