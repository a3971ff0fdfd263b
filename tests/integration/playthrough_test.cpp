// The headless playthrough (the README's main job) with no display: the default evening of six
// NPCs reaches each extreme on the NPC it targets, the emotions spread to the neighbours, and the
// frames exist and show those NPCs (checked through the ids image).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>

#include <components/emotion.hpp>
#include <xf/render/context.hpp>
#include <xf/render/error.hpp>
#include <xf/render/image.hpp>
#include <xf/render/materials.hpp>
#include <xf/render/renderer.hpp>

#include "game.hpp"
#include "playthrough.hpp"
#include "scene.hpp"

namespace {

namespace fs = std::filesystem;

float felt(const game::GameSession& s, std::uint32_t seat, xf::EmotionKind k) {
  return s.world.get<xf::Emotion>(s.npcs.at(seat))[k];
}
bool shows(const game::GameSession& s, std::uint32_t seat, const std::string& word) {
  const auto w = game::body_words(s, seat);
  return std::find(w.begin(), w.end(), word) != w.end();
}

TEST(Playthrough, DefaultEveningReachesEachExtremeAndItsFramesShowTheNpcs) {
  ::unsetenv("DISPLAY");      // the main job needs no display
  game::GameOptions options;  // the default: six NPCs, the built-in evening
  std::string error;
  auto s = game::create_session(options, error);
  ASSERT_NE(s, nullptr) << error;
  ASSERT_EQ(s->npcs.size(), 6u);

  game::PlaythroughOptions p;
  p.out_dir = fs::path(XF_TEST_OUTPUT_DIR) / "playthrough";
  p.width = 320;
  p.height = 180;
  p.seconds = 12.0;
  p.beats = {1.0, 5.2, 10.5, 12.0};
  p.video_fps = 0.0;
  p.ids = true;
  game::PlaythroughReport report;
  ASSERT_TRUE(game::play_evening(*s, p, report, error)) << error;
  EXPECT_NE(report.backend.find("EGL"), std::string::npos) << "rendered without a display: " << report.backend;

  // Each extreme on the NPC it targets: Ada sweats and pales, Bram laughs till he cries, Cleo
  // flushes with anger, Dario weeps.
  const auto ada = game::body_signs(s->world, s->npcs[0]), bram = game::body_signs(s->world, s->npcs[1]);
  const auto dario = game::body_signs(s->world, s->npcs[3]);
  EXPECT_GT(felt(*s, 0, xf::EmotionKind::fear), 0.5f);
  EXPECT_GT(ada.sweat_beads, 100u) << "beads over the forehead";
  EXPECT_TRUE(shows(*s, 0, "sweating"));
  EXPECT_TRUE(shows(*s, 0, "pale"));
  EXPECT_GT(felt(*s, 1, xf::EmotionKind::happiness), 0.6f);
  EXPECT_GT(bram.tear_drops, 0u);
  EXPECT_GT(felt(*s, 2, xf::EmotionKind::anger), 0.5f);
  EXPECT_TRUE(shows(*s, 2, "flushed"));
  EXPECT_GT(felt(*s, 3, xf::EmotionKind::sadness), 0.7f);
  EXPECT_GT(dario.tear_drops, 5u);
  // ... and the neighbours caught some of it: Edda (next to Ada) is afraid, Finn (next to Dario) sad.
  EXPECT_GT(felt(*s, 4, xf::EmotionKind::fear), 0.1f);
  EXPECT_GT(felt(*s, 5, xf::EmotionKind::sadness), 0.2f);

  // The frames exist, at the asked size, and show the NPC in focus: skin in the ids image where
  // the focus camera sees that NPC's face.
  ASSERT_EQ(report.beats.size(), 4u);
  EXPECT_TRUE(fs::exists(report.contact_sheet));
  EXPECT_TRUE(fs::exists(report.summary));
  const xf::render::Image sheet = xf::render::read_png(report.contact_sheet);
  EXPECT_GT(sheet.width, 4 * 160);
  EXPECT_GT(sheet.height, 6 * 90);
  for (std::size_t i = 0; i < report.beats.size(); ++i) {
    const game::BeatRecord& beat = report.beats[i];
    const xf::render::Image frame = xf::render::read_png(p.out_dir / beat.focus_frame);
    EXPECT_EQ(frame.width, 320);
    EXPECT_EQ(frame.height, 180);
    ASSERT_EQ(beat.tiles.size(), 6u);
    for (const std::string& tile : beat.tiles) EXPECT_TRUE(fs::exists(p.out_dir / tile)) << tile;
    if (beat.focus_seat < 0) continue;
    EXPECT_TRUE(fs::exists(p.out_dir / beat.detail_frame)) << "the body up close at beat " << i + 1;
    const std::string ids_name = "ids_" + std::string(i + 1 < 10 ? "0" : "") + std::to_string(i + 1) + "_focus.png";
    const xf::render::Image ids = xf::render::read_png(p.out_dir / ids_name);
    const auto seat = static_cast<std::uint32_t>(beat.focus_seat);
    const xf::render::Camera cam = game::focus_camera(*s, seat, 320.0f / 180.0f);
    const glm::vec3 centre = game::seat_pose(seat, 6, s->head_frame).head_centre;
    const glm::vec4 clip = cam.projection(320.0f / 180.0f) * cam.view() * glm::vec4(centre, 1.0f);
    const int x = static_cast<int>((0.5f + 0.5f * clip.x / clip.w) * 320.0f),
              y = static_cast<int>((0.5f - 0.5f * clip.y / clip.w) * 180.0f);
    ASSERT_TRUE(x >= 0 && x < 320 && y >= 0 && y < 180) << "beat " << i + 1;
    int skin = 0;
    for (int dy = -6; dy <= 6; ++dy)
      for (int dx = -6; dx <= 6; ++dx)
        skin += ids.pixel(std::clamp(x + dx, 0, 319), std::clamp(y + dy, 0, 179))[0] ==
                static_cast<int>(xf::render::PixelMaterial::skin);
    EXPECT_GT(skin, 60) << "beat " << i + 1 << ": the face of the NPC in focus is in the middle of the frame";
  }
}

}  // namespace

