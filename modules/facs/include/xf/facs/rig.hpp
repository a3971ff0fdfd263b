#pragma once
// AU -> morph-target weights for whatever rig an asset has: ARKit-52-style names (through the
// shipped table data/arkit_map.json), FACS-named targets ("AU01", "AU1_L", "AU12R"), and a
// per-asset override file. Exporters' naming variants are accepted: browDown_L, browDownLeft,
// BrowDownLeft, browDownL, "blendShape1.browDown_L".
#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include <components/au_pose.hpp>

#include "xf/facs/catalogue.hpp"

namespace xf::facs {

enum class TargetSide : std::uint8_t { none, left, right };

// A target name reduced to a comparable form: exporter prefix dropped, lower case, separators
// removed, a side suffix split off, FACS numbers without leading zeros ("AU01" -> "au1").
struct NormalizedName {
  std::string whole;  // the whole name, compacted (for names where Left/Right is a direction: jawLeft)
  std::string base;   // without the side suffix
  TargetSide side = TargetSide::none;
};
NormalizedName normalize_target_name(std::string_view name);

// Which AU slot feeds a mapping entry: the target's own side ("same"; the stronger side for an
// unsided target), a fixed side, or the stronger of the two.
enum class Channel : std::uint8_t { same, left, right, max };

struct MapEntry {
  std::vector<std::string> names;      // candidate target names (normalised when matched); first present wins
  TargetSide side = TargetSide::none;  // restrict to targets of this side (none: any)
  Channel channel = Channel::same;
  float gain = 1.0f;
  bool approximate = false;  // no dedicated shape: documented approximation
};

struct RigMapTable {
  std::array<std::vector<MapEntry>, au_count> map{};  // by catalogue index
  std::array<bool, au_count> defined{};
};

// Per-asset override: replaces the table's entries for the AUs it lists, assigns targets directly,
// and names targets to leave alone (not reported as unmapped).
struct RigOverride {
  RigMapTable map;
  struct Direct {
    std::string target;
    std::size_t au = 0;
    Channel channel = Channel::same;
    float gain = 1.0f;
  };
  std::vector<Direct> targets;
  std::vector<std::string> ignore;
};

RigMapTable parse_rig_map(std::string_view json_text, std::string_view origin);
const RigMapTable& builtin_arkit_map();
// {"map": {...same as the table...}, "targets": {"name": [{"au": "AU12", "channel": "L", "gain": 1}]},
//  "ignore": ["mouthClose"]}
RigOverride parse_rig_override(std::string_view json_text, std::string_view origin);
RigOverride load_rig_override_file(const std::filesystem::path& file);

// The compiled mapping for one mesh: per morph target, a short list of (AU, channel, gain) terms.
struct RigTerm {
  std::uint16_t au = 0;
  Channel channel = Channel::same;  // resolved: never `same` here (left, right or max)
  float gain = 1.0f;
};

struct RigMapping {
  std::vector<std::string> target_names;
  std::vector<std::uint32_t> term_offsets;  // CSR, size targets + 1
  std::vector<RigTerm> terms;
  std::vector<std::string> unmapped_targets;   // targets no AU drives (minus ignored ones)
  std::vector<std::size_t> inexpressible_aus;  // catalogue AUs that drive nothing on this rig
  std::vector<std::size_t> approximate_aus;    // AUs driven only through approximations
  std::array<bool, au_count> facs_named{};     // AUs this rig has FACS-named targets for

  [[nodiscard]] std::size_t target_count() const { return target_names.size(); }
};

RigMapping build_rig_mapping(const std::vector<std::string>& target_names,
                             const RigMapTable& table = builtin_arkit_map(),
                             const RigOverride* override_file = nullptr);

// Morph weights from AU intensities: w_t = clamp(sum gain * slot, 0, 1).
void morph_weights(const RigMapping& mapping, const std::array<float, au_slot_count>& intensity,
                   std::vector<float>& weights);

}  // namespace xf::facs
