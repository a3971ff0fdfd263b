// `xf view`: the interactive viewer. A window with the face, an orbit camera (left-drag to turn,
// right-drag or wheel to zoom) and a Dear ImGui panel that changes the running simulation:
// emotions and intensity, single AUs, sweat style/rate/pattern, tears on/off and rate, blush
// dynamics, skin preset, time scale, pause and step, camera presets.
//   xf view FILE [--size WxH] [--expression NAME] [--skin TYPE] [--frames N] [--screenshot PNG]
// --frames N closes the window after N frames (smoke tests under xvfb-run); --screenshot writes the
// last frame, panel included, to a PNG.
#include <imgui.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <epoxy/gl.h>

#include <components/au_pose.hpp>
#include <components/particle.hpp>
#include <xf/assets/loader.hpp>
#include <xf/facs/catalogue.hpp>
#include <xf/facs/expression.hpp>
#include <xf/render/frame_timer.hpp>
#include <xf/render/imgui_layer.hpp>

#include "command.hpp"
#include "commands/render_scene.hpp"

namespace {

using xf::cli::Args;

struct Tuning {
  std::array<float, xf::emotion_count> emotion{};
  std::vector<float> au;  // manual AU intensities (both sides), per catalogue entry
  int sweat_style = 0;    // SweatStyle
  int sweat_pattern = 2;  // xf::SweatPattern
  float sweat_rate = 30.0f, tear_rate = 6.0f;
  bool tears = true;
  int skin = 2;  // Fitzpatrick III
  float time_scale = 1.0f;
  bool paused = false;
  bool step = false;
};

// Reads the window's default framebuffer (what the user sees, panel included).
xf::render::Image read_window(const xf::render::GlContext& context) {
  int w = 0, h = 0;
  context.framebuffer_size(w, h);
  xf::render::Image img(w, h);
  std::vector<std::uint8_t> rows(img.rgba.size());
  glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, rows.data());
  const std::size_t stride = static_cast<std::size_t>(w) * 4u;
  for (int y = 0; y < h; ++y)
    std::copy_n(rows.data() + static_cast<std::size_t>(h - 1 - y) * stride, stride,
                img.rgba.data() + static_cast<std::size_t>(y) * stride);
  return img;
}

