// The windowed game. A click on a face or keys 1–8 pick an NPC; T talk, S scare, A amuse, I insult,
// B bad news, C comfort; F5 the NPC in focus at the table (the default), F6 the whole table, F1–F4
// a close-up camera (front, three-quarter, forehead, eye and cheek); P pause, N one tick while
// paused, M slow motion (¼ speed); Esc quits. The inn (room, table, bodies) and the HUD are the
// headless playthrough's (scene.cpp); the panel shows what each NPC feels and what their body does,
// and offers the same actions.
#include "window.hpp"
#include <components/face.hpp>

#include "scene.hpp"

#include <GLFW/glfw3.h>
#include <imgui.h>

#include <algorithm>
#include <cstdio>
#include <optional>

#include <components/emotion.hpp>
#include <systems/render/render_system.hpp>
#include <xf/render/context.hpp>
#include <xf/render/error.hpp>
#include <xf/render/frame_timer.hpp>
#include <xf/render/image.hpp>
#include <xf/render/imgui_layer.hpp>
#include <xf/render/renderer.hpp>

namespace game {

namespace {

struct Controls {
  std::uint32_t selected = 0;
  bool paused = false;
  bool step = false;   // paused: run one fixed tick on the next frame
  float speed = 1.0f;  // 1, or slow motion
  enum class View { focus, table, preset } view = View::focus;
  xf::render::CameraPreset camera = xf::render::CameraPreset::front;
  std::array<bool, GLFW_KEY_LAST + 1> was_down{};
  bool was_clicking = false;
};

constexpr float slow_motion = 0.25f;  // M: a quarter of real time

// Edge-triggered key press (one action per press, however long the key is held).
bool pressed(GLFWwindow* window, Controls& c, int key) {
  const bool down = glfwGetKey(window, key) == GLFW_PRESS;
  const bool edge = down && !c.was_down[static_cast<std::size_t>(key)];
  c.was_down[static_cast<std::size_t>(key)] = down;
  return edge;
}

void act(GameSession& s, const Controls& c, PlayerAction action) {
  // Due on the next tick: the appraisal runs in the gameplay stage.
  queue_action(s.world, PlayerEvent{xf::clock(s.world).tick, c.selected, action, 1.0f});
}

void keyboard(GLFWwindow* window, GameSession& s, Controls& c) {
  for (std::uint32_t i = 0; i < s.npcs.size() && i < 8; ++i)
    if (pressed(window, c, GLFW_KEY_1 + static_cast<int>(i))) c.selected = i;
  const std::pair<int, PlayerAction> keys[] = {
      {GLFW_KEY_T, PlayerAction::talk},   {GLFW_KEY_S, PlayerAction::scare},    {GLFW_KEY_A, PlayerAction::amuse},
      {GLFW_KEY_I, PlayerAction::insult}, {GLFW_KEY_B, PlayerAction::bad_news}, {GLFW_KEY_C, PlayerAction::comfort}};
  for (const auto& [key, action] : keys)
    if (pressed(window, c, key)) act(s, c, action);
  const std::pair<int, xf::render::CameraPreset> cams[] = {{GLFW_KEY_F1, xf::render::CameraPreset::front},
                                                           {GLFW_KEY_F2, xf::render::CameraPreset::three_quarter},
                                                           {GLFW_KEY_F3, xf::render::CameraPreset::forehead},
                                                           {GLFW_KEY_F4, xf::render::CameraPreset::eye_cheek}};
  for (const auto& [key, preset] : cams)
    if (pressed(window, c, key)) {
      c.camera = preset;
      c.view = Controls::View::preset;
    }
  if (pressed(window, c, GLFW_KEY_F5)) c.view = Controls::View::focus;
  if (pressed(window, c, GLFW_KEY_F6)) c.view = Controls::View::table;
  if (pressed(window, c, GLFW_KEY_P)) c.paused = !c.paused;
  if (pressed(window, c, GLFW_KEY_N)) c.step = true;
  if (pressed(window, c, GLFW_KEY_M)) c.speed = c.speed < 1.0f ? 1.0f : slow_motion;
  if (pressed(window, c, GLFW_KEY_ESCAPE)) glfwSetWindowShouldClose(window, GLFW_TRUE);
}

void panel(GameSession& s, Controls& c, double fps) {
  ImGui::SetNextWindowPos(ImVec2(10, 40), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSize(ImVec2(300, 420), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowCollapsed(true, ImGuiCond_FirstUseEver);
  ImGui::Begin("The inn");
  ImGui::Text("%.0f fps, t = %.1f s%s%s", fps, xf::clock(s.world).seconds(), c.paused ? " (paused)" : "",
              c.speed < 1.0f ? " (slow motion)" : "");
  ImGui::TextWrapped(
      "click a face or 1-8 to pick, T talk, S scare, A amuse, I insult, B bad news, C comfort, F5 focus, F6 table, "
      "F1-F4 close-ups, P pause, N step, M slow motion");
  for (std::uint32_t i = 0; i < s.npcs.size(); ++i) {
    const xf::Entity e = s.npcs[i];
    const Npc& npc = s.world.get<Npc>(e);
    ImGui::PushID(static_cast<int>(i));
    if (ImGui::RadioButton(npc.name.c_str(), c.selected == i)) c.selected = i;
    const xf::Emotion& emotion = s.world.get<xf::Emotion>(e);
    for (auto k :
         {xf::EmotionKind::fear, xf::EmotionKind::happiness, xf::EmotionKind::anger, xf::EmotionKind::sadness}) {
      ImGui::ProgressBar(emotion[k], ImVec2(120, 0), "");
      ImGui::SameLine();
      ImGui::TextUnformatted(xf::emotion_name(k).data());
    }
    const BodySigns b = body_signs(s.world, e);
    ImGui::Text("beads %u  sweat %u  tears %u  wet %u", b.sweat_beads, b.sweat_drops, b.tear_drops, b.wet_vertices);
    ImGui::PopID();
    ImGui::Separator();
  }
  const std::pair<const char*, PlayerAction> buttons[] = {
      {"talk", PlayerAction::talk},     {"scare", PlayerAction::scare},       {"amuse", PlayerAction::amuse},
      {"insult", PlayerAction::insult}, {"bad news", PlayerAction::bad_news}, {"comfort", PlayerAction::comfort}};
  int n = 0;
  for (const auto& [label, action] : buttons) {
    if (n++ % 3 != 0) ImGui::SameLine();
    if (ImGui::Button(label)) act(s, c, action);
  }
  auto& settings = s.world.resource<xf::RenderSettings>();
  const char* styles[] = {"particle", "texture", "dropping", "off"};
  int style = static_cast<int>(settings.sweat);
  if (ImGui::Combo("sweat", &style, styles, 4)) settings.sweat = static_cast<xf::SweatStyle>(style);
  ImGui::Checkbox("tears", &settings.tears);
  ImGui::End();
}

}  // namespace

int run_window(GameSession& s, const WindowOptions& options) {
  try {
    xf::render::GlContext context(
        xf::render::ContextOptions{options.width, options.height, true, true, "ExtremeFace — the inn"});
    int fb_w = options.width, fb_h = options.height;
    context.framebuffer_size(fb_w, fb_h);
    auto renderer = std::make_shared<xf::render::Renderer>(xf::render::RendererOptions{fb_w, fb_h, 4});
    xf::render::ImGuiLayer ui(context, xf::render::ImGuiOptions{15.0f});
    xf::install_render(s.world, s.schedule, renderer);
    Controls controls;
    const xf::FaceMesh& mesh = s.world.resource<xf::FaceLibrary>().get(s.mesh);

    xf::render::FrameTimer timer;
    long frames = 0;
    std::optional<xf::render::Camera> last_camera;  // what the last frame was seen through (for picking)
    while (!context.should_close()) {
      glfwPollEvents();
      const double dt = timer.tick();

      ui.begin_frame();
      if (!ui.wants_keyboard()) keyboard(context.window(), s, controls);
      // A click on a face picks that NPC, in the view the last frame showed.
      const bool click = glfwGetMouseButton(context.window(), GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS;
      if (click && !controls.was_clicking && !ui.wants_mouse() && last_camera) {
        double x = 0.0, y = 0.0;
        glfwGetCursorPos(context.window(), &x, &y);
        int win_w = 1, win_h = 1;
        glfwGetWindowSize(context.window(), &win_w, &win_h);
        const glm::vec2 cursor(
            static_cast<float>(x) * static_cast<float>(fb_w) / static_cast<float>(std::max(win_w, 1)),
            static_cast<float>(y) * static_cast<float>(fb_h) / static_cast<float>(std::max(win_h, 1)));
        if (const int seat = pick_npc(s, *last_camera, fb_w, fb_h, cursor); seat >= 0)
          controls.selected = static_cast<std::uint32_t>(seat);
      }
      controls.was_clicking = click;
      panel(s, controls, timer.fps());

      // Frame the selected NPC with the chosen camera, in the inn.
      const xf::Face& face = s.world.get<xf::Face>(s.npcs[controls.selected]);
      auto& settings = s.world.resource<xf::RenderSettings>();
      const float aspect = static_cast<float>(fb_w) / static_cast<float>(std::max(fb_h, 1));
      dress_the_inn(s, settings);
      if (controls.view == Controls::View::focus)
        settings.camera_override = focus_camera(s, controls.selected, aspect);
      else if (controls.view == Controls::View::table)
        settings.camera_override = table_camera(s, aspect);
      else
        settings.camera_override =
            xf::render::preset_camera(controls.camera, renderer->face_frame(mesh), aspect, face.face_to_world);
      char caption[96];
      std::snprintf(caption, sizeof caption, "t = %.1f s%s   %s", xf::clock(s.world).seconds(),
                    controls.paused ? " (paused)" : "", s.world.get<Npc>(s.npcs[controls.selected]).name.c_str());
      draw_hud(s, *settings.camera_override, fb_w, fb_h, caption, static_cast<int>(controls.selected));
      last_camera = settings.camera_override;
      // Real time drives the fixed ticks (the clock clamps hitches), slowed in slow motion; paused: no
      // ticks, still drawn, and N steps one tick.
      const std::int64_t tick_ns = xf::clock(s.world).tick_ns;
      const std::int64_t frame_ns =
          controls.paused ? (controls.step ? tick_ns : 0) : static_cast<std::int64_t>(dt * 1e9 * controls.speed);
      controls.step = false;
      context.framebuffer_size(fb_w, fb_h);
      if (fb_w > 0 && fb_h > 0 && (fb_w != renderer->width() || fb_h != renderer->height()))
        renderer->resize(fb_w, fb_h);
      // The camera frames the selected NPC: part of the game's state (its level of detail follows).
      s.world.resource<GameCamera>().focus_seat = static_cast<std::int32_t>(controls.selected);
      xf::run_frame(s.world, s.schedule, frame_ns);
      renderer->present(fb_w, fb_h);
      ui.end_frame();
      const bool last = options.max_frames > 0 && ++frames >= options.max_frames;
      // The screenshot is what the window shows: the frame, the HUD and the panel.
      if (last && options.screenshot) xf::render::write_png(*options.screenshot, context.read_framebuffer());
      context.swap_buffers();
      if (last) break;
    }
    if (options.screenshot && options.max_frames <= 0)
      xf::render::write_png(*options.screenshot, renderer->read_pixels());
    // The world outlives this window: drop its handle on the renderer while the GL context that
    // owns the renderer's objects is still current.
    s.world.resource<xf::RenderTarget>().renderer.reset();
    return 0;
  } catch (const xf::render::RenderError& e) {
    std::fprintf(stderr, "extreme_face_game: cannot open the game window (%s): %s\n", e.code().c_str(), e.what());
    return 1;
  }
}

}  // namespace game
