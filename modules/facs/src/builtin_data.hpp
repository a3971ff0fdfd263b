#pragma once
// Internal: the JSON documents under modules/facs/data, compiled in (generated builtin_data.cpp).
namespace xf::facs::detail {
extern const char* const builtin_presets_json;
extern const char* const builtin_rules_json;
extern const char* const builtin_arkit_map_json;
}  // namespace xf::facs::detail
