// `xf simulate FILE --expression NAME [--intensity X] [--emit sweat|tears|both] [--pattern sides|sides-middle|forehead]
//               [--mode surface|dropping] [--drive D] [--seconds S] [--tick 1/60] [--seed N] [--threads T] [--json]`
// Runs the headless simulation on the face in FILE: the emotion NAME at intensity X (default 1)
// drives the expression system (when this build has it) and the sweat/tear emitters (their own
// thresholds and lags; --drive D forces the emitters' drive target to D instead). Prints one JSON
// document: particles emitted / alive / attached / sliding / free / removed (by reason: lifetime,
// below the head, invalid, absorbed by the eye, lashes, teeth or mouth) and the cap; for particles
// on the skin the mean and maximum distance to the surface (mm, closest point over the triangles
// around the one it sits on) and how many ever went inside; the fraction of running drops moving
// downhill; where drops left the face (region counts), and how many falling drops landed on the
// skin again; the wet skin area; the final state hash; and the mean wall-clock cost per tick of
// each stage. Output is always JSON (--json is accepted for symmetry with the other commands).
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>

#include <components/emotion.hpp>
#include <components/face.hpp>
#include <components/fluid_emitter.hpp>
#include <components/particle.hpp>
#include <components/wetness.hpp>
#include <systems/fluid/fluid.hpp>
#include <xf/assets/loader.hpp>
#include <xf/ecs/clock.hpp>
#include <xf/surface/geometry.hpp>

#include <components/character.hpp>
#include <xf/plugin/extreme_face.hpp>

#include "command.hpp"

