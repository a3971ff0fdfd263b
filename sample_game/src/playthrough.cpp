#include "playthrough.hpp"

#include <epoxy/gl.h>
#include <imgui.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <sstream>

#include <components/face.hpp>
#include <systems/render/render_system.hpp>
#include <xf/ecs/clock.hpp>
#include <xf/render/context.hpp>
#include <xf/render/error.hpp>
#include <xf/render/image.hpp>
#include <xf/render/imgui_layer.hpp>
#include <xf/render/renderer.hpp>

#include "npc.hpp"
#include "scene.hpp"

namespace game {

namespace fs = std::filesystem;

fs::path find_on_path(const std::string& program) {
  const char* path = std::getenv("PATH");
  if (path == nullptr) return {};
  std::stringstream dirs(path);
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    if (dir.empty()) continue;
    const fs::path candidate = fs::path(dir) / program;
    if (::access(candidate.c_str(), X_OK) == 0) return candidate;
  }
  return {};
}

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// The GL context for headless frames: EGL surfaceless first (no display needed), else a hidden
// GLFW window where a display exists.
std::unique_ptr<xf::render::GlContext> headless_context(int w, int h, std::string& backend, std::string& error) {
  using xf::render::ContextBackend;
  std::string egl_error;
  try {
    auto c = std::make_unique<xf::render::GlContext>(
        xf::render::ContextOptions{w, h, false, false, "ExtremeFace playthrough", ContextBackend::egl_surfaceless});
    backend = "EGL (Mesa surfaceless)";
    return c;
  } catch (const xf::render::RenderError& e) {
    egl_error = e.code() + ": " + e.what();
  }
  try {
    auto c = std::make_unique<xf::render::GlContext>(
        xf::render::ContextOptions{w, h, false, false, "ExtremeFace playthrough"});
    backend = "GLFW hidden window";
    return c;
  } catch (const xf::render::RenderError& e) {
    error = "no OpenGL context for the playthrough: EGL surfaceless failed (" + egl_error + ") and so did a window (" +
            e.code() + ": " + e.what() + ")";
  }
  return nullptr;
}

struct LastAction {
  bool any = false;
  ScriptedAction action;
};
// The player's last action on `seat` at or before `t` (talk counts only if nothing else happened).
LastAction last_action(const GameSession& s, std::uint32_t seat, double t) {
  LastAction last;
  for (const ScriptedAction& a : s.script) {
    if (a.seat != seat || a.at_s > t + 1e-9) continue;
    if (a.action == PlayerAction::talk && last.any && last.action.action != PlayerAction::talk) continue;
    last.any = true;
    last.action = a;
  }
  return last;
}

// The NPC the beat is about: the target of the latest action other than talk, at or before t.
int focus_at(const GameSession& s, double t) {
  int seat = -1;
  double at = -1.0;
  for (const ScriptedAction& a : s.script)
    if (a.action != PlayerAction::talk && a.at_s <= t + 1e-9 && a.at_s >= at) {
      at = a.at_s;
      seat = static_cast<int>(a.seat);
    }
  return seat;
}

