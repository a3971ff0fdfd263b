#include <gtest/gtest.h>

#include <filesystem>

#include <xf/render/camera.hpp>
#include <xf/render/error.hpp>
#include <xf/render/image.hpp>

namespace xf::render {
namespace {

Image gradient(int w, int h) {
  Image img(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      std::uint8_t* p = img.pixel(x, y);
      p[0] = static_cast<std::uint8_t>(x * 255 / std::max(w - 1, 1));
      p[1] = static_cast<std::uint8_t>(y * 255 / std::max(h - 1, 1));
      p[2] = 77;
      p[3] = 255;
    }
  return img;
}

TEST(Image, PngRoundTripKeepsPixels) {
  const Image img = gradient(37, 21);
  const auto path = std::filesystem::temp_directory_path() / "xf_render_roundtrip.png";
  write_png(path, img);
  const Image back = read_png(path);
  ASSERT_EQ(back.width, 37);
  ASSERT_EQ(back.height, 21);
  EXPECT_TRUE(back.rgba == img.rgba);
  std::filesystem::remove(path);
}

TEST(Image, WriteAndReadErrorsAreRenderErrors) {
  EXPECT_THROW(write_png("/nonexistent-dir/x.png", gradient(4, 4)), RenderError);
  EXPECT_THROW(write_png("/tmp/x.png", Image{}), RenderError);
  EXPECT_THROW((void)read_png("/nonexistent-dir/x.png"), RenderError);
}

TEST(Image, DownscaleAveragesBoxes) {
  Image img(4, 2);
  for (int x = 0; x < 4; ++x)
    for (int y = 0; y < 2; ++y)
      img.pixel(x, y)[0] = static_cast<std::uint8_t>(x < 2 ? 0 : 200), img.pixel(x, y)[3] = 255;
  const Image half = downscale(img, 2);
  ASSERT_EQ(half.width, 2);
  ASSERT_EQ(half.height, 1);
  EXPECT_EQ(half.pixel(0, 0)[0], 0);
  EXPECT_EQ(half.pixel(1, 0)[0], 200);
}

TEST(Image, ContactSheetTilesFramesInAGrid) {
  std::vector<Image> frames(5, gradient(64, 48));
  frames[4].pixel(0, 0)[0] = 250;
  const Image sheet = contact_sheet(frames, 0, 32);
  // 5 frames → 3 columns × 2 rows of 32×24 tiles with 2-pixel gutters.
  EXPECT_EQ(sheet.width, 3 * 32 + 4 * 2);
  EXPECT_EQ(sheet.height, 2 * 24 + 3 * 2);
  EXPECT_EQ(sheet.pixel(0, 0)[0], 16);  // gutter
  EXPECT_NE(sheet.pixel(2 + 31, 2 + 23)[0], 16);
  std::vector<Image> mixed{gradient(4, 4), gradient(5, 4)};
  EXPECT_THROW((void)contact_sheet(mixed), RenderError);
  EXPECT_THROW((void)contact_sheet(std::span<const Image>{}), RenderError);
}

TEST(Image, CompareCountsDifferences) {
  const Image a = gradient(10, 10);
  Image b = a;
  b.pixel(3, 3)[1] = static_cast<std::uint8_t>(b.pixel(3, 3)[1] + 40);
  const ImageDiff d = compare_images(a, b, 8);
  EXPECT_EQ(d.max_channel_difference, 40);
  EXPECT_DOUBLE_EQ(d.fraction_over_threshold, 0.01);
  EXPECT_THROW((void)compare_images(a, gradient(9, 10)), RenderError);
}

TEST(Camera, PresetNamesParse) {
  for (CameraPreset p : all_camera_presets) EXPECT_EQ(parse_camera_preset(camera_preset_name(p)), p);
  EXPECT_EQ(parse_camera_preset("three-quarter"), CameraPreset::three_quarter);
  EXPECT_EQ(parse_camera_preset("eye-cheek"), CameraPreset::eye_cheek);
  EXPECT_FALSE(parse_camera_preset("top").has_value());
}

TEST(Camera, ThreeQuarterLooksFromTheCharactersLeft) {
  FaceFrame f;
  f.centre = {0.0f, 0.0f, 0.05f};
  const Camera front = preset_camera(CameraPreset::front, f, 4.0f / 3.0f);
  const Camera tq = preset_camera(CameraPreset::three_quarter, f, 4.0f / 3.0f);
  EXPECT_NEAR(front.eye.x, 0.0f, 1e-5f);
  EXPECT_GT(front.eye.z, f.centre.z);
  EXPECT_GT(tq.eye.x, 0.0f);  // character's left is +X
  // Close-ups stand nearer than the full-face views.
  const Camera fh = preset_camera(CameraPreset::forehead, f, 4.0f / 3.0f);
  EXPECT_LT(glm::length(fh.eye - fh.target), glm::length(front.eye - front.target));
}

}  // namespace
}  // namespace xf::render
