#include "xf/facs/catalogue.hpp"

#include <cctype>
#include <charconv>
#include <cmath>

namespace xf::facs {

namespace {

// Timing: spontaneous facial actions rise to apex in roughly 0.1–0.5 s and fall back more slowly
// (Ekman & Friesen 1982, "Felt, false, and miserable smiles"; Schmidt, Ambadar, Cohn & Reed 2006,
// "Movement differences between deliberate and spontaneous facial expressions: zygomaticus major
// action in smiling", who measure smile onsets of about 0.5 s; Cohn & Schmidt 2004). Lid actions are
// the fastest (a blink closes in about 0.1 s and reopens in about 0.15–0.2 s: VanderWerf et al. 2003,
// "Eyelid movements: behavioral studies of blinking in humans"); jaw and lip-corner actions are the
// slowest. The values below sit in those ranges; a game can scale them per character.
constexpr std::array<AuInfo, au_count> kCatalogue{{
    {CodeKind::au, 1, "Inner Brow Raiser", "frontalis, pars medialis", 0.20f, 0.40f, false},
    {CodeKind::au, 2, "Outer Brow Raiser", "frontalis, pars lateralis", 0.20f, 0.40f, false},
    {CodeKind::au, 4, "Brow Lowerer", "corrugator supercilii, depressor supercilii, procerus", 0.25f, 0.50f, false},
    {CodeKind::au, 5, "Upper Lid Raiser", "levator palpebrae superioris", 0.12f, 0.30f, false},
    {CodeKind::au, 6, "Cheek Raiser", "orbicularis oculi, pars orbitalis", 0.30f, 0.60f, false},
    {CodeKind::au, 7, "Lid Tightener", "orbicularis oculi, pars palpebralis", 0.15f, 0.35f, false},
    {CodeKind::au, 9, "Nose Wrinkler", "levator labii superioris alaeque nasi", 0.25f, 0.50f, false},
    {CodeKind::au, 10, "Upper Lip Raiser", "levator labii superioris, caput infraorbitalis", 0.25f, 0.50f, false},
    {CodeKind::au, 11, "Nasolabial Deepener", "zygomaticus minor", 0.30f, 0.50f, false},
    {CodeKind::au, 12, "Lip Corner Puller", "zygomaticus major", 0.35f, 0.70f, false},
    {CodeKind::au, 13, "Sharp Lip Puller", "levator anguli oris (caninus)", 0.30f, 0.60f, false},
    {CodeKind::au, 14, "Dimpler", "buccinator", 0.30f, 0.50f, false},
    {CodeKind::au, 15, "Lip Corner Depressor", "depressor anguli oris (triangularis)", 0.30f, 0.60f, false},
    {CodeKind::au, 16, "Lower Lip Depressor", "depressor labii inferioris", 0.25f, 0.45f, false},
    {CodeKind::au, 17, "Chin Raiser", "mentalis", 0.30f, 0.50f, false},
    {CodeKind::au, 18, "Lip Pucker", "incisivii labii superioris and inferioris", 0.30f, 0.50f, false},
    {CodeKind::au, 20, "Lip Stretcher", "risorius with platysma", 0.20f, 0.45f, false},
    {CodeKind::au, 22, "Lip Funneler", "orbicularis oris", 0.30f, 0.50f, false},
    {CodeKind::au, 23, "Lip Tightener", "orbicularis oris", 0.20f, 0.40f, false},
    {CodeKind::au, 24, "Lip Pressor", "orbicularis oris", 0.20f, 0.40f, false},
    {CodeKind::au, 25, "Lips Part", "depressor labii inferioris, or relaxation of mentalis or orbicularis oris", 0.15f,
     0.30f, false},
    {CodeKind::au, 26, "Jaw Drop", "masseter; relaxed temporalis and internal pterygoid", 0.25f, 0.40f, true},
    {CodeKind::au, 27, "Mouth Stretch", "pterygoids, digastric", 0.30f, 0.50f, true},
    {CodeKind::au, 28, "Lip Suck", "orbicularis oris", 0.30f, 0.50f, false},
    {CodeKind::au, 38, "Nostril Dilator", "nasalis, pars alaris", 0.30f, 0.50f, false},
    {CodeKind::au, 39, "Nostril Compressor", "nasalis, pars transversa, and depressor septi nasi", 0.30f, 0.50f, false},
    {CodeKind::au, 41, "Lid Droop", "relaxation of levator palpebrae superioris", 0.40f, 0.50f, false},
    {CodeKind::au, 42, "Slit", "orbicularis oculi", 0.30f, 0.40f, false},
    {CodeKind::au, 43, "Eyes Closed", "relaxation of levator palpebrae superioris; orbicularis oculi, pars palpebralis",
     0.20f, 0.30f, false},
    {CodeKind::au, 44, "Squint", "orbicularis oculi, pars palpebralis", 0.20f, 0.40f, false},
    {CodeKind::au, 45, "Blink", "relaxation of levator palpebrae superioris; orbicularis oculi, pars palpebralis",
     0.10f, 0.15f, false},
    {CodeKind::au, 46, "Wink",
     "relaxation of levator palpebrae superioris; orbicularis oculi, pars palpebralis (one eye)", 0.10f, 0.20f, false},
    {CodeKind::ad, 19, "Tongue Show", "tongue out", 0.30f, 0.40f, true},
    {CodeKind::ad, 29, "Jaw Thrust", "jaw pushed forward", 0.30f, 0.40f, true},
    // Jaw sideways and the gaze codes are directional: their left/right slots mean "towards the
    // character's left/right", which is how the rig map reads them.
    {CodeKind::ad, 30, "Jaw Sideways", "jaw moved to one side (left slot: towards the left)", 0.30f, 0.40f, false},
    {CodeKind::ad, 33, "Cheek Blow", "air blown out, cheeks puffed", 0.40f, 0.50f, false},
    {CodeKind::ad, 34, "Cheek Puff", "cheeks puffed with the lips closed", 0.30f, 0.40f, false},
    {CodeKind::eye, 61, "Eyes Turn Left", "gaze towards the character's left", 0.10f, 0.15f, true},
    {CodeKind::eye, 62, "Eyes Turn Right", "gaze towards the character's right", 0.10f, 0.15f, true},
    {CodeKind::eye, 63, "Eyes Up", "gaze up", 0.10f, 0.15f, true},
    {CodeKind::eye, 64, "Eyes Down", "gaze down", 0.10f, 0.15f, true},
}};

constexpr std::string_view prefix_of(CodeKind k) {
  switch (k) {
    case CodeKind::au:
      return "AU";
    case CodeKind::ad:
      return "AD";
    case CodeKind::eye:
      return "M";
  }
  return "AU";
}

char upper(char c) { return static_cast<char>(std::toupper(static_cast<unsigned char>(c))); }

[[noreturn]] void bad_code(std::string_view code, std::string_view why) {
  throw FacsError("FACS code '" + std::string(code) + "': " + std::string(why));
}

}  // namespace

const std::array<AuInfo, au_count>& catalogue() { return kCatalogue; }

std::string au_label(std::size_t au_index) {
  const AuInfo& info = kCatalogue.at(au_index);
  return std::string(prefix_of(info.kind)) + std::to_string(info.number);
}

std::optional<std::size_t> find_au(CodeKind kind, unsigned number) {
  for (std::size_t i = 0; i < au_count; ++i)
    if (kCatalogue[i].kind == kind && kCatalogue[i].number == number) return i;
  return std::nullopt;
}

std::size_t au_index(std::string_view label) {
  const AuCode c = parse_au_code(label);
  return c.au;
}

float letter_intensity(char letter) {
  const char u = upper(letter);
  if (u < 'A' || u > 'E') throw FacsError(std::string("FACS intensity letter '") + letter + "': expected A-E");
  return 0.2f * static_cast<float>(u - 'A' + 1);
}

char intensity_letter(float intensity) {
  if (!(intensity > 0.0f)) return '0';
  if (intensity < 0.3f) return 'A';
  if (intensity < 0.5f) return 'B';
  if (intensity < 0.7f) return 'C';
  if (intensity < 0.9f) return 'D';
  return 'E';
}

AuCode parse_au_code(std::string_view code) {
  std::string_view s = code;
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  if (s.empty()) bad_code(code, "empty");

  AuCode out;
  CodeKind kind = CodeKind::au;
  auto starts = [&](std::string_view p) {
    if (s.size() < p.size()) return false;
    for (std::size_t i = 0; i < p.size(); ++i)
      if (upper(s[i]) != p[i]) return false;
    return true;
  };
  auto take_side = [&](char c) -> bool {
    const char u = upper(c);
    if (u == 'L')
      out.side = Side::left;
    else if (u == 'R')
      out.side = Side::right;
    else
      return false;
    return true;
  };
  // FACS writes the side first ("R12"); exporters and games write it last ("12R", "AU12_L").
  if (s.size() > 1 && (upper(s[0]) == 'L' || upper(s[0]) == 'R') &&
      (std::isdigit(static_cast<unsigned char>(s[1])) || upper(s[1]) == 'A' || upper(s[1]) == 'M')) {
    take_side(s[0]);
    s.remove_prefix(1);
  }
  const bool prefixed = starts("AU") || starts("AD") || starts("M");
  if (starts("AU")) {
    s.remove_prefix(2);
  } else if (starts("AD")) {
    kind = CodeKind::ad;
    s.remove_prefix(2);
  } else if (starts("M")) {
    kind = CodeKind::eye;
    s.remove_prefix(1);
  }
  if (!s.empty() && (s.front() == '_' || s.front() == '-')) s.remove_prefix(1);

  std::size_t digits = 0;
  while (digits < s.size() && std::isdigit(static_cast<unsigned char>(s[digits]))) ++digits;
  if (digits == 0) bad_code(code, "expected an action unit number");
  unsigned number = 0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + digits, number);
  if (ec != std::errc{} || ptr != s.data() + digits) bad_code(code, "number out of range");
  s.remove_prefix(digits);