std::string action_text(const ScriptedAction& a) {
  char buffer[64];
  std::string name = action_name(a.action);
  std::replace(name.begin(), name.end(), '_', ' ');
  if (std::abs(a.strength - 1.0f) > 1e-3f)
    std::snprintf(buffer, sizeof buffer, "%s x%.1f at %.1f s", name.c_str(), a.strength, a.at_s);
  else
    std::snprintf(buffer, sizeof buffer, "%s at %.1f s", name.c_str(), a.at_s);
  return buffer;
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

void opaque(xf::render::Image& image) {
  for (std::size_t i = 3; i < image.rgba.size(); i += 4) image.rgba[i] = 255;
}

// Runs whole ticks until the clock reaches `t` seconds.
void advance_to(GameSession& s, double t) {
  const auto& clk = xf::clock(s.world);
  const auto target = static_cast<std::uint64_t>(std::llround(t * 1e9 / static_cast<double>(clk.tick_ns)));
  while (clk.tick < target) xf::run_frame(s.world, s.schedule, clk.tick_ns);
}

// An ffmpeg child reading raw RGBA frames on stdin.
struct Encoder {
  FILE* pipe = nullptr;
  ~Encoder() {
    if (pipe != nullptr) pclose(pipe);
  }
};

class Stage {
 public:
  Stage(GameSession& s, const PlaythroughOptions& o, xf::render::GlContext& context)
      : s_(s),
        o_(o),
        context_(context),
        renderer_(std::make_shared<xf::render::Renderer>(xf::render::RendererOptions{o.width, o.height, o.msaa})),
        tiles_(std::make_shared<xf::render::Renderer>(
            xf::render::RendererOptions{std::max(o.width / 2, 16), std::max(o.height / 2, 16), o.msaa})),
        video_(o.video_fps > 0.0 ? std::make_shared<xf::render::Renderer>(
                                       xf::render::RendererOptions{o.width, o.height, o.video_msaa})
                                 : nullptr),
        ui_(context, xf::render::ImGuiOptions{15.0f, 1.0f / 30.0f}) {
    settings_.sweat = xf::SweatStyle::particle;
  }
  ~Stage() { glDeleteTextures(static_cast<GLsizei>(textures_.size()), textures_.data()); }

  float aspect() const { return static_cast<float>(o_.width) / static_cast<float>(o_.height); }

  // One frame through `camera`: the renderer (the same path as the window), then optionally the HUD
  // over it in the default framebuffer, read back.
  enum class Target { beat, tile, video };
  // `only_seat` >= 0: draw that NPC's face alone (a close-up: the neighbours are out of frame, and
  // each face drawn costs its skin detail and vertex work even when off screen).
  xf::render::Image frame(const xf::render::Camera& camera, bool hud, const std::string& caption, int focus,
                          bool ids = false, Target target = Target::beat, int only_seat = -1) {
    const auto t0 = Clock::now();
    xf::render::Renderer& r = target == Target::tile              ? *tiles_
                              : target == Target::video && video_ ? *video_
                                                                  : *renderer_;
    dress_the_inn(s_, settings_);
    settings_.camera_override = camera;
    settings_.ids = ids;
    xf::render::FrameDesc desc = xf::build_frame(s_.world, r, settings_);
    if (only_seat >= 0) {
      const glm::vec4 where = s_.world.get<xf::Face>(s_.npcs.at(static_cast<std::size_t>(only_seat))).face_to_world[3];
      std::erase_if(desc.faces, [&](const xf::render::FaceInstance& f) { return f.face_to_world[3] != where; });
    }
    r.render(desc);
    if (std::getenv("XF_PROFILE")) {
      glFinish();
      std::fprintf(stderr, "%dx%d faces %zu render %.1f ms\n", r.width(), r.height(), desc.faces.size(),
                   1000 * since(t0));
    }
    xf::render::Image image;
    if (hud || !caption.empty()) {
      r.present(o_.width, o_.height);
      ui_.begin_frame();
      if (hud)
        draw_hud(s_, camera, o_.width, o_.height, caption, focus);
      else
        draw_caption(caption);
      ui_.end_frame();
      image = context_.read_framebuffer();
    } else {
      image = r.read_pixels();
      opaque(image);
    }
    ++frames_;
    const double took = since(t0);
    render_seconds_ += took;
    by_kind_[static_cast<std::size_t>(target)].frames += 1;
    by_kind_[static_cast<std::size_t>(target)].seconds += took;
    return image;
  }

  xf::render::Image ids() const { return renderer_->read_ids(); }

  // The contact sheet: tiles (rows = seats, columns = beats) laid out and captioned with ImGui in
  // an offscreen framebuffer of the sheet's size.
  xf::render::Image sheet(const std::vector<std::vector<xf::render::Image>>& tiles,
                          const std::vector<BeatRecord>& beats) {
    const auto t0 = Clock::now();
    const int rows = static_cast<int>(tiles.size()), cols = static_cast<int>(beats.size());
    const int tw = tiles.empty() || tiles[0].empty() ? 320 : tiles[0][0].width,
              th = tiles.empty() || tiles[0].empty() ? 180 : tiles[0][0].height;
    const int label_w = 150, header_h = 46, gap = 4, caption_h = 38;
    const int W = label_w + cols * (tw + gap) + gap, H = header_h + rows * (th + caption_h + gap) + gap;
    GLuint fbo = 0, colour = 0;
    glGenFramebuffers(1, &fbo);
    glGenTextures(1, &colour);
    glBindTexture(GL_TEXTURE_2D, colour);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, W, H, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, colour, 0);
    glViewport(0, 0, W, H);
    glClearColor(0.06f, 0.05f, 0.045f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
    for (const auto& row : tiles)
      for (const auto& tile : row) {
        GLuint tex = 0;
        glGenTextures(1, &tex);
        glBindTexture(GL_TEXTURE_2D, tex);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
        glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
        glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, tile.width, tile.height, 0, GL_RGBA, GL_UNSIGNED_BYTE,
                     tile.rgba.data());
        textures_.push_back(tex);
      }
    ui_.begin_frame(W, H);
    ImDrawList* dl = ImGui::GetForegroundDrawList();
    ImFont* font = ImGui::GetFont();
    const float fs = ImGui::GetFontSize();
    dl->AddText(font, fs * 1.1f, ImVec2(10, 4), IM_COL32(255, 225, 170, 255), "The evening");
    dl->AddText(font, fs * 1.1f, ImVec2(10, 4 + fs * 1.1f), IM_COL32(255, 225, 170, 255), "at the inn");
    for (int c = 0; c < cols; ++c) {
      const float x = static_cast<float>(label_w + gap + c * (tw + gap));
      char head[96];
      const int f = beats[static_cast<std::size_t>(c)].focus_seat;
      std::snprintf(head, sizeof head, "beat %d  t = %.1f s%s%s", c + 1, beats[static_cast<std::size_t>(c)].at_s,
                    f >= 0 ? "  focus: " : "",
                    f >= 0 ? s_.world.get<Npc>(s_.npcs[static_cast<std::size_t>(f)]).name.c_str() : "");
      dl->PushClipRect(ImVec2(x, 0), ImVec2(x + static_cast<float>(tw), static_cast<float>(header_h)), true);
      dl->AddText(font, fs * 1.1f, ImVec2(x + 4, 16), IM_COL32(235, 235, 235, 255), head);
      dl->PopClipRect();
    }
    std::size_t k = 0;
    for (int r = 0; r < rows; ++r) {
      const float y = static_cast<float>(header_h + r * (th + caption_h + gap));
      const Npc& npc = s_.world.get<Npc>(s_.npcs[static_cast<std::size_t>(r)]);
      char label[96];
      std::snprintf(label, sizeof label, "%s", npc.name.c_str());
      dl->AddText(font, fs * 1.35f, ImVec2(10, y + 10), IM_COL32(255, 240, 220, 255), label);
      std::snprintf(label, sizeof label, "skin type %s", fitzpatrick_name(npc.skin));
      dl->AddText(ImVec2(10, y + 38), IM_COL32(200, 190, 180, 255), label);
      const Temperament& t = npc.temperament;
      std::snprintf(label, sizeof label, "fear %.2f humour %.2f", t.fearfulness, t.humour);
      dl->AddText(font, fs * 0.8f, ImVec2(10, y + 60), IM_COL32(170, 160, 150, 255), label);
      std::snprintf(label, sizeof label, "tender %.2f temper %.2f", t.sensitivity, t.temper);
      dl->AddText(font, fs * 0.8f, ImVec2(10, y + 76), IM_COL32(170, 160, 150, 255), label);
      for (int c = 0; c < cols; ++c, ++k) {
        const float x = static_cast<float>(label_w + gap + c * (tw + gap));
        const bool focus = beats[static_cast<std::size_t>(c)].focus_seat == r;
        dl->AddImage(reinterpret_cast<ImTextureID>(static_cast<std::uintptr_t>(textures_[k])), ImVec2(x, y),
                     ImVec2(x + static_cast<float>(tw), y + static_cast<float>(th)));
        if (focus)
          dl->AddRect(ImVec2(x - 1, y - 1), ImVec2(x + static_cast<float>(tw) + 1, y + static_cast<float>(th) + 1),
                      IM_COL32(255, 200, 90, 255), 0.0f, 0, 2.5f);
        const std::string& cap = beats[static_cast<std::size_t>(c)].captions[static_cast<std::size_t>(r)];
        const auto nl = cap.find('\n');
        // Each caption stays under its own tile.
        dl->PushClipRect(ImVec2(x, y), ImVec2(x + static_cast<float>(tw), y + static_cast<float>(th + caption_h)),
                         true);
        dl->AddText(ImVec2(x + 3, y + static_cast<float>(th) + 2), IM_COL32(230, 230, 230, 255),
                    cap.substr(0, nl).c_str());
        if (nl != std::string::npos)
          dl->AddText(ImVec2(x + 3, y + static_cast<float>(th) + 2 + fs), IM_COL32(255, 200, 140, 255),
                      cap.substr(nl + 1).c_str());
        dl->PopClipRect();
      }
    }
    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    ui_.end_frame();
    xf::render::Image image(W, H);
    std::vector<std::uint8_t> rows_up(image.rgba.size());
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, W, H, GL_RGBA, GL_UNSIGNED_BYTE, rows_up.data());
    const std::size_t stride = static_cast<std::size_t>(W) * 4u;
    for (int y = 0; y < H; ++y)
      std::copy_n(rows_up.data() + static_cast<std::size_t>(H - 1 - y) * stride, stride,
                  image.rgba.data() + static_cast<std::size_t>(y) * stride);
    opaque(image);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glDeleteFramebuffers(1, &fbo);
    glDeleteTextures(1, &colour);
    render_seconds_ += since(t0);
    return image;
  }

  int frames() const { return frames_; }
  const std::array<PlaythroughReport::Kind, 3>& by_kind() const { return by_kind_; }
  double render_seconds() const { return render_seconds_; }

 private:
  GameSession& s_;
  const PlaythroughOptions& o_;
  xf::render::GlContext& context_;
  std::shared_ptr<xf::render::Renderer> renderer_, tiles_, video_;  // beat frames, close-ups, video frames
  xf::render::ImGuiLayer ui_;
  xf::RenderSettings settings_;
  std::vector<GLuint> textures_;
  int frames_ = 0;
  std::array<PlaythroughReport::Kind, 3> by_kind_{};  // beat, tile, video
  double render_seconds_ = 0.0;
};

