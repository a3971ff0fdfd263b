// `xf skin`: the spectral skin model from the command line.
//   xf skin --melanin 0.043 --eumelanin-ratio 0.7 --hemoglobin 0.03 --oxygenation 0.93 [--spectrum]
//   xf skin --preset III                         (Fitzpatrick preset; explicit options override it)
//   xf skin --preset III --emotion anger --seconds 0,5,10,30 [--intensity 1] [--release 20]
//   xf skin --table                              (lookup-table size, build time, ΔE76 against direct)
// Prints JSON. The emotion mode runs the blush dynamics (xf/blush/dynamics.hpp, the same
// code as the blush system) at fixed ticks over the standard face regions.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <components/emotion.hpp>
#include <components/skin_tone.hpp>
#include <systems/blush/blush_system.hpp>
#include <xf/assets/face_mesh.hpp>
#include <xf/blush/dynamics.hpp>
#include <xf/skin/skin_table.hpp>

#include "command.hpp"

namespace {

using xf::cli::Args;

std::string num(double v) {
  if (!std::isfinite(v)) return "null";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

// Concatenation by appending only (GCC 12 warns falsely on "literal" + std::string temporaries).
template <class... Parts>
std::string cat(const Parts&... parts) {
  std::string s;
  ((s += parts), ...);
  return s;
}

std::string vec3(glm::dvec3 v) { return cat("[", num(v.x), ", ", num(v.y), ", ", num(v.z), "]"); }

std::string srgb8(glm::dvec3 srgb) {
  const auto q = [](double c) {
    return std::to_string(static_cast<int>(std::lround(std::clamp(c, 0.0, 1.0) * 255.0)));
  };
  return cat("[", q(srgb.x), ", ", q(srgb.y), ", ", q(srgb.z), "]");
}

std::string color_fields(const xf::skin::SkinColor& c) {
  return cat("\"srgb8\": ", srgb8(c.srgb), ", \"srgb\": ", vec3(c.srgb), ", \"linear_rgb\": ", vec3(c.linear_rgb),
             ", \"xyz\": ", vec3(c.xyz), ", \"lab\": ", vec3(c.lab), ", \"ita_deg\": ", num(c.ita_deg),
             ", \"ita_class\": \"", xf::skin::ita_class_name(xf::skin::ita_class(c.ita_deg)), "\"");
}

std::vector<std::string> split_commas(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  std::string item;
  while (std::getline(in, item, ',')) out.push_back(item);
  return out;
}

double parse_double(const std::string& text, const std::string& what) {
  try {
    std::size_t used = 0;
    const double v = std::stod(text, &used);
    if (used != text.size() || !std::isfinite(v)) throw std::invalid_argument("");
    return v;
  } catch (const std::exception&) {
    throw std::invalid_argument(what + " expects a number, got '" + text + "'");
  }
}

xf::EmotionKind parse_emotion(const std::string& name) {
  for (std::size_t k = 0; k < xf::emotion_count; ++k)
    if (xf::emotion_name(static_cast<xf::EmotionKind>(k)) == name) return static_cast<xf::EmotionKind>(k);
  throw std::invalid_argument("unknown emotion '" + name +
                              "' (anger, fear, happiness, sadness, surprise, disgust, contempt, embarrassment)");
}

std::vector<std::string_view> standard_regions() {
  namespace r = xf::region_names;
  return {r::forehead_left,
          r::forehead_middle,
          r::forehead_right,
          r::brow_left,
          r::brow_right,
          r::upper_lid_left,
          r::upper_lid_right,
          r::lower_lid_left,
          r::lower_lid_right,
          r::inner_eye_corner_left,
          r::inner_eye_corner_right,
          r::lower_lid_margin_left,
          r::lower_lid_margin_right,
          r::cheek_left,
          r::cheek_right,
          r::nose,
          r::upper_lip,
          r::chin,
          r::jaw_line};
}

int run_table() {
  const xf::skin::SkinModel model;
  const auto t0 = std::chrono::steady_clock::now();
  const xf::skin::SkinTable table = xf::skin::SkinTable::build(model);
  const auto t1 = std::chrono::steady_clock::now();
  const xf::skin::TableErrorReport e = table.measure_error(model);
  const auto& s = table.spec();
  const auto axis = [](const char* name, const xf::skin::TableAxis& a) {
    return std::string("\"") + name + "\": {\"min\": " + num(a.min) + ", \"max\": " + num(a.max) +
           ", \"nodes\": " + std::to_string(a.nodes) + ", \"spacing\": \"" +
           (a.sqrt_spacing ? "quadratic" : "uniform") + "\"}";
  };
  std::printf(
      "{\"entries\": %zu, \"build_ms\": %s, \"axes\": {%s, %s, %s, %s},\n \"error\": {\"max_delta_e76\": %s, "
      "\"mean_delta_e76\": %s, \"samples\": %zu, \"worst\": {\"melanin\": %s, \"eumelanin_ratio\": %s, "
      "\"hemoglobin\": %s, \"oxygenation\": %s}}}\n",
      table.entries(), num(std::chrono::duration<double, std::milli>(t1 - t0).count()).c_str(),
      axis("melanin", s.melanin).c_str(), axis("eumelanin_ratio", s.eumelanin_ratio).c_str(),
      axis("hemoglobin", s.hemoglobin).c_str(), axis("oxygenation", s.oxygenation).c_str(),
      num(e.max_delta_e76).c_str(), num(e.mean_delta_e76).c_str(), e.samples, num(e.worst.melanin).c_str(),
      num(e.worst.eumelanin_ratio).c_str(), num(e.worst.hemoglobin).c_str(), num(e.worst.oxygenation).c_str());
  return 0;
}

int run_emotion(const Args& args, const xf::SkinTone& tone, const std::string& preset) {
  xf::Emotion emotion;
  const double intensity = args.number_or("intensity", 1.0);
  if (!(intensity >= 0.0 && intensity <= 1.0)) throw std::invalid_argument("--intensity must be in [0, 1]");
  std::string names;
  for (const std::string& spec : args.all("emotion")) {
    for (const std::string& item : split_commas(spec)) {
      const auto colon = item.find(':');
      const std::string name = item.substr(0, colon);
      const double value =
          colon == std::string::npos ? intensity : parse_double(item.substr(colon + 1), "--emotion " + name);
      if (!(value >= 0.0 && value <= 1.0))
        throw std::invalid_argument("--emotion " + name + ": intensity must be in [0, 1]");
      emotion[parse_emotion(name)] = static_cast<float>(value);
      names += (names.empty() ? "" : ", ") + ("\"" + name + "\": " + num(value));
    }
  }
  const auto seconds_text = args.get("seconds");
  if (!seconds_text) throw std::invalid_argument("--emotion needs --seconds T1,T2,...");
  std::vector<double> seconds;
  for (const std::string& s : split_commas(*seconds_text)) {
    const double t = parse_double(s, "--seconds");
    if (!(t >= 0.0 && t <= 3600.0)) throw std::invalid_argument("--seconds: times must be in [0, 3600]");
    seconds.push_back(t);
  }
  if (seconds.empty()) throw std::invalid_argument("--seconds needs at least one time");
  const double tick = args.number_or("tick", 1.0 / 60.0);
  if (!(tick > 0.0 && tick <= 1.0)) throw std::invalid_argument("--tick must be in (0, 1] seconds");
  const double release = args.number_or("release", std::numeric_limits<double>::infinity());
  if (!(release >= 0.0)) throw std::invalid_argument("--release must be a time >= 0");

  const auto regions = standard_regions();
  std::vector<xf::RegionResponse> responses;
  responses.reserve(regions.size());
  for (const auto r : regions) responses.push_back(xf::region_response(r));
  const xf::skin::SkinModel& model = *xf::default_skin_table().model;

  // Fixed ticks through the same update the blush system runs; the emotion is felt from t = 0
  // (blood at rest then) until --release.
  xf::SkinTone state = tone;
  const xf::Emotion at_rest{};
  std::string out = "{\"preset\": " + (preset.empty() ? std::string("null") : "\"" + preset + "\"") +
                    ", \"melanin\": " + num(tone.melanin) + ", \"eumelanin_ratio\": " + num(tone.eumelanin_ratio) +
                    ", \"rest\": {\"hemoglobin\": " + num(tone.rest.hemoglobin) +
                    ", \"oxygenation\": " + num(tone.rest.oxygenation) + "}, \"emotion\": {" + names +
                    "}, \"release_s\": " + num(release) + ", \"tick_s\": " + num(tick) + ",\n \"times\": [";
  std::vector<std::size_t> order(seconds.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return seconds[a] < seconds[b]; });
  std::vector<std::string> snapshots(seconds.size());
  std::uint64_t ticks_done = 0;
  for (const std::size_t i : order) {
    const auto target_ticks = static_cast<std::uint64_t>(std::llround(seconds[i] / tick));
    for (; ticks_done < target_ticks; ++ticks_done) {
      const double t = static_cast<double>(ticks_done) * tick;
      xf::update_region_blood(state, responses, t < release ? emotion : at_rest, static_cast<float>(tick));
    }
    if (state.regions.empty()) state.regions.assign(regions.size(), state.rest);
    std::string s = "\n  {\"t\": " + num(static_cast<double>(ticks_done) * tick) + ", \"regions\": [";
    for (std::size_t r = 0; r < regions.size(); ++r) {
      const xf::BloodState b = state.regions[r];
      const xf::skin::SkinColor c = model.color({state.melanin, state.eumelanin_ratio, b.hemoglobin, b.oxygenation});
      s += std::string(r ? "," : "") + "\n    {\"region\": \"" + std::string(regions[r]) +
           "\", \"hemoglobin\": " + num(b.hemoglobin) + ", \"oxygenation\": " + num(b.oxygenation) + ", " +
           color_fields(c) + "}";
    }
    snapshots[i] = s + "]}";
  }
  for (std::size_t i = 0; i < snapshots.size(); ++i) out += (i ? "," : "") + snapshots[i];
  std::printf("%s]}\n", out.c_str());
  return 0;
}

int run_skin(const Args& args) {
  if (!args.positional().empty())
    throw std::invalid_argument("unexpected argument '" + args.positional().front() + "'");
  if (args.has("table")) return run_table();
  xf::SkinTone tone;
  std::string preset;
  if (const auto p = args.get("preset")) {
    const auto type = xf::parse_fitzpatrick(*p);
    if (!type) throw std::invalid_argument("--preset expects a Fitzpatrick type I..VI, got '" + *p + "'");
    tone = xf::skin_tone_preset(*type);
    preset = *p;
  } else if (!args.has("melanin") && !args.has("emotion")) {
    throw std::invalid_argument("give --melanin (and --hemoglobin, --oxygenation) or --preset");
  }
  tone.melanin = static_cast<float>(args.number_or("melanin", tone.melanin));
  tone.eumelanin_ratio = static_cast<float>(args.number_or("eumelanin-ratio", tone.eumelanin_ratio));
  tone.rest.hemoglobin = static_cast<float>(args.number_or("hemoglobin", tone.rest.hemoglobin));
  tone.rest.oxygenation = static_cast<float>(args.number_or("oxygenation", tone.rest.oxygenation));
  const xf::skin::SkinParams params{tone.melanin, tone.eumelanin_ratio, tone.rest.hemoglobin, tone.rest.oxygenation};
  xf::skin::validate(params);
  if (!(tone.rest.hemoglobin <= xf::max_hemoglobin))
    throw std::invalid_argument("--hemoglobin must be in [0, 0.1] (the skin model's measured range)");
  if (args.has("emotion")) return run_emotion(args, tone, preset);

  const auto& shared = xf::default_skin_table();
  const xf::skin::SkinModel& model = *shared.model;
  const xf::skin::SkinColor c = model.color(params);
  const xf::skin::SkinColor via_table =
      model.color_of_xyz(xf::skin::linear_srgb_to_xyz(shared.table->linear_rgb(params)));
  std::string out = "{\"melanin\": " + num(params.melanin) + ", \"eumelanin_ratio\": " + num(params.eumelanin_ratio) +
                    ", \"hemoglobin\": " + num(params.hemoglobin) + ", \"oxygenation\": " + num(params.oxygenation) +
                    ", \"preset\": " + (preset.empty() ? std::string("null") : "\"" + preset + "\"") +
                    ", \"oiliness\": " + num(tone.oiliness) + ",\n " + color_fields(c) +
                    ",\n \"table\": {\"linear_rgb\": " + vec3(via_table.linear_rgb) +
                    ", \"delta_e76\": " + num(xf::skin::delta_e76(c.lab, via_table.lab)) + "}";
  if (args.has("spectrum")) {
    const std::vector<double> r = model.reflectance(params);
    std::string wl, refl;
    for (std::size_t i = 0; i < r.size(); ++i) {
      wl += cat(i ? ", " : "", num(model.wavelengths()[i]));
      refl += cat(i ? ", " : "", num(r[i]));
    }
    out += cat(",\n \"spectrum\": {\"wavelength_nm\": [", wl, "],\n  \"reflectance\": [", refl, "]}");
  }
  std::printf("%s}\n", out.c_str());
  return 0;
}

}  // namespace

XF_COMMAND(
    skin,
    "--melanin CM [--eumelanin-ratio B] --hemoglobin CH --oxygenation G [--preset I..VI] [--spectrum] [--json] | "
    "--preset TYPE --emotion NAME[:I] --seconds T1,T2,... [--intensity I] [--release S] [--tick DT] | --table",
    "skin colour from melanin and blood (sRGB, linear RGB, XYZ, CIELAB, ITA), blush over time, table error",
    (std::vector<std::string>{"spectrum", "json", "table"}), run_skin);
