#include "xf/skin/spectra.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <system_error>

#include "embedded_data.hpp"

namespace xf::skin {

namespace {

[[noreturn]] void fail(std::string_view source, std::size_t line, const std::string& what) {
  throw SpectraError(std::string(source) + ":" + std::to_string(line) + ": " + what);
}

std::vector<std::string_view> split(std::string_view line, char separator) {
  std::vector<std::string_view> fields;
  std::size_t start = 0;
  while (true) {
    const std::size_t end = line.find(separator, start);
    fields.push_back(line.substr(start, end == std::string_view::npos ? std::string_view::npos : end - start));
    if (end == std::string_view::npos) break;
    start = end + 1;
  }
  return fields;
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '\r')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

double parse_number(std::string_view field, std::string_view source, std::size_t line) {
  const std::string_view t = trim(field);
  double value = 0.0;
  const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), value);
  if (t.empty() || ec != std::errc{} || end != t.data() + t.size() || !std::isfinite(value))
    fail(source, line, "expected a number, got '" + std::string(t) + "'");
  return value;
}

}  // namespace

double SpectrumTable::at(std::size_t column, double nm) const {
  if (column >= values.size()) throw SpectraError(source + ": no column " + std::to_string(column));
  if (wavelength_nm.empty() || !(nm >= wavelength_nm.front() && nm <= wavelength_nm.back()))
    throw SpectraError(source + ": wavelength " + std::to_string(nm) + " nm outside the table's range");
  const auto upper = std::lower_bound(wavelength_nm.begin(), wavelength_nm.end(), nm);
  const auto i = static_cast<std::size_t>(upper - wavelength_nm.begin());
  if (wavelength_nm[i] == nm) return values[column][i];
  const double t = (nm - wavelength_nm[i - 1]) / (wavelength_nm[i] - wavelength_nm[i - 1]);
  return values[column][i - 1] + t * (values[column][i] - values[column][i - 1]);
}

SpectrumTable parse_spectrum_table(std::string_view text, std::string_view source, char separator,
                                   std::size_t header_rows, std::size_t value_columns) {
  SpectrumTable table;
  table.source = std::string(source);
  table.values.resize(value_columns);
  std::size_t line_number = 0;
  std::size_t pos = 0;
  while (pos < text.size()) {
    const std::size_t end = std::min(text.find('\n', pos), text.size());
    const std::string_view line = trim(text.substr(pos, end - pos));
    pos = end + 1;
    ++line_number;
    if (line_number <= header_rows) {
      if (line_number == 1) {
        const auto names = split(line, separator);
        if (names.size() != value_columns + 1)
          fail(
              source, line_number,
              "header has " + std::to_string(names.size()) + " columns, expected " + std::to_string(value_columns + 1));
        for (std::size_t c = 1; c < names.size(); ++c) table.column_names.emplace_back(trim(names[c]));
      }
      continue;
    }
    if (line.empty()) {
      // Only trailing blank lines are allowed: a gap inside the table means a damaged file.
      if (trim(text.substr(std::min(pos, text.size()))).empty()) break;
      fail(source, line_number, "blank line inside the table");
    }
    const auto fields = split(line, separator);
    if (fields.size() != value_columns + 1)
      fail(source, line_number,
           "row has " + std::to_string(fields.size()) + " fields, expected " + std::to_string(value_columns + 1));
    const double nm = parse_number(fields[0], source, line_number);
    if (!table.wavelength_nm.empty() && nm <= table.wavelength_nm.back())
      fail(source, line_number,
           "wavelengths must increase (" + std::to_string(nm) + " nm after " +
               std::to_string(table.wavelength_nm.back()) + " nm)");
    table.wavelength_nm.push_back(nm);
    for (std::size_t c = 0; c < value_columns; ++c)
      table.values[c].push_back(parse_number(fields[c + 1], source, line_number));
  }
  if (line_number < header_rows) fail(source, line_number, "missing header rows");
  if (table.wavelength_nm.size() < 2) fail(source, line_number, "fewer than two data rows");
  return table;
}

std::string_view embedded_file(std::string_view name) {
  for (const auto& f : detail::embedded_files())
    if (f.name == name) return {f.data, f.size};
  throw SpectraError("no embedded skin data file '" + std::string(name) + "'");
}

std::vector<std::string_view> embedded_file_names() {
  std::vector<std::string_view> names;
  for (const auto& f : detail::embedded_files()) names.push_back(f.name);
  return names;
}

const SpectralData& embedded_spectra() {
  static const SpectralData data = [] {
    SpectralData d;
    constexpr std::string_view hb = "prahl_hemoglobin_molar_extinction.tsv";
    constexpr std::string_view cmf = "CIE_xyz_1931_2deg.csv";
    constexpr std::string_view d65 = "CIE_std_illum_D65.csv";
    // Prahl's table has two header rows (names, then units); the CIE files one.
    d.hemoglobin = parse_spectrum_table(embedded_file(hb), hb, '\t', 2, 2);
    d.cmf = parse_spectrum_table(embedded_file(cmf), cmf, ',', 1, 3);
    d.d65 = parse_spectrum_table(embedded_file(d65), d65, ',', 1, 1);
    return d;
  }();
  return data;
}

}  // namespace xf::skin