std::string caption_for(const GameSession& s, std::uint32_t seat, double t) {
  const LastAction last = last_action(s, seat, t);
  const auto [emotion, value] = leading_emotion(s, seat);
  char line[160];
  std::snprintf(line, sizeof line, "%.1f s  you: %s", t, last.any ? action_text(last.action).c_str() : "-");
  std::string words;
  for (const std::string& w : body_words(s, seat)) words += ", " + w;
  char second[160];
  if (emotion == "calm")
    std::snprintf(second, sizeof second, "calm%s", words.c_str());
  else
    std::snprintf(second, sizeof second, "%s %.2f%s", emotion.c_str(), value, words.c_str());
  return std::string(line) + "\n" + second;
}

std::string detail_caption(const GameSession& s, std::uint32_t seat, double t) {
  std::string words;
  for (const std::string& w : body_words(s, seat)) words += (words.empty() ? "" : ", ") + w;
  const auto [emotion, value] = leading_emotion(s, seat);
  char line[200];
  std::snprintf(line, sizeof line, "t = %.1f s   %s: %s %.2f%s%s", t, s.world.get<Npc>(s.npcs[seat]).name.c_str(),
                emotion.c_str(), value, words.empty() ? "" : ", ", words.c_str());
  return line;
}

std::string focus_caption(const GameSession& s, int focus, double t) {
  char line[200];
  if (focus < 0) {
    std::snprintf(line, sizeof line, "t = %.1f s   the table", t);
    return line;
  }
  const LastAction last = last_action(s, static_cast<std::uint32_t>(focus), t);
  const std::string& name = s.world.get<Npc>(s.npcs[static_cast<std::size_t>(focus)]).name;
  std::snprintf(line, sizeof line, "t = %.1f s   you: %s %s", t, last.any ? action_text(last.action).c_str() : "-",
                name.c_str());
  return line;
}

}  // namespace

