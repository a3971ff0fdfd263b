#include <algorithm>
#include <array>
#include <cctype>
#include <xf/assets/rig.hpp>

namespace xf {
namespace {

std::string lower_alnum(std::string_view s) {
  std::string out;
  for (char c : s)
    if (std::isalnum(static_cast<unsigned char>(c)))
      out += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

bool ends_with_ci(std::string_view s, std::string_view suffix) {
  if (s.size() < suffix.size()) return false;
  for (std::size_t i = 0; i < suffix.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(s[s.size() - suffix.size() + i])) !=
        std::tolower(static_cast<unsigned char>(suffix[i])))
      return false;
  return true;
}

// Common ARKit -> FACS correspondence (Apple's descriptions against Ekman & Friesen's AUs).
struct AuEntry {
  const char* au;
  std::array<const char*, 2> bases;
};
constexpr std::array<AuEntry, 27> au_table{{
    {"AU1", {"browinnerup", nullptr}},
    {"AU2", {"browouterup", nullptr}},
    {"AU4", {"browdown", nullptr}},
    {"AU5", {"eyewide", nullptr}},
    {"AU6", {"cheeksquint", "cheekraiser"}},
    {"AU7", {"eyesquint", nullptr}},
    {"AU9", {"nosesneer", nullptr}},
    {"AU10", {"mouthupperup", nullptr}},
    {"AU12", {"mouthsmile", nullptr}},
    {"AU14", {"mouthdimple", nullptr}},
    {"AU15", {"mouthfrown", nullptr}},
    {"AU16", {"mouthlowerdown", nullptr}},
    {"AU17", {"mouthshruglower", nullptr}},
    {"AU18", {"mouthpucker", nullptr}},
    {"AU20", {"mouthstretch", nullptr}},
    {"AU22", {"mouthfunnel", nullptr}},
    {"AU23", {"mouthpress", nullptr}},
    {"AU24", {"mouthpress", nullptr}},
    {"AU26", {"jawopen", nullptr}},
    {"AU27", {"jawopen", nullptr}},
    {"AU28", {"mouthrolllower", "mouthrollupper"}},
    {"AU29", {"jawforward", nullptr}},
    {"AU30", {"jawleft", "jawright"}},
    {"AU33", {"cheekpuff", nullptr}},
    {"AU43", {"eyeblink", nullptr}},
    {"AU45", {"eyeblink", nullptr}},
    {"AU61", {"eyelookout", "eyelookin"}},
}};

}  // namespace

TargetName parse_target_name(std::string_view name) {
  // Exporters prefix the blendshape node ("blendShape1.browDown_L"); keep the last dotted part
  // unless the dot is the side separator itself ("browDown.L").
  std::string_view s = name;
  if (const std::size_t dot = s.rfind('.'); dot != std::string_view::npos && dot + 2 < s.size()) s = s.substr(dot + 1);
  TargetName out;
  for (auto [suffix, side] :
       {std::pair{"_left", Side::left}, std::pair{"_right", Side::right}, std::pair{"left", Side::left},
        std::pair{"right", Side::right}, std::pair{"_l", Side::left}, std::pair{"_r", Side::right},
        std::pair{".l", Side::left}, std::pair{".r", Side::right}, std::pair{"-l", Side::left},
        std::pair{"-r", Side::right}, std::pair{" l", Side::left}, std::pair{" r", Side::right}}) {
    if (ends_with_ci(s, suffix) && s.size() > std::string_view(suffix).size()) {
      out.side = side;
      s = s.substr(0, s.size() - std::string_view(suffix).size());
      break;
    }
  }
  out.base = lower_alnum(s);
  // ARKit's jawLeft / mouthRight are centre shapes that move sideways, not sided shapes.
  if ((out.base == "jaw" || out.base == "mouth") && out.side != Side::none &&
      lower_alnum(name).size() <= out.base.size() + 5) {
    out.base = lower_alnum(std::string(s) + (out.side == Side::left ? "left" : "right"));
    out.side = Side::none;
  }
  return out;
}

std::optional<std::size_t> find_target(const std::vector<std::string>& names, std::string_view base, Side side) {
  const std::string want = lower_alnum(base);
  std::optional<std::size_t> any_side;
  for (std::size_t i = 0; i < names.size(); ++i) {
    const TargetName t = parse_target_name(names[i]);
    if (t.base != want) continue;
    if (t.side == side) return i;
    if (side == Side::none && !any_side) any_side = i;
  }
  return any_side;
}

const std::vector<std::string>& arkit52_names() {
  static const std::vector<std::string> names{
      "browDownLeft",      "browDownRight",      "browInnerUp",         "browOuterUpLeft",
      "browOuterUpRight",  "cheekPuff",          "cheekSquintLeft",     "cheekSquintRight",
      "eyeBlinkLeft",      "eyeBlinkRight",      "eyeLookDownLeft",     "eyeLookDownRight",
      "eyeLookInLeft",     "eyeLookInRight",     "eyeLookOutLeft",      "eyeLookOutRight",
      "eyeLookUpLeft",     "eyeLookUpRight",     "eyeSquintLeft",       "eyeSquintRight",
      "eyeWideLeft",       "eyeWideRight",       "jawForward",          "jawLeft",
      "jawOpen",           "jawRight",           "mouthClose",          "mouthDimpleLeft",
      "mouthDimpleRight",  "mouthFrownLeft",     "mouthFrownRight",     "mouthFunnel",
      "mouthLeft",         "mouthLowerDownLeft", "mouthLowerDownRight", "mouthPressLeft",
      "mouthPressRight",   "mouthPucker",        "mouthRight",          "mouthRollLower",
      "mouthRollUpper",    "mouthShrugLower",    "mouthShrugUpper",     "mouthSmileLeft",
      "mouthSmileRight",   "mouthStretchLeft",   "mouthStretchRight",   "mouthUpperUpLeft",
      "mouthUpperUpRight", "noseSneerLeft",      "noseSneerRight",      "tongueOut"};
  return names;
}

RigInfo recognise_rig(const std::vector<std::string>& target_names) {
  RigInfo info;
  std::vector<TargetName> parsed;
  parsed.reserve(target_names.size());
  for (const std::string& n : target_names) parsed.push_back(parse_target_name(n));
  auto has = [&](const std::string& base, Side side) {
    return std::any_of(parsed.begin(), parsed.end(), [&](const TargetName& t) {
      // A rig may split a centre shape (browInnerUp -> browInnerUp_L/_R): that counts as present.
      return t.base == base && (t.side == side || side == Side::none);
    });
  };
  std::size_t found = 0;
  for (const std::string& n : arkit52_names()) {
    const TargetName t = parse_target_name(n);
    if (has(t.base, t.side))
      ++found;
    else
      info.arkit_missing.push_back(n);
  }
  std::size_t facs = 0;
  for (const std::string& n : target_names) {
    const std::string l = lower_alnum(n);
    if (l.size() >= 3 && l.rfind("au", 0) == 0 && std::isdigit(static_cast<unsigned char>(l[2]))) ++facs;
  }
  // Three quarters of ARKit's 52 is a deliberate ARKit rig (ICT has 51 of them).
  if (found * 4 >= arkit52_names().size() * 3) {
    info.convention = "arkit52";
    for (const AuEntry& e : au_table) {
      const bool ok =
          std::any_of(e.bases.begin(), e.bases.end(), [&](const char* b) { return b && has(b, Side::none); });
      if (ok) info.aus.emplace_back(e.au);
    }
    if (has("eyelookup", Side::none)) info.aus.emplace_back("AU63");
    if (has("eyelookdown", Side::none)) info.aus.emplace_back("AU64");
  } else if (facs >= 5) {
    info.convention = "facs";
    for (const std::string& n : target_names) {
      const std::string l = lower_alnum(n);
      if (l.size() < 3 || l.rfind("au", 0) != 0 || !std::isdigit(static_cast<unsigned char>(l[2]))) continue;
      std::size_t e = 2;
      while (e < l.size() && std::isdigit(static_cast<unsigned char>(l[e]))) ++e;
      const std::string au = "AU" + std::to_string(std::stoi(l.substr(2, e - 2)));
      if (std::find(info.aus.begin(), info.aus.end(), au) == info.aus.end()) info.aus.push_back(au);
    }
  } else {
    info.arkit_missing.clear();
  }
  return info;
}

}  // namespace xf
