#pragma once
// Recognising a face rig's morph-target naming convention and the FACS action units it can express.
// (The FACS module owns AU semantics and the AU-to-morph rig; this is what `xf inspect` reports.)
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace xf {

enum class Side : unsigned char { none, left, right };

// A morph-target name split into its base and side: "browDown_L", "browDownLeft", "browDown.L",
// "blendShape1.browDown_L" -> {"browdown", left}. Base is lower-case letters and digits only.
struct TargetName {
  std::string base;
  Side side = Side::none;
};
TargetName parse_target_name(std::string_view name);

// Index of the target whose parsed name is (base, side); side none matches a target without a side
// first, else either side. Case-insensitive on base.
std::optional<std::size_t> find_target(const std::vector<std::string>& names, std::string_view base, Side side);

struct RigInfo {
  std::string convention = "unknown";      // "arkit52", "facs" or "unknown"
  std::vector<std::string> aus;            // AUs with at least one target, e.g. "AU1", "AU12"
  std::vector<std::string> arkit_missing;  // ARKit-52 shapes not found (arkit52 only)
};
RigInfo recognise_rig(const std::vector<std::string>& target_names);

// The 52 ARKit blendshape names (Apple's spelling, sides as Left/Right).
const std::vector<std::string>& arkit52_names();

}  // namespace xf