// The EGL backend of GlContext: no display, a pbuffer as the default framebuffer that present()
// and read_framebuffer() use like a window's; props are drawn opaque and marked "other" in the ids.
TEST(Playthrough, EglSurfacelessContextDrawsPropsWithoutADisplay) {
  ::unsetenv("DISPLAY");
  using namespace xf::render;
  ASSERT_TRUE(GlContext::egl_surfaceless_available());
  GlContext context(ContextOptions{96, 64, false, false, "egl test", ContextBackend::egl_surfaceless});
  EXPECT_EQ(context.backend(), ContextBackend::egl_surfaceless);
  EXPECT_EQ(context.window(), nullptr);
  int w = 0, h = 0;
  context.framebuffer_size(w, h);
  EXPECT_EQ(w, 96);
  EXPECT_EQ(h, 64);
  Renderer renderer(RendererOptions{96, 64, 4});
  FrameDesc frame;
  frame.camera.eye = {0.0f, 0.0f, 3.0f};
  frame.camera.far_plane = 10.0f;
  Prop box;
  box.albedo = glm::vec3(0.0f);
  box.emission = glm::vec3(0.8f, 0.1f, 0.1f);
  frame.props.push_back(box);
  frame.ids = true;
  renderer.render(frame);
  renderer.present(96, 64);
  const Image shown = context.read_framebuffer();
  ASSERT_EQ(shown.width, 96);
  const std::uint8_t* centre = shown.pixel(48, 32);
  EXPECT_GT(centre[0], 200);
  EXPECT_LT(centre[1], 120);
  const std::uint8_t* corner = shown.pixel(2, 2);
  EXPECT_LT(corner[0], 80) << "the background around the box";
  EXPECT_EQ(renderer.read_ids().pixel(48, 32)[0], static_cast<int>(PixelMaterial::other));
  EXPECT_THROW(GlContext(ContextOptions{64, 64, true, false, "visible", ContextBackend::egl_surfaceless}), RenderError);
}
