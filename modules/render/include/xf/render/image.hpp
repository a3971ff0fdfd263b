#pragma once
// Image: 8-bit RGBA pixels, rows top to bottom. The renderer's readback, PNG files and contact
// sheets all use it. The alpha channel of a rendered frame is coverage (1 where the face, its eyes
// or a droplet is, 0 on the background) so tests can measure what part of the frame the face
// covers; PNG files carry RGB only (the background is drawn opaque).
#include <cstdint>
#include <filesystem>
#include <span>
#include <vector>

namespace xf::render {

struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgba;  // width * height * 4

  Image() = default;
  Image(int w, int h);
  [[nodiscard]] bool empty() const { return width <= 0 || height <= 0; }
  [[nodiscard]] std::uint8_t* pixel(int x, int y) {
    return rgba.data() +
           (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)) * 4u;
  }
  [[nodiscard]] const std::uint8_t* pixel(int x, int y) const {
    return rgba.data() +
           (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)) * 4u;
  }
};

// Writes RGB (alpha dropped) PNG; throws RenderError{"png_write", ...} on failure.
void write_png(const std::filesystem::path& path, const Image& image, bool keep_alpha = false);
// Reads a PNG into RGBA; throws RenderError{"png_read", ...} on failure.
Image read_png(const std::filesystem::path& path);

// Box-filtered downscale by an integer factor (each output pixel is the mean of factor² inputs).
Image downscale(const Image& image, int factor);

// Tiles `frames` (all the same size) into a grid `columns` wide, each reduced so a tile is at most
// `max_tile_width` pixels wide, separated by a 2-pixel dark gutter.
Image contact_sheet(std::span<const Image> frames, int columns = 0, int max_tile_width = 320);

// Per-pixel comparison: the largest absolute channel difference (RGB) and the fraction of pixels
// whose RGB differs by more than `threshold` in any channel.
struct ImageDiff {
  int max_channel_difference = 0;
  double fraction_over_threshold = 0.0;
  double mean_absolute_difference = 0.0;
};
ImageDiff compare_images(const Image& a, const Image& b, int threshold = 8);

}  // namespace xf::render
