#pragma once
// Expression presets as data: per family ("seed", "emfacs", or a game's own), per emotion, the AUs
// at full emotion intensity. The shipped families come from modules/facs/data/presets.json,
// compiled into the library; a game loads more (or replaces emotions) from its own JSON.
#include <array>
#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <components/au_pose.hpp>
#include <components/emotion.hpp>

#include "xf/facs/catalogue.hpp"

namespace xf::facs {

struct PresetAu {
  std::size_t au = 0;  // catalogue index
  Side side = Side::both;
  float intensity = 0.0f;  // 0..1 at full emotion intensity
};

struct PresetFamily {
  std::string name;
  std::string source;                                           // where the AU sets come from
  std::array<std::vector<PresetAu>, emotion_count> emotions{};  // by EmotionKind
  std::array<bool, emotion_count> defined{};                    // emotions the family names
};

struct PresetLibrary {
  std::vector<PresetFamily> families;  // in load order; names unique

  [[nodiscard]] const PresetFamily* find(std::string_view name) const;
  // Adds the families of `other`; a family that already exists gets other's emotions merged in
  // (each emotion `other` defines replaces ours).
  void merge(const PresetLibrary& other);
};

// Parses a presets document (see data/presets.json). `origin` names the source in errors.
// Throws FacsError with the JSON pointer of the bad entry.
PresetLibrary parse_presets(std::string_view json_text, std::string_view origin);
PresetLibrary load_presets_file(const std::filesystem::path& file);
// The shipped families: "seed" (the first paper's expression table, docs/design.md) and "emfacs"
// (EMFACS prototypes).
const PresetLibrary& builtin_presets();

// Emotion -> per-slot AU targets. Several emotions blend as a "screen" (1 - prod(1 - e_k * w_k)):
// one emotion gives exactly e * w; two agreeing emotions reinforce without passing 1.
void emotion_targets(const PresetFamily& family, const Emotion& emotion, float gain,
                     std::array<float, au_slot_count>& targets);

// A single preset at intensity x (the CLI's --expression NAME --intensity X).
void preset_targets(const PresetFamily& family, EmotionKind emotion, float x,
                    std::array<float, au_slot_count>& targets);

std::optional<EmotionKind> emotion_from_name(std::string_view name);

}  // namespace xf::facs
