// Render tests (run under xvfb-run): coverage per camera, determinism, goldens, blush, sweat
// (particles and texture), tears, bad input and the no-display error.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>
#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>

#include <xf/render/error.hpp>
#include <xf/render/materials.hpp>

#include "procedural_face.hpp"
#include "render_helpers.hpp"

namespace xf::render::testing {
namespace {

const std::filesystem::path golden_dir = XF_RENDER_GOLDEN_DIR;

// Set XF_RENDER_DUMP=dir to keep every test render as a PNG for a person to look at.
void dump(const Image& image, const std::string& name) {
  if (const char* dir = std::getenv("XF_RENDER_DUMP")) {
    std::filesystem::create_directories(dir);
    write_png(std::filesystem::path(dir) / (name + ".png"), image);
  }
}

// With XF_RENDER_DUMP: white where two frames differ, the allowed box outlined in red.
void dump_changes(const Image& before, const Image& after, const PixelBox& box, const std::string& name) {
  if (std::getenv("XF_RENDER_DUMP") == nullptr) return;
  Image d(before.width, before.height);
  for (int y = 0; y < d.height; ++y)
    for (int x = 0; x < d.width; ++x) {
      const bool changed = std::memcmp(before.pixel(x, y), after.pixel(x, y), 3) != 0;
      const bool edge = (x == box.x0 || x == box.x1 - 1 || y == box.y0 || y == box.y1 - 1) && box.contains(x, y);
      std::uint8_t* p = d.pixel(x, y);
      p[0] = changed || edge ? 255 : 0;
      p[1] = p[2] = changed ? 255 : 0;
      p[3] = 255;
    }
  dump(d, name);
}

Image render(const FrameDesc& frame) {
  Renderer& r = test_renderer();
  r.render(frame);
  return r.read_pixels();
}

// Skin vertices in a face-space box (for the blush and tear inputs).
std::vector<float> weights_in_box(const FaceMesh& mesh, glm::vec3 centre, glm::vec3 half) {
  std::vector<float> w(mesh.rest_positions.size(), 0.0f);
  for (std::size_t v = 0; v < w.size(); ++v) {
    const glm::vec3 d = glm::abs(mesh.rest_positions[v] - centre) / half;
    const float m = std::max(d.x, std::max(d.y, d.z));
    if (m < 1.0f) w[v] = 1.0f - m * m;
  }
  return w;
}

TEST(RenderCameras, FaceCoversTheExpectedPartOfTheFrame) {
  const FaceMesh& mesh = test_face();
  for (CameraPreset preset : all_camera_presets) {
    const Image img = render(frame_for(mesh, preset));
    dump(img, "camera_" + std::string(camera_preset_name(preset)));
    const double c = coverage(img);
    SCOPED_TRACE(std::string(camera_preset_name(preset)) + " coverage " + std::to_string(c));
    switch (preset) {
      case CameraPreset::front:
      case CameraPreset::three_quarter:
        // The whole head in frame with background around it.
        EXPECT_GT(c, 0.20);
        EXPECT_LT(c, 0.80);
        break;
      case CameraPreset::forehead:
      case CameraPreset::eye_cheek:
        // Close-ups: the skin fills most of the frame.
        EXPECT_GT(c, 0.65);
        break;
    }
    // The framed feature lands near the middle of the image.
    Renderer& r = test_renderer();
    const FaceFrame& f = r.face_frame(mesh);
    const Camera cam = preset_camera(preset, f, static_cast<float>(test_width) / static_cast<float>(test_height));
    const glm::vec3 subject = preset == CameraPreset::forehead    ? f.forehead
                              : preset == CameraPreset::eye_cheek ? 0.5f * (f.left_eye + f.left_cheek)
                                                                  : f.centre;
    const glm::vec2 s = project_point(cam, subject, test_width, test_height);
    EXPECT_NEAR(s.x, test_width / 2.0, test_width * 0.1);
    EXPECT_NEAR(s.y, test_height / 2.0, test_height * 0.1);
    // And the pixel there is the face.
    EXPECT_GE(img.pixel(test_width / 2, test_height / 2)[3], 250);
  }
}

TEST(RenderDeterminism, SameInputsGiveBitIdenticalFrames) {
  const FaceMesh& mesh = test_face();
  FaceInstance inst;
  inst.texture_sweat = {0.8f, 2.0f, SweatPattern::forehead, 3.0, 7u};
  FrameDesc frame = frame_for(mesh, CameraPreset::three_quarter, &inst);
  const FaceFrame& f = test_renderer().face_frame(mesh);
  frame.droplets.push_back({f.forehead + glm::vec3(0.01f, 0.0f, 0.001f), 0.0015f});
  const Image a = render(frame);
  const Image b = render(frame);
  ASSERT_EQ(a.rgba.size(), b.rgba.size());
  EXPECT_TRUE(a.rgba == b.rgba);
  // A different camera in between must not leave state behind.
  (void)render(frame_for(mesh, CameraPreset::front));
  const Image c = render(frame);
  EXPECT_TRUE(a.rgba == c.rgba);
}

TEST(RenderGolden, EachCameraMatchesItsGoldenImage) {
  // The procedural head, not the ICT one: the goldens then change only when the renderer does,
  // not when the asset loader learns something new about the head (landmarks, regions).
  static const FaceMesh mesh = make_procedural_face();
  const bool update = std::getenv("XF_RENDER_UPDATE_GOLDEN") != nullptr;
  for (CameraPreset preset : all_camera_presets) {
    const Image img = render(frame_for(mesh, preset));
    const auto path = golden_dir / ("golden_procedural_" + std::string(camera_preset_name(preset)) + ".png");
    if (update) {
      std::filesystem::create_directories(golden_dir);
      write_png(path, img);
      continue;
    }
    ASSERT_TRUE(std::filesystem::exists(path))
        << path << " missing; run with XF_RENDER_UPDATE_GOLDEN=1 once to create it";
    const Image golden = read_png(path);
    const ImageDiff d = compare_images(img, golden, 24);
    SCOPED_TRACE(path.string());
    // Small tolerance: other Mesa versions round differently at edges and in highlights.
    EXPECT_LT(d.fraction_over_threshold, 0.01);
    EXPECT_LT(d.mean_absolute_difference, 1.5);
  }
}

TEST(RenderBlush, RaisesRedToGreenRatioOfCheekPixels) {
  const FaceMesh& mesh = test_face();
  const FaceFrame& f = test_renderer().face_frame(mesh);
  const glm::vec3 base = default_material(SurfaceKind::skin).albedo;
  std::vector<glm::vec3> neutral(mesh.rest_positions.size(), base);
  // A blush as the skin model makes it: more blood in the cheeks absorbs green, so red/green rises.
  std::vector<glm::vec3> blushed = neutral;
  const std::vector<float> wl = weights_in_box(mesh, f.left_cheek, glm::vec3(0.03f, 0.025f, 0.05f));
  const std::vector<float> wr = weights_in_box(mesh, f.right_cheek, glm::vec3(0.03f, 0.025f, 0.05f));
  for (std::size_t v = 0; v < blushed.size(); ++v) {
    const float w = std::max(wl[v], wr[v]);
    blushed[v] = glm::mix(base, glm::vec3(0.62f, 0.30f, 0.28f), w);
  }
  FaceInstance inst;
  inst.skin_albedo = neutral;
  const Image before = render(frame_for(mesh, CameraPreset::front, &inst));
  inst.skin_albedo = blushed;
  const Image after = render(frame_for(mesh, CameraPreset::front, &inst));
  dump(after, "blush_front");
  const Camera cam = frame_for(mesh, CameraPreset::front).camera;
  const PixelBox cheek =
      project_box(cam, f.left_cheek - glm::vec3(0.01f), f.left_cheek + glm::vec3(0.01f), test_width, test_height);
  ASSERT_FALSE(cheek.empty());
  const double rg0 = red_green_ratio(before, cheek), rg1 = red_green_ratio(after, cheek);
  EXPECT_GT(rg0, 1.0);
  EXPECT_GT(rg1, rg0 * 1.05) << "neutral " << rg0 << " blushed " << rg1;
  // The forehead is untouched.
  const PixelBox brow =
      project_box(cam, f.forehead - glm::vec3(0.01f), f.forehead + glm::vec3(0.01f), test_width, test_height);
  EXPECT_EQ(changes(before, after, PixelBox{}, 0).changed_inside, 0u);
  EXPECT_EQ(changes(before, after, brow, 0).changed_inside, 0u);
}

// The screen box the forehead sweat may touch: the zone between brows and hairline, widened by
// a margin for droplets standing off the skin and MSAA edges.
PixelBox forehead_box(const Camera& cam, const FaceFrame& f) {
  const glm::vec3 lo{f.centre.x - f.forehead_half_width * 1.3f, f.brow_y - 0.004f, f.forehead.z - 0.04f};
  const glm::vec3 hi{f.centre.x + f.forehead_half_width * 1.3f, f.hairline_y + 0.01f, f.forehead.z + 0.01f};
  return project_box(cam, lo, hi, test_width, test_height);
}

TEST(RenderSweat, ParticlesChangeForeheadPixelsOnly) {
  const FaceMesh& mesh = test_face();
  const FaceFrame& f = test_renderer().face_frame(mesh);
  FrameDesc frame = frame_for(mesh, CameraPreset::front);
  const Image before = render(frame);
  // Beads standing on the forehead skin.
  for (int i = -3; i <= 3; ++i)
    frame.droplets.push_back(
        {f.forehead + glm::vec3(0.01f * static_cast<float>(i), 0.004f * static_cast<float>(i % 2), 0.0008f), 0.0018f});
  const Image after = render(frame);
  dump(after, "sweat_particles_front");
  EXPECT_EQ(test_renderer().stats().droplets, frame.droplets.size());
  const ChangeStats s = changes(before, after, forehead_box(frame.camera, f));
  EXPECT_GT(s.changed_inside, 20u);
  EXPECT_EQ(s.changed_outside, 0u);
}

TEST(RenderSweat, TextureSweatChangesForeheadPixelsOnly) {
  const FaceMesh& mesh = test_face();
  const FaceFrame& f = test_renderer().face_frame(mesh);
  const Image before = render(frame_for(mesh, CameraPreset::front));
  FaceInstance inst;
  inst.texture_sweat = {1.0f, 3.0f, SweatPattern::forehead, 4.0, 11u};
  const FrameDesc frame = frame_for(mesh, CameraPreset::front, &inst);
  const Image after = render(frame);
  dump(after, "sweat_texture_front");
  dump(render(frame_for(mesh, CameraPreset::forehead, &inst)), "sweat_texture_forehead");
  EXPECT_GT(test_renderer().stats().sweat_decals, 0u);
  const ChangeStats s = changes(before, after, forehead_box(frame.camera, f));
  EXPECT_GT(s.changed_inside, 100u);
  EXPECT_EQ(s.changed_outside, 0u);
}

TEST(RenderSweat, WetnessAndOilinessRaiseTheHighlights) {
  const FaceMesh& mesh = test_face();
  FaceInstance dry;
  dry.oiliness = 0.0f;
  const Image a = render(frame_for(mesh, CameraPreset::front, &dry));
  FaceInstance oily = dry;
  oily.oiliness = 1.0f;
  const Image b = render(frame_for(mesh, CameraPreset::front, &oily));
  FaceInstance wet = dry;
  const std::vector<float> wetness(mesh.rest_positions.size(), 1.0f);
  wet.wetness = wetness;
  const Image c = render(frame_for(mesh, CameraPreset::front, &wet));
  dump(b, "oily_front");
  dump(c, "wet_front");
  // The highlights on the skin (the 98th percentile of brightness over the cheeks and forehead,
  // away from the glossy eyes) get brighter with oil, and more so with water.
  const FaceFrame& f = test_renderer().face_frame(mesh);
  const Camera cam = frame_for(mesh, CameraPreset::front).camera;
  const PixelBox skin =
      project_box(cam, glm::vec3(f.right_cheek.x, f.left_cheek.y - 0.01f, f.forehead.z - 0.02f),
                  glm::vec3(f.left_cheek.x, f.hairline_y, f.forehead.z + 0.02f), test_width, test_height);
  const auto highlight = [&](const Image& img) {
    std::vector<int> values;
    for (int y = skin.y0; y < skin.y1; ++y)
      for (int x = skin.x0; x < skin.x1; ++x) {
        const std::uint8_t* p = img.pixel(x, y);
        if (p[3] == 255) values.push_back(p[0] + p[1] + p[2]);
      }
    std::sort(values.begin(), values.end());
    return values.empty() ? 0 : values[values.size() * 98 / 100];
  };
  EXPECT_GT(highlight(b), highlight(a) + 10);
  EXPECT_GT(highlight(c), highlight(a) + 10);
}

TEST(RenderTears, ChangePixelsBelowTheEyes) {
  const FaceMesh& mesh = test_face();
  const FaceFrame& f = test_renderer().face_frame(mesh);
  FaceInstance inst;
  const Image before = render(frame_for(mesh, CameraPreset::front, &inst));
  // Crying: a brimming tear film and wet tracks down from the lower lids, with beads on them.
  const float eye_to_mouth = f.left_eye.y - f.mouth.y;
  std::vector<float> wet(mesh.rest_positions.size(), 0.0f);
  for (const glm::vec3& eye : {f.left_eye, f.right_eye}) {
    const glm::vec3 track = eye + glm::vec3(0.0f, -0.5f * eye_to_mouth, 0.0f);
    const std::vector<float> w = weights_in_box(mesh, track, glm::vec3(0.006f, 0.45f * eye_to_mouth, 0.05f));
    for (std::size_t v = 0; v < wet.size(); ++v) wet[v] = std::max(wet[v], w[v]);
  }
  inst.wetness = wet;
  inst.tear_film = 1.0f;
  FrameDesc frame = frame_for(mesh, CameraPreset::front, &inst);
  frame.droplets.push_back({f.left_cheek + glm::vec3(0.0f, 0.0f, 0.0015f), 0.0018f});
  const Image after = render(frame);
  dump(after, "tears_front");
  dump(render([&] {
         FrameDesc e = frame;
         e.camera = preset_camera(CameraPreset::eye_cheek, f, static_cast<float>(test_width) / test_height);
         return e;
       }()),
       "tears_eye_cheek");
  // Below the eyes: from the lower lid to the mouth corners, the eye's own width either side.
  const float hw = 0.5f * (f.left_eye.x - f.right_eye.x) + 0.02f;
  const PixelBox below =
      project_box(frame.camera, glm::vec3(f.centre.x - hw, f.mouth.y, f.left_eye.z - 0.05f),
                  glm::vec3(f.centre.x + hw, f.left_eye.y + 0.012f, f.left_eye.z + 0.03f), test_width, test_height);
  const ChangeStats s = changes(before, after, below);
  dump_changes(before, after, below, "tears_changes");
  EXPECT_GT(s.changed_inside, 50u);
  EXPECT_EQ(s.changed_outside, 0u);
}

TEST(RenderInput, MismatchedSpansAreAClearError) {
  const FaceMesh& mesh = test_face();
  FaceInstance inst;
  const std::vector<glm::vec3> few(3, glm::vec3(0.0f));
  inst.positions = few;
  try {
    test_renderer().render(frame_for(mesh, CameraPreset::front, &inst));
    FAIL() << "expected RenderError";
  } catch (const RenderError& e) {
    EXPECT_EQ(e.code(), "bad_face");
    EXPECT_NE(std::string(e.what()).find("positions"), std::string::npos);
  }
  // Non-finite droplets and sweat parameters are ignored, never drawn as garbage.
  FrameDesc frame = frame_for(mesh, CameraPreset::front);
  const Image clean = render(frame);
  frame.droplets.push_back({glm::vec3(std::nanf("")), 0.002f});
  frame.droplets.push_back({glm::vec3(0.0f), -1.0f});
  frame.faces[0].texture_sweat.intensity = std::nanf("");
  frame.faces[0].texture_sweat.time_s = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(render(frame).rgba == clean.rgba);
}

TEST(RenderResize, FramesFollowTheNewSize) {
  Renderer& r = test_renderer();
  r.resize(160, 120);
  r.render(frame_for(test_face(), CameraPreset::front));
  const Image small = r.read_pixels();
  r.resize(test_width, test_height);
  EXPECT_EQ(small.width, 160);
  EXPECT_EQ(small.height, 120);
  EXPECT_GT(coverage(small), 0.2);
  EXPECT_THROW(r.resize(0, 10), RenderError);
}

// Run in a child process with DISPLAY removed (see below); disabled in normal runs.
TEST(NoDisplayChild, DISABLED_ThrowsClearError) {
  ASSERT_EQ(std::getenv("DISPLAY"), nullptr);
  try {
    GlContext context;
    FAIL() << "a context was created without a display";
  } catch (const RenderError& e) {
    EXPECT_EQ(e.code(), "no_display");
    EXPECT_NE(std::string(e.what()).find("xvfb-run"), std::string::npos) << e.what();
  }
}

TEST(NoDisplay, FailsWithAClearMessageNotACrash) {
  char self[4096] = {};
  const ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
  ASSERT_GT(n, 0);
  const std::string cmd = "env -u DISPLAY '" + std::string(self) +
                          "' --gtest_also_run_disabled_tests --gtest_filter=NoDisplayChild.* > /dev/null 2>&1";
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status)) << "child died by a signal";
  EXPECT_EQ(WEXITSTATUS(status), 0)
      << "the child test failed: creating a context without a display did not give the no_display error";
}

}  // namespace
}  // namespace xf::render::testing