bool play_evening(GameSession& s, const PlaythroughOptions& o, PlaythroughReport& report, std::string& error) {
  const auto wall0 = Clock::now();
  std::error_code ec;
  fs::create_directories(o.out_dir / "tiles", ec);
  if (ec) {
    error = "cannot create " + (o.out_dir / "tiles").string() + ": " + ec.message();
    return false;
  }
  // Pictures of an earlier run would mix with this one's.
  for (const fs::path& dir : {o.out_dir, o.out_dir / "tiles"})
    for (const auto& entry : fs::directory_iterator(dir, ec))
      if (entry.is_regular_file() && entry.path().extension() == ".png") fs::remove(entry.path(), ec);
  std::string backend;
  auto context = headless_context(o.width, o.height, backend, error);
  if (!context) return false;
  report.backend = backend;
  report.gl_renderer = context->renderer_name();
  try {
    Stage stage(s, o, *context);
    std::vector<double> beats = o.beats;
    std::erase_if(beats, [&](double b) { return !(b >= 0.0) || b > o.seconds + 1e-9; });
    std::sort(beats.begin(), beats.end());

    // Video: raw RGBA to ffmpeg's stdin.
    Encoder encoder;
    const fs::path ffmpeg = find_on_path("ffmpeg");
    const fs::path video = o.out_dir / "playthrough.mp4";
    fs::remove(video, ec);
    if (o.video_fps > 0.0 && o.encode_mp4) {
      if (ffmpeg.empty())
        report.video_note = "ffmpeg is not on PATH (scripts/setup-deps.sh installs it): no MP4";
      else {
        char command[1024];
        std::snprintf(command, sizeof command,
                      "'%s' -loglevel error -y -f rawvideo -pix_fmt rgba -s %dx%d -framerate %g -i - -c:v libx264 "
                      "-preset veryfast "
                      "-pix_fmt yuv420p -crf 22 '%s'",
                      ffmpeg.c_str(), o.width, o.height, o.video_fps, video.c_str());
        encoder.pipe = popen(command, "w");
        if (encoder.pipe == nullptr) report.video_note = "cannot start ffmpeg: no MP4";
      }
    }

    // Close-ups and the contact sheet: the regulars' table (a crowd's guests are in the wide shots).
    const auto shown = std::min(static_cast<std::uint32_t>(s.npcs.size()), main_table_seats);
    std::vector<std::vector<xf::render::Image>> tiles(shown);
    const double frame_dt = o.video_fps > 0.0 ? 1.0 / o.video_fps : 0.0;
    std::size_t next_beat = 0;
    long video_frame = 0;
    // The video's camera drifts towards whoever is in focus (a critically damped follow).
    glm::vec3 follow_eye{0.0f}, follow_target{0.0f};
    bool follow_init = false;
    const auto simulate = [&](double t) {
      const auto t0 = Clock::now();
      advance_to(s, t);
      report.simulate_seconds += since(t0);
    };
    for (;;) {
      const double t_video = frame_dt > 0.0 ? static_cast<double>(video_frame) * frame_dt : 1e300;
      const double t_beat = next_beat < beats.size() ? beats[next_beat] : 1e300;
      const double t = std::min(t_video, t_beat);
      if (t > o.seconds + 1e-9) break;
      simulate(t);
      if (t_beat <= t_video) {
        // A beat: the NPC in focus (or the table), the close-ups, the captions.
        BeatRecord beat;
        beat.at_s = t;
        beat.focus_seat = focus_at(s, t);
        const auto aspect = stage.aspect();
        const xf::render::Camera cam = beat.focus_seat >= 0
                                           ? focus_camera(s, static_cast<std::uint32_t>(beat.focus_seat), aspect)
                                           : table_camera(s, aspect);
        char name[64];
        std::snprintf(name, sizeof name, "beat_%02zu_focus.png", next_beat + 1);
        xf::render::write_png(o.out_dir / name,
                              stage.frame(cam, true, focus_caption(s, beat.focus_seat, t), beat.focus_seat, o.ids));
        beat.focus_frame = name;
        if (o.ids) {
          std::snprintf(name, sizeof name, "ids_%02zu_focus.png", next_beat + 1);
          xf::render::write_png(o.out_dir / name, stage.ids());
        }
        if (beat.focus_seat >= 0) {
          // The body up close (droplets are a few pixels across in the wider shots).
          const auto seat = static_cast<std::uint32_t>(beat.focus_seat);
          std::snprintf(name, sizeof name, "beat_%02zu_detail.png", next_beat + 1);
          xf::render::write_png(o.out_dir / name,
                                stage.frame(detail_camera(s, seat, aspect), false, detail_caption(s, seat, t),
                                            beat.focus_seat, false, Stage::Target::beat, beat.focus_seat));
          beat.detail_frame = name;
        }
        if (beat.focus_seat >= 0 && (next_beat == 0 || next_beat + 1 == beats.size())) {
          std::snprintf(name, sizeof name, "beat_%02zu_table.png", next_beat + 1);
          xf::render::write_png(o.out_dir / name,
                                stage.frame(table_camera(s, aspect), true, focus_caption(s, -1, t), beat.focus_seat));
          beat.table_frame = name;
        }
        for (std::uint32_t seat = 0; seat < shown; ++seat) {
          xf::render::Image close = stage.frame(closeup_camera(s, seat, aspect), false, "", -1, false,
                                                Stage::Target::tile, static_cast<int>(seat));
          const std::string npc = lower(s.world.get<Npc>(s.npcs[seat]).name);
          std::snprintf(name, sizeof name, "beat_%02zu_%s.png", next_beat + 1, npc.c_str());
          xf::render::write_png(o.out_dir / "tiles" / name, close);
          beat.tiles.push_back(std::string("tiles/") + name);
          beat.captions.push_back(caption_for(s, seat, t));
          tiles[seat].push_back(std::move(close));
        }
        report.beats.push_back(std::move(beat));
        ++next_beat;
      }
      if (t_video <= t_beat) {
        if (encoder.pipe != nullptr) {
          const int focus = focus_at(s, t);
          const float aspect = stage.aspect();
          const xf::render::Camera want =
              focus >= 0 ? focus_camera(s, static_cast<std::uint32_t>(focus), aspect) : table_camera(s, aspect);
          const xf::render::Camera wide = table_camera(s, aspect);
          // Halfway between the table and the NPC in focus, eased over ~1 s.
          const glm::vec3 eye = glm::mix(wide.eye, want.eye, 0.55f), target = glm::mix(wide.target, want.target, 0.75f);
          const float k = follow_init ? 1.0f - std::exp(-static_cast<float>(frame_dt) / 0.6f) : 1.0f;
          follow_eye = glm::mix(follow_eye, eye, k);
          follow_target = glm::mix(follow_target, target, k);
          follow_init = true;
          xf::render::Camera cam = wide;
          cam.eye = follow_eye;
          cam.target = follow_target;
          cam.fov_y_degrees = 0.5f * (wide.fov_y_degrees + want.fov_y_degrees);
          const xf::render::Image image =
              stage.frame(cam, true, focus_caption(s, focus, t), focus, false, Stage::Target::video);
          if (std::fwrite(image.rgba.data(), 1, image.rgba.size(), encoder.pipe) != image.rgba.size()) {
            pclose(encoder.pipe);
            encoder.pipe = nullptr;
            report.video_note = "ffmpeg stopped reading: no MP4";
          }
        }
        ++video_frame;
        if (encoder.pipe == nullptr) video_frame = static_cast<long>(1e15);  // no video: beats only
      }
    }
    simulate(o.seconds);
    if (encoder.pipe != nullptr) {
      const int rc = pclose(encoder.pipe);
      encoder.pipe = nullptr;
      if (rc == 0 && fs::exists(video))
        report.video = video;
      else
        report.video_note = "ffmpeg failed (exit " + std::to_string(rc) + "): no MP4";
    }
    if (!report.beats.empty()) {
      report.contact_sheet = o.out_dir / "contact_sheet.png";
      xf::render::write_png(report.contact_sheet, stage.sheet(tiles, report.beats));
    }
    report.frames_rendered = stage.frames();
    report.beat_frames = stage.by_kind()[0];
    report.closeups = stage.by_kind()[1];
    report.video_frames = stage.by_kind()[2];
    report.render_seconds = stage.render_seconds();
  } catch (const xf::render::RenderError& e) {
    error = "rendering the playthrough: " + e.code() + ": " + e.what();
    return false;
  }
  report.summary = o.out_dir / "summary.json";
  std::ofstream(report.summary) << report_json(s);
  // The beats, for tools and tests.
  std::ofstream beats_json(o.out_dir / "beats.json");
  beats_json << "{\n  \"beats\": [";
  for (std::size_t i = 0; i < report.beats.size(); ++i) {
    const BeatRecord& b = report.beats[i];
    beats_json << (i ? "," : "") << "\n    {\"at_s\": " << b.at_s << ", \"focus_seat\": " << b.focus_seat
               << ", \"focus_frame\": \"" << b.focus_frame << "\", \"table_frame\": \"" << b.table_frame
               << "\", \"detail_frame\": \"" << b.detail_frame << "\", \"tiles\": [";
    for (std::size_t k = 0; k < b.tiles.size(); ++k) beats_json << (k ? ", " : "") << "\"" << b.tiles[k] << "\"";
    beats_json << "]}";
  }
  beats_json << "\n  ]\n}\n";
  report.wall_seconds = since(wall0);
  return true;
}

}  // namespace game