namespace {

using nlohmann::json;

std::optional<xf::EmotionKind> emotion_named(const std::string& name) {
  for (std::size_t k = 0; k < xf::emotion_count; ++k)
    if (xf::emotion_name(static_cast<xf::EmotionKind>(k)) == name) return static_cast<xf::EmotionKind>(k);
  return std::nullopt;
}

// "1/60" or "0.0166".
double parse_tick(const std::string& s) {
  const auto slash = s.find('/');
  try {
    if (slash == std::string::npos) return std::stod(s);
    const double num = std::stod(s.substr(0, slash)), den = std::stod(s.substr(slash + 1));
    return den != 0.0 ? num / den : -1.0;
  } catch (const std::exception&) {
    return -1.0;
  }
}

// Distance to the skin near a particle: the closest point over the skin triangles around the
// corners of the triangle it sits on.
float local_surface_distance(const xf::FaceMesh& mesh, const std::vector<glm::vec3>& pos, const xf::Particle& p) {
  float best = xf::surface::distance_to_triangle(mesh, pos, p.triangle, p.position);
  for (std::uint32_t v : mesh.triangles[p.triangle])
    for (const std::uint32_t t : mesh.topology.triangles_around(v))
      if (xf::surface::walkable(mesh, t))
        best = std::min(best, xf::surface::distance_to_triangle(mesh, pos, t, p.position));
  return best;
}

int run_simulate(const xf::cli::Args& args) {
  using namespace xf;
  if (args.positional().size() != 1) throw std::invalid_argument("simulate takes exactly one FILE");
  const std::string file = args.positional()[0];
  const std::string expression = args.get_or("expression", "");
  if (expression.empty())
    throw std::invalid_argument("give --expression NAME (fear, sadness, happiness, anger, ... or neutral)");
  std::optional<EmotionKind> kind;
  if (expression != "neutral") {
    kind = emotion_named(expression);
    if (!kind) {
      std::string known = "neutral";
      for (std::size_t k = 0; k < emotion_count; ++k)
        known += ", " + std::string(emotion_name(static_cast<EmotionKind>(k)));
      cli::print_error("unknown_expression", "no expression '" + expression + "' (known: " + known + ")");
      return 2;
    }
  }
  const double intensity = args.number_or("intensity", 1.0);
  if (!(intensity >= 0.0 && intensity <= 1.0)) throw std::invalid_argument("--intensity must be in 0..1");
  const std::string emit = args.get_or("emit", "both");
  if (emit != "sweat" && emit != "tears" && emit != "both")
    throw std::invalid_argument("--emit must be sweat, tears or both");
  const std::string pattern_name = args.get_or("pattern", "forehead");
  SweatPattern pattern = SweatPattern::forehead;
  if (pattern_name == "sides")
    pattern = SweatPattern::sides;
  else if (pattern_name == "sides-middle")
    pattern = SweatPattern::sides_middle;
  else if (pattern_name != "forehead")
    throw std::invalid_argument("--pattern must be sides, sides-middle or forehead");
  const std::string mode_name = args.get_or("mode", "surface");
  if (mode_name != "surface" && mode_name != "dropping")
    throw std::invalid_argument("--mode must be surface or dropping");
  const double drive = args.number_or("drive", -1.0);
  if (args.has("drive") && !(drive >= 0.0 && drive <= 1.0)) throw std::invalid_argument("--drive must be in 0..1");
  const double seconds = args.number_or("seconds", 10.0);
  if (!(seconds > 0.0 && seconds <= 3600.0)) throw std::invalid_argument("--seconds must be in (0, 3600]");
  const double tick_s = parse_tick(args.get_or("tick", "1/60"));
  if (!(tick_s >= 1e-4 && tick_s <= 0.1))
    throw std::invalid_argument("--tick must be between 1/10000 and 1/10 s (e.g. 1/60)");
  const double seed_d = args.number_or("seed", 1.0);
  if (!(seed_d >= 0.0 && seed_d < 1.8e19)) throw std::invalid_argument("--seed must be a non-negative integer");
  const double threads_d = args.number_or("threads", 2.0);
  if (!(threads_d >= 1.0 && threads_d <= 64.0)) throw std::invalid_argument("--threads must be in 1..64");

  LoadResult loaded = load_face(file);
  if (!loaded.face) {
    const LoadError err = loaded.error.value_or(LoadError{"load_failed", "could not load " + file, ""});
    cli::print_error(err.code, err.message, err.json_pointer);
    return 1;
  }

  // The whole plugin (expression, fluid and blush stages), one character with the emitters asked for.
  World world;
  Schedule schedule;
  ExtremeFaceConfig config;
  config.seed = static_cast<std::uint64_t>(seed_d);
  config.clock.tick_ns = static_cast<std::int64_t>(std::llround(tick_s * 1e9));
  config.threads = static_cast<unsigned>(threads_d);
  install_extreme_face(world, schedule, config);
  const FaceMesh& mesh = *loaded.face;
  CharacterOptions character;
  character.sweat = emit != "tears";
  character.sweat_pattern = pattern;
  character.sweat_mode = mode_name == "dropping" ? EmitMode::dropping : EmitMode::surface;
  character.tears = emit != "sweat";
  const Entity face = spawn_character(world, add_face_mesh(world, loaded.face), character);
  if (kind) world.get<Emotion>(face)[*kind] = static_cast<float>(intensity);
  const Character& parts = world.get<Character>(face);
  for (Entity emitter : {parts.sweat, parts.tears_left, parts.tears_right})
    if (auto* em = world.try_get<FluidEmitter>(emitter)) em->manual_drive = static_cast<float>(drive);

  const auto ticks = static_cast<std::uint64_t>(std::llround(seconds / tick_s));
  double total_ms = 0.0;
  for (std::uint64_t t = 0; t < ticks; ++t) {
    const auto start = std::chrono::steady_clock::now();
    run_fixed_tick(world, schedule);
    total_ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  }

  // --- report -----------------------------------------------------------------------------------
  const FluidStats& st = world.resource<FluidStats>();
  const FluidTimings& tm = world.resource<FluidTimings>();
  const FluidSettings& settings = world.resource<FluidSettings>();
  const Face& fc = world.get<Face>(face);
  const glm::vec3 down = glm::normalize(glm::inverse(glm::mat3(fc.face_to_world)) * settings.gravity);
  std::uint64_t attached = 0, sliding = 0, free_fall = 0, running = 0, downhill = 0;
  double dist_sum = 0.0, dist_max = 0.0;
  for (const Particle& p : world.storage<Particle>().values()) {
    if (p.state == ParticleState::free_fall) {
      ++free_fall;
      continue;
    }
    (p.state == ParticleState::attached ? attached : sliding) += 1;
    const double d = local_surface_distance(mesh, fc.positions, p) * 1e3;
    dist_sum += d;
    dist_max = std::max(dist_max, d);
    if (glm::length(p.velocity) > 1e-4f) {
      ++running;
      downhill += glm::dot(p.velocity, down) > 0.0f ? 1 : 0;
    }
  }
  double wet_area = 0.0;
  if (const auto* w = world.try_get<Wetness>(face); w != nullptr && w->value.size() == fc.positions.size()) {
    for (std::uint32_t t = 0; t < mesh.triangles.size(); ++t) {
      if (!surface::walkable(mesh, t)) continue;
      const auto& k = mesh.triangles[t];
      if ((w->value[k[0]] + w->value[k[1]] + w->value[k[2]]) / 3.0f < 0.05f) continue;
      wet_area += 0.5 * glm::length(glm::cross(fc.positions[k[1]] - fc.positions[k[0]],
                                               fc.positions[k[2]] - fc.positions[k[0]]));
    }
  }
  const std::uint64_t on_skin = attached + sliding;
  json left = json::object();
  for (std::size_t i = 0; i < st.left_region_names.size(); ++i)
    left[st.left_region_names[i]] = st.left_region_counts[i];
  const double per_tick = ticks > 0 ? 1.0 / static_cast<double>(ticks) : 0.0;
  char hash[32];
  std::snprintf(hash, sizeof hash, "0x%016llx", static_cast<unsigned long long>(world.hash_state()));
  json out = {
      {"file", file},
      {"expression", expression},
      {"intensity", intensity},
      {"expression_system", true},
      {"emit", emit},
      {"pattern", pattern_name},
      {"mode", mode_name},
      {"seconds", static_cast<double>(ticks) * tick_s},
      {"ticks", ticks},
      {"tick_s", tick_s},
      {"seed", static_cast<std::uint64_t>(seed_d)},
      {"particles",
       {{"emitted", st.emitted},
        {"alive", world.storage<Particle>().size()},
        {"attached", attached},
        {"sliding", sliding},
        {"free", free_fall},
        {"removed", st.removed},
        {"removed_lifetime", st.removed_lifetime},
        {"removed_below_head", st.removed_below},
        {"removed_invalid", st.removed_invalid},
        {"removed_absorbed", st.removed_absorbed},
        {"refused_by_cap", st.refused_by_cap},
        {"cap", settings.max_particles},
        {"cap_per_face", settings.max_particles_per_face}}},
      {"surface",
       {{"on_skin", on_skin},
        {"mean_distance_mm", on_skin > 0 ? dist_sum / static_cast<double>(on_skin) : 0.0},
        {"max_distance_mm", dist_max},
        {"ever_inside", st.ever_inside},
        {"running", running},
        {"downhill_fraction", running > 0 ? static_cast<double>(downhill) / static_cast<double>(running) : 0.0}}},
      {"left_face", left},
      {"detached", st.detached},
      {"landed", st.landed},
      {"wetness_area_cm2", wet_area * 1e4},
      {"state_hash", hash},
      {"cost_ms_per_tick",
       {{"emit", tm.total_emit_ms * per_tick},
        {"sph_step", tm.total_sph_ms * per_tick},
        {"surface_constraint", tm.total_surface_ms * per_tick},
        {"tick_total", total_ms * per_tick}}},
  };
  std::printf("%s\n", out.dump(2).c_str());
  return 0;
}

}  // namespace

XF_COMMAND(simulate,
           "FILE --expression NAME [--intensity X] [--emit sweat|tears|both] [--pattern sides|sides-middle|forehead] "
           "[--mode surface|dropping] [--drive D] [--seconds S] [--tick 1/60] [--seed N] [--threads T] [--json]",
           "run sweat and tears on a face headless and report particles, surface contact, drips, wetness, hash, cost",
           {"json"}, run_simulate);
