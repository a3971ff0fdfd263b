// `xf render`: a face asset, an expression, simulated and rendered headless to numbered PNG frames
// and a contact sheet.
//   xf render FILE [--expression NAME] [--intensity X] [--sweat particle|texture|dropping|off]
//             [--tears on|off] [--skin TYPE] [--camera NAME] [--seconds S] [--fps N] [--size WxH] [--msaa N] --out DIR
// (--msaa 0 renders about 4x faster on llvmpipe, which shades every sample).
// Prints JSON: frames written, wall time per frame (simulation + render + readback + PNG), the
// render time alone, and the simulation's state hash at the end. Needs a display (run headless
// with xvfb-run -a); without one it fails with {"error": {"code": "no_display", ...}}.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <components/emotion.hpp>
#include <components/face.hpp>
#include <components/particle.hpp>
#include <components/skin_tone.hpp>
#include <systems/render/render_system.hpp>
#include <xf/assets/loader.hpp>
#include <xf/ecs/clock.hpp>

#include "command.hpp"
#include "commands/render_scene.hpp"

namespace {

using xf::cli::Args;

bool parse_size(const std::string& s, int& w, int& h) {
  const auto x = s.find('x');
  if (x == std::string::npos) return false;
  try {
    std::size_t a = 0, b = 0;
    w = std::stoi(s.substr(0, x), &a);
    h = std::stoi(s.substr(x + 1), &b);
    return a == x && b == s.size() - x - 1 && w > 0 && h > 0 && w <= 8192 && h <= 8192;
  } catch (const std::exception&) {
    return false;
  }
}

int run_render(const Args& args) {
  if (args.positional().size() != 1) throw std::invalid_argument("expected one FILE (a .glb/.gltf face)");
  const auto out = args.get("out");
  if (!out) throw std::invalid_argument("--out DIR is required");
  int width = 640, height = 480;
  if (!parse_size(args.get_or("size", "640x480"), width, height))
    throw std::invalid_argument("--size must be WxH, e.g. 1280x720");
  const double seconds = args.number_or("seconds", 2.0);
  const double fps = args.number_or("fps", 10.0);
  const double msaa = args.number_or("msaa", 4.0);
  if (!(msaa >= 0.0 && msaa <= 16.0)) throw std::invalid_argument("--msaa must be 0..16 samples");
  if (!(seconds > 0.0 && seconds <= 600.0)) throw std::invalid_argument("--seconds must be in (0, 600]");
  if (!(fps > 0.0 && fps <= 240.0)) throw std::invalid_argument("--fps must be in (0, 240]");
  xf::RenderSettings settings;
  const auto camera = xf::render::parse_camera_preset(args.get_or("camera", "front"));
  if (!camera) throw std::invalid_argument("--camera must be front, three-quarter, forehead or eye-cheek");
  settings.camera = *camera;
  const auto sweat = xf::parse_sweat_style(args.get_or("sweat", "particle"));
  if (!sweat) throw std::invalid_argument("--sweat must be particle, texture, dropping or off");
  settings.sweat = *sweat;
  const std::string tears = args.get_or("tears", "on");
  if (tears != "on" && tears != "off") throw std::invalid_argument("--tears must be on or off");
  settings.tears = tears == "on";
  settings.ids = args.has("ids");
  const std::string expression = args.get_or("expression", "neutral");
  const double intensity = args.number_or("intensity", 1.0);
  if (!(intensity >= 0.0 && intensity <= 1.0)) throw std::invalid_argument("--intensity must be in [0, 1]");
  std::optional<xf::EmotionKind> emotion;
  if (expression != "neutral") {
    for (std::size_t k = 0; k < xf::emotion_count; ++k)
      if (xf::emotion_name(static_cast<xf::EmotionKind>(k)) == expression) emotion = static_cast<xf::EmotionKind>(k);
    if (!emotion)
      throw std::invalid_argument("--expression must be neutral or an emotion (anger, fear, happiness, sadness, ...)");
  }
  std::optional<xf::Fitzpatrick> skin;
  if (const auto s = args.get("skin")) {
    skin = xf::parse_fitzpatrick(*s);
    if (!skin) throw std::invalid_argument("--skin must be a Fitzpatrick type I..VI (or 1..6)");
  }

  const xf::LoadResult loaded = xf::load_face(args.positional()[0]);
  if (!loaded.face) {
    xf::cli::print_error(loaded.error ? loaded.error->code : "load_failed",
                         loaded.error ? loaded.error->message : "cannot load the face",
                         loaded.error ? loaded.error->json_pointer : "");
    return 1;
  }
  std::error_code ec;
  std::filesystem::create_directories(*out, ec);
  if (ec) {
    xf::cli::print_error("out_dir", "cannot create " + *out + ": " + ec.message());
    return 1;
  }

  try {
    xf::render::GlContext context(xf::render::ContextOptions{width, height, false, false, "xf render"});
    auto renderer =
        std::make_shared<xf::render::Renderer>(xf::render::RendererOptions{width, height, static_cast<int>(msaa)});
    xf::World world;
    xf::Schedule schedule;
    const xf::Entity npc = xf::cli::build_scene(world, schedule, loaded.face);
    xf::install_render(world, schedule, renderer, settings);
    if (emotion) world.get<xf::Emotion>(npc)[*emotion] = static_cast<float>(intensity);
    if (skin && world.is_registered<xf::SkinTone>()) {
      xf::SkinTone tone = xf::skin_tone_preset(*skin);
      if (const xf::SkinTone* existing = world.try_get<xf::SkinTone>(npc)) tone.regions = existing->regions;
      world.add<xf::SkinTone>(npc, tone);
    }

    xf::cli::steer_emitters(world, npc, settings);

    const int frames = std::max(1, static_cast<int>(std::lround(seconds * fps)));
    const auto frame_ns = static_cast<std::int64_t>(std::llround(1e9 / fps));
    std::vector<xf::render::Image> images;
    images.reserve(static_cast<std::size_t>(frames));
    double render_s = 0.0;
    const auto start = std::chrono::steady_clock::now();
    for (int i = 0; i < frames; ++i) {
      xf::cli::advance_simulation(world, schedule, frame_ns);
      const auto r0 = std::chrono::steady_clock::now();
      schedule.run_render(world);
      images.push_back(renderer->read_pixels());
      render_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - r0).count();
      char name[32];
      std::snprintf(name, sizeof name, "frame_%04d.png", i);
      xf::render::write_png(std::filesystem::path(*out) / name, images.back());
      if (settings.ids) {
        std::snprintf(name, sizeof name, "ids_%04d.png", i);
        xf::render::write_png(std::filesystem::path(*out) / name, renderer->read_ids());
      }
    }
    const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    xf::render::write_png(std::filesystem::path(*out) / "contact_sheet.png", xf::render::contact_sheet(images));
    std::size_t particles = 0;
    if (world.is_registered<xf::Particle>()) particles = world.storage<xf::Particle>().size();
    std::printf(
        "{\"frames\": %d, \"particles\": %zu, \"size\": [%d, %d], \"wall_ms_per_frame\": %.3f, "
        "\"render_ms_per_frame\": %.3f, "
        "\"state_hash\": \"0x%016llx\", \"ticks\": %llu, \"camera\": \"%s\", \"sweat\": \"%s\", \"tears\": %s, "
        "\"expression\": \"%s\", \"renderer\": \"%s\", \"out\": \"%s\", \"contact_sheet\": \"%s\"}\n",
        frames, particles, width, height, wall_s * 1e3 / frames, render_s * 1e3 / frames,
        static_cast<unsigned long long>(world.hash_state()), static_cast<unsigned long long>(xf::clock(world).tick),
        std::string(xf::render::camera_preset_name(settings.camera)).c_str(),
        std::string(xf::sweat_style_name(settings.sweat)).c_str(), settings.tears ? "true" : "false",
        xf::cli::json_escape(expression).c_str(), xf::cli::json_escape(context.renderer_name()).c_str(),
        xf::cli::json_escape(*out).c_str(),
        xf::cli::json_escape((std::filesystem::path(*out) / "contact_sheet.png").string()).c_str());
    return 0;
  } catch (const xf::render::RenderError& e) {
    xf::cli::print_error(e.code(), e.what());
    return 1;
  }
}

}  // namespace

XF_COMMAND(
    render,
    "FILE [--expression NAME] [--intensity X] [--sweat particle|texture|dropping|off] [--tears on|off] [--skin TYPE] "
    "[--camera NAME] [--seconds S] [--fps N] [--size WxH] [--msaa N] [--ids] --out DIR",
    "simulate an expression on a face and render it headless to PNG frames + contact_sheet.png (JSON summary)", {"ids"},
    run_render);
