#pragma once
// Combination rules as data (data/rules.json): which AUs cannot both be at full strength, which
// bring others with them, and upper bounds; plus the autonomic-blink parameters.
#include <array>
#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include <components/au_pose.hpp>

#include "xf/facs/envelope.hpp"

namespace xf::facs {

enum class RuleType : std::uint8_t {
  exclusive,   // the AUs share `budget` per side; the stronger keeps its value (ties: listed order)
  chain,       // the same, but later-listed (bigger) degrees of the movement take the budget first
  coactivate,  // target >= gain * clamp((source - threshold) / (1 - threshold), 0, 1), per side
  clamp,       // au <= max
};

struct Rule {
  RuleType type = RuleType::exclusive;
  std::vector<std::size_t> aus;  // exclusive/chain: the group; clamp: one AU
  std::size_t source = 0, target = 0;
  float budget = 1.0f, threshold = 0.0f, gain = 1.0f, max = 1.0f;
  std::string why;
};

struct BlinkParams {
  float rate_per_min = 17.0f;   // mean spontaneous rate
  float min_interval_s = 1.0f;  // refractory minimum between blinks
  BlinkShape shape{};
  std::vector<std::pair<std::size_t, float>> suppress_when;  // (AU, target threshold): no blinks above it
};

struct RuleSet {
  std::vector<Rule> rules;
  BlinkParams blink;
};

RuleSet parse_rules(std::string_view json_text, std::string_view origin);
RuleSet load_rules_file(const std::filesystem::path& file);
const RuleSet& builtin_rules();

// On targets: coactivation first (a strong AU12 brings AU6), then the others in listed order.
void apply_target_rules(const RuleSet& rules, std::array<float, au_slot_count>& slots);
// On final intensities: everything except coactivation (the blink and hand-set AUs pass here too).
void apply_output_rules(const RuleSet& rules, std::array<float, au_slot_count>& slots);

}  // namespace xf::facs