  if (!s.empty() && (s.front() == '_' || s.front() == '-')) s.remove_prefix(1);
  if (!s.empty() && take_side(s.front())) s.remove_prefix(1);
  if (!s.empty()) {
    const char u = upper(s.front());
    if (s.size() != 1 || u < 'A' || u > 'E')
      bad_code(code, "unexpected trailing characters (an intensity is one letter A-E)");
    out.intensity = letter_intensity(u);
  }

  // A bare number is an AU unless only an AD or eye code has it ("30" is AD30, "61" is M61): the
  // numbers of the three kinds never overlap.
  auto idx = find_au(kind, number);
  if (!idx && !prefixed) idx = find_au(CodeKind::ad, number);
  if (!idx && !prefixed) idx = find_au(CodeKind::eye, number);
  if (!idx) bad_code(code, "not in the catalogue (see xf::facs::catalogue())");
  out.au = *idx;
  return out;
}

AuSetting parse_au_setting(std::string_view text) {
  const auto colon = text.rfind(':');
  if (colon == std::string_view::npos)
    throw FacsError("AU setting '" + std::string(text) + "': expected CODE:X, e.g. 12R:0.8");
  AuSetting out;
  out.code = parse_au_code(text.substr(0, colon));
  const std::string_view v = text.substr(colon + 1);
  if (v.size() == 1 && std::isalpha(static_cast<unsigned char>(v[0]))) {
    out.intensity = letter_intensity(v[0]);
    return out;
  }
  float x = 0.0f;
  const auto [ptr, ec] = std::from_chars(v.data(), v.data() + v.size(), x);
  if (ec != std::errc{} || ptr != v.data() + v.size() || !std::isfinite(x) || x < 0.0f || x > 1.0f)
    throw FacsError("AU setting '" + std::string(text) + "': intensity must be a number in 0..1 or a letter A-E");
  out.intensity = x;
  return out;
}

}  // namespace xf::facs