// The panel: every widget writes straight into the world or the render settings, so changes take
// effect on the next tick.
void panel(xf::World& world, xf::Entity npc, Tuning& t, xf::render::OrbitCamera& orbit,
           const xf::render::FaceFrame& frame, double fps) {
  ImGui::SetNextWindowPos(ImVec2(8, 8), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSize(ImVec2(340, 0), ImGuiCond_FirstUseEver);
  ImGui::Begin("ExtremeFace");
  auto& settings = world.resource<xf::RenderSettings>();
  ImGui::Text("%.1f fps  tick %llu  particles %zu", fps, static_cast<unsigned long long>(xf::clock(world).tick),
              world.is_registered<xf::Particle>() ? world.storage<xf::Particle>().size() : std::size_t{0});

  if (ImGui::CollapsingHeader("Emotion", ImGuiTreeNodeFlags_DefaultOpen)) {
    auto& emotion = world.get<xf::Emotion>(npc);
    for (std::size_t k = 0; k < xf::emotion_count; ++k) {
      const std::string name(xf::emotion_name(static_cast<xf::EmotionKind>(k)));
      ImGui::SliderFloat(name.c_str(), &t.emotion[k], 0.0f, 1.0f);
      emotion.intensity[k] = t.emotion[k];
    }
  }
  if (world.is_registered<xf::AuPose>() && world.has<xf::AuPose>(npc) && ImGui::CollapsingHeader("Action units")) {
    auto& pose = world.get<xf::AuPose>(npc);
    const auto& cat = xf::facs::catalogue();
    t.au.resize(cat.size(), 0.0f);
    for (std::size_t i = 0; i < cat.size(); ++i) {
      const std::string label = xf::facs::au_label(i) + " " + std::string(cat[i].name);
      if (ImGui::SliderFloat(label.c_str(), &t.au[i], 0.0f, 1.0f)) {
        if (t.au[i] > 0.0f)
          xf::facs::set_au(pose, i, xf::facs::Side::both, t.au[i]);
        else
          xf::facs::clear_au(pose, i);
      }
    }
    if (ImGui::Button("clear AUs")) {
      xf::facs::clear_manual(pose);
      std::fill(t.au.begin(), t.au.end(), 0.0f);
    }
  }
  if (ImGui::CollapsingHeader("Sweat and tears", ImGuiTreeNodeFlags_DefaultOpen)) {
    const char* styles[] = {"particle", "texture", "dropping", "off"};
    ImGui::Combo("sweat", &t.sweat_style, styles, 4);
    const char* patterns[] = {"sides", "sides + middle", "whole forehead"};
    ImGui::Combo("pattern", &t.sweat_pattern, patterns, 3);
    ImGui::SliderFloat("sweat rate uL/s", &t.sweat_rate, 0.0f, 100.0f);
    ImGui::Checkbox("tears", &t.tears);
    ImGui::SliderFloat("tear rate uL/s", &t.tear_rate, 0.0f, 30.0f);
    settings.sweat = static_cast<xf::SweatStyle>(t.sweat_style);
    settings.tears = t.tears;
    settings.pattern = static_cast<xf::SweatPattern>(t.sweat_pattern);
    xf::cli::steer_emitters(world, npc, settings, t.sweat_rate, t.tear_rate);
    if (world.is_registered<xf::FluidEmitter>())
      world.view<xf::FluidEmitter>().each([&](xf::FluidEmitter& em) {
        if (em.face == npc && em.kind == xf::FluidKind::sweat)
          em.pattern = static_cast<xf::SweatPattern>(t.sweat_pattern);
      });
  }
  if (world.is_registered<xf::SkinTone>() && world.has<xf::SkinTone>(npc) &&
      ImGui::CollapsingHeader("Skin and blush")) {
    auto& tone = world.get<xf::SkinTone>(npc);
    const char* types[] = {"I", "II", "III", "IV", "V", "VI"};
    if (ImGui::Combo("skin type", &t.skin, types, 6)) {
      const xf::SkinTone preset = xf::skin_tone_preset(static_cast<xf::Fitzpatrick>(t.skin + 1));
      tone.melanin = preset.melanin;
      tone.eumelanin_ratio = preset.eumelanin_ratio;
    }
    ImGui::SliderFloat("oiliness", &tone.oiliness, 0.0f, 1.0f);
    ImGui::SliderFloat("flush onset s", &tone.blush.flush_onset_s, 0.1f, 30.0f);
    ImGui::SliderFloat("flush decay s", &tone.blush.flush_decay_s, 0.1f, 60.0f);
    ImGui::SliderFloat("anger flush", &tone.blush.anger_flush, 0.0f, 4.0f);
    ImGui::SliderFloat("happiness flush", &tone.blush.happiness_flush, 0.0f, 4.0f);
    ImGui::SliderFloat("embarrassment flush", &tone.blush.embarrassment_flush, 0.0f, 4.0f);
    ImGui::SliderFloat("sadness flush", &tone.blush.sadness_flush, 0.0f, 4.0f);
    ImGui::SliderFloat("fear pallor", &tone.blush.fear_pallor, 0.0f, 1.0f);
  }
  if (ImGui::CollapsingHeader("Time and camera", ImGuiTreeNodeFlags_DefaultOpen)) {
    ImGui::SliderFloat("time scale", &t.time_scale, 0.0f, 3.0f);
    ImGui::Checkbox("pause", &t.paused);
    ImGui::SameLine();
    if (ImGui::Button("step")) t.step = true;
    for (xf::render::CameraPreset p : xf::render::all_camera_presets) {
      const std::string name(xf::render::camera_preset_name(p));
      if (ImGui::Button(name.c_str())) {
        const xf::render::Camera c = xf::render::preset_camera(p, frame, 16.0f / 9.0f);
        const glm::vec3 d = c.eye - c.target;
        orbit.target = c.target;
        orbit.distance = glm::length(d);
        orbit.yaw_degrees = glm::degrees(std::atan2(d.x, d.z));
        orbit.pitch_degrees = glm::degrees(std::asin(d.y / std::max(orbit.distance, 1e-6f)));
      }
      ImGui::SameLine();
    }
    ImGui::NewLine();
    ImGui::SliderFloat("exposure", &settings.exposure, 0.2f, 3.0f);
  }
  ImGui::End();
}

int run_view(const Args& args) {
  if (args.positional().size() != 1) throw std::invalid_argument("expected one FILE (a .glb/.gltf face)");
  int width = 1280, height = 720;
  {
    const std::string size = args.get_or("size", "1280x720");
    const auto x = size.find('x');
    if (x == std::string::npos || std::sscanf(size.c_str(), "%dx%d", &width, &height) != 2 || width <= 0 ||
        height <= 0 || width > 8192 || height > 8192)
      throw std::invalid_argument("--size must be WxH, e.g. 1280x720");
  }
  const double max_frames = args.number_or("frames", 0.0);
  if (!(max_frames >= 0.0)) throw std::invalid_argument("--frames must be >= 0");
  const xf::LoadResult loaded = xf::load_face(args.positional()[0]);
  if (!loaded.face) {
    xf::cli::print_error(loaded.error ? loaded.error->code : "load_failed",
                         loaded.error ? loaded.error->message : "cannot load the face");
    return 1;
  }
  try {
    xf::render::GlContext context(xf::render::ContextOptions{width, height, true, true, "ExtremeFace viewer"});
    int fb_w = width, fb_h = height;
    context.framebuffer_size(fb_w, fb_h);
    auto renderer = std::make_shared<xf::render::Renderer>(xf::render::RendererOptions{fb_w, fb_h, 4});
    xf::render::ImGuiLayer ui(context);
    xf::World world;
    xf::Schedule schedule;
    const xf::Entity npc = xf::cli::build_scene(world, schedule, loaded.face);
    xf::install_render(world, schedule, renderer);
    Tuning tuning;
    const std::string expression = args.get_or("expression", "neutral");
    for (std::size_t k = 0; k < xf::emotion_count; ++k)
      if (xf::emotion_name(static_cast<xf::EmotionKind>(k)) == expression) tuning.emotion[k] = 1.0f;
    if (const auto s = args.get("skin"))
      if (const auto type = xf::parse_fitzpatrick(*s)) tuning.skin = static_cast<int>(*type) - 1;
    const xf::render::FaceFrame frame = renderer->face_frame(*loaded.face);
    xf::render::OrbitCamera orbit = xf::render::OrbitCamera::around(frame);

    double last_x = 0.0, last_y = 0.0;
    xf::render::FrameTimer timer;
    long frames = 0;
    while (!context.should_close()) {
      glfwPollEvents();
      const double dt = timer.tick();

      ui.begin_frame();
      panel(world, npc, tuning, orbit, frame, timer.fps());
      // Orbit camera from the mouse, unless the panel has it.
      double mx = 0.0, my = 0.0;
      glfwGetCursorPos(context.window(), &mx, &my);
      if (!ui.wants_mouse()) {
        if (glfwGetMouseButton(context.window(), GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS) {
          orbit.yaw_degrees -= static_cast<float>(mx - last_x) * 0.3f;
          orbit.pitch_degrees = std::clamp(orbit.pitch_degrees + static_cast<float>(my - last_y) * 0.3f, -85.0f, 85.0f);
        }
        if (glfwGetMouseButton(context.window(), GLFW_MOUSE_BUTTON_RIGHT) == GLFW_PRESS)
          orbit.distance = std::max(0.02f, orbit.distance * (1.0f + static_cast<float>(my - last_y) * 0.005f));
        orbit.distance = std::max(0.02f, orbit.distance * (1.0f - ImGui::GetIO().MouseWheel * 0.1f));
      }
      last_x = mx;
      last_y = my;
      world.resource<xf::RenderSettings>().camera_override = orbit.camera();

      // Simulation: real time × time scale, or one tick per press of "step".
      if (!tuning.paused) {
        const double scaled = std::min(dt, 0.25) * static_cast<double>(tuning.time_scale);
        xf::cli::advance_simulation(world, schedule, static_cast<std::int64_t>(scaled * 1e9));
      } else if (tuning.step) {
        xf::run_fixed_tick(world, schedule);
      }
      tuning.step = false;

      context.framebuffer_size(fb_w, fb_h);
      if (fb_w > 0 && fb_h > 0 && (fb_w != renderer->width() || fb_h != renderer->height()))
        renderer->resize(fb_w, fb_h);
      schedule.run_render(world);
      renderer->present(fb_w, fb_h);
      ui.end_frame();
      ++frames;
      if (max_frames > 0.0 && static_cast<double>(frames) >= max_frames) {
        if (const auto shot = args.get("screenshot")) xf::render::write_png(*shot, read_window(context));
        context.swap_buffers();
        break;
      }
      context.swap_buffers();
    }
    std::printf("{\"frames\": %ld, \"ticks\": %llu, \"state_hash\": \"0x%016llx\"}\n", frames,
                static_cast<unsigned long long>(xf::clock(world).tick),
                static_cast<unsigned long long>(world.hash_state()));
    return 0;
  } catch (const xf::render::RenderError& e) {
    xf::cli::print_error(e.code(), e.what());
    return 1;
  }
}

}  // namespace

XF_COMMAND(view, "FILE [--size WxH] [--expression NAME] [--skin TYPE] [--frames N] [--screenshot PNG]",
           "interactive viewer: orbit camera and a live ImGui panel (emotions, AUs, sweat, tears, blush, skin, time)",
           {}, run_view);
