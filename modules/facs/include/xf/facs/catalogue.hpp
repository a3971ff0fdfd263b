#pragma once
// The FACS catalogue: every main action unit (Ekman, Friesen & Hager 2002, "Facial Action Coding
// System: The Manual"), the head/eye/miscellaneous codes rigs use, their names, muscular basis and
// default timing, plus parsing of FACS notation ("12", "AU12", "R12", "12R", "AU12_L", "12C",
// "AD19", "M61") and the A–E intensity letters.
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

#include <components/au_pose.hpp>

namespace xf::facs {

// Any bad input to this module (unknown AU code, malformed JSON preset, ...) throws this, with a
// message that names what was wrong and where.
struct FacsError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

enum class CodeKind : std::uint8_t { au, ad, eye };  // "AU12", "AD19" (action descriptor), "M61" (eye position)

enum class Side : std::uint8_t { left = 0, right = 1, both = 2 };

struct AuInfo {
  CodeKind kind;
  std::uint16_t number;    // 12 for AU12, 19 for AD19, 61 for M61
  std::string_view name;   // FACS name ("Lip Corner Puller")
  std::string_view basis;  // muscular basis / what moves
  float onset_s;           // default rise time to apex
  float offset_s;          // default fall time back to neutral
  bool bilateral_only;     // true where a side makes no sense (jaw, gaze codes are directional)
};

inline constexpr std::size_t au_count = au_catalogue_size;

// In catalogue order: AUs ascending, then ADs, then the eye codes. Index = slot / 2 in AuPose.
const std::array<AuInfo, au_count>& catalogue();

// "AU12", "AD19", "M61".
std::string au_label(std::size_t au_index);
// Catalogue index for a kind and number, or nullopt.
std::optional<std::size_t> find_au(CodeKind kind, unsigned number);
// Catalogue index for a label; throws FacsError for unknown codes.
std::size_t au_index(std::string_view label);

// FACS intensity letters. A game uses 0..1; the manual scores A (trace), B (slight), C (marked or
// pronounced), D (severe or extreme), E (maximum). We map them to 0.2, 0.4, 0.6, 0.8, 1.0 — the
// linear 1–5 scale automated coders (e.g. OpenFace) use, divided by 5 — and read an intensity back
// as the letter whose value is nearest (bands 0–0.3 A, 0.3–0.5 B, 0.5–0.7 C, 0.7–0.9 D, 0.9–1 E).
float letter_intensity(char letter);     // throws FacsError for anything but A–E (either case)
char intensity_letter(float intensity);  // '0' for zero (not scored)

// A parsed FACS code: "R12C" = AU12, right side, intensity C.
struct AuCode {
  std::size_t au = 0;  // catalogue index
  Side side = Side::both;
  std::optional<float> intensity;  // from a trailing letter, if any
};
// Accepts an optional "AU"/"AD"/"M" prefix (case-insensitive, "AU" assumed for plain numbers), an
// optional side prefix "L"/"R" (FACS style) or suffix "L"/"R"/"_L"/"_R", leading zeros ("AU01"),
// and an optional trailing intensity letter A–E. Throws FacsError naming the code otherwise.
AuCode parse_au_code(std::string_view code);

// "CODE:X" as in the CLI's `--au 12R:0.8` (X a number 0..1 or a letter A–E).
struct AuSetting {
  AuCode code;
  float intensity = 0.0f;
};
AuSetting parse_au_setting(std::string_view text);

}  // namespace xf::facs
