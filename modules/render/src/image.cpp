// PNG I/O through stb. Both implementations are compiled here as *static* functions so they never
// collide with the non-static copy xf::assets compiles for tinygltf.
#define STB_IMAGE_WRITE_STATIC
#define STB_IMAGE_WRITE_IMPLEMENTATION
#define STB_IMAGE_STATIC
#define STB_IMAGE_IMPLEMENTATION
#define STBI_ONLY_PNG
#if defined(__GNUC__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wconversion"
#pragma GCC diagnostic ignored "-Wsign-conversion"
#pragma GCC diagnostic ignored "-Wshadow"
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#pragma GCC diagnostic ignored "-Wdouble-promotion"
#pragma GCC diagnostic ignored "-Wimplicit-fallthrough"
#endif
#include <stb_image.h>
#include <stb_image_write.h>
#if defined(__GNUC__)
#pragma GCC diagnostic pop
#endif

#include "xf/render/image.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string>

#include "xf/render/error.hpp"

namespace xf::render {

Image::Image(int w, int h)
    : width(w),
      height(h),
      rgba(static_cast<std::size_t>(std::max(w, 0)) * static_cast<std::size_t>(std::max(h, 0)) * 4u, 0) {}

void write_png(const std::filesystem::path& path, const Image& image, bool keep_alpha) {
  if (image.empty() ||
      image.rgba.size() != static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height) * 4u)
    throw RenderError("png_write", "cannot write an empty or malformed image to " + path.string());
  int ok = 0;
  if (keep_alpha) {
    ok = stbi_write_png(path.c_str(), image.width, image.height, 4, image.rgba.data(), image.width * 4);
  } else {
    std::vector<std::uint8_t> rgb(static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height) * 3u);
    for (std::size_t i = 0, n = rgb.size() / 3u; i < n; ++i) {
      rgb[i * 3 + 0] = image.rgba[i * 4 + 0];
      rgb[i * 3 + 1] = image.rgba[i * 4 + 1];
      rgb[i * 3 + 2] = image.rgba[i * 4 + 2];
    }
    ok = stbi_write_png(path.c_str(), image.width, image.height, 3, rgb.data(), image.width * 3);
  }
  if (ok == 0)
    throw RenderError("png_write",
                      "cannot write PNG " + path.string() + " (does the folder exist and is it writable?)");
}

Image read_png(const std::filesystem::path& path) {
  int w = 0, h = 0, channels = 0;
  stbi_uc* data = stbi_load(path.c_str(), &w, &h, &channels, 4);
  if (data == nullptr) {
    const char* why = stbi_failure_reason();
    throw RenderError("png_read", "cannot read PNG " + path.string() + ": " + (why ? why : "unknown error"));
  }
  Image image(w, h);
  std::copy(data, data + image.rgba.size(), image.rgba.begin());
  stbi_image_free(data);
  return image;
}

Image downscale(const Image& image, int factor) {
  if (factor <= 1) return image;
  const int w = std::max(1, image.width / factor);
  const int h = std::max(1, image.height / factor);
  Image out(w, h);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      unsigned sum[4] = {0, 0, 0, 0};
      unsigned count = 0;
      for (int dy = 0; dy < factor; ++dy) {
        const int sy = y * factor + dy;
        if (sy >= image.height) break;
        for (int dx = 0; dx < factor; ++dx) {
          const int sx = x * factor + dx;
          if (sx >= image.width) break;
          const std::uint8_t* p = image.pixel(sx, sy);
          for (int c = 0; c < 4; ++c) sum[c] += p[c];
          ++count;
        }
      }
      std::uint8_t* o = out.pixel(x, y);
      for (int c = 0; c < 4; ++c) o[c] = static_cast<std::uint8_t>((sum[c] + count / 2u) / count);
    }
  }
  return out;
}

Image contact_sheet(std::span<const Image> frames, int columns, int max_tile_width) {
  if (frames.empty()) throw RenderError("contact_sheet", "a contact sheet needs at least one frame");
  const int fw = frames.front().width, fh = frames.front().height;
  for (const Image& f : frames)
    if (f.width != fw || f.height != fh)
      throw RenderError("contact_sheet", "contact sheet frames must all have the same size");
  const int n = static_cast<int>(frames.size());
  if (columns <= 0) columns = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(n))));
  columns = std::min(columns, n);
  const int rows = (n + columns - 1) / columns;
  int factor = 1;
  while (max_tile_width > 0 && fw / factor > max_tile_width) ++factor;
  const int tw = std::max(1, fw / factor), th = std::max(1, fh / factor);
  constexpr int gutter = 2;
  Image sheet(columns * tw + (columns + 1) * gutter, rows * th + (rows + 1) * gutter);
  for (std::size_t i = 0; i < sheet.rgba.size(); i += 4) {
    sheet.rgba[i + 0] = sheet.rgba[i + 1] = sheet.rgba[i + 2] = 16;
    sheet.rgba[i + 3] = 255;
  }
  for (int i = 0; i < n; ++i) {
    const Image tile = downscale(frames[static_cast<std::size_t>(i)], factor);
    const int ox = gutter + (i % columns) * (tw + gutter);
    const int oy = gutter + (i / columns) * (th + gutter);
    for (int y = 0; y < std::min(th, tile.height); ++y)
      for (int x = 0; x < std::min(tw, tile.width); ++x) {
        const std::uint8_t* s = tile.pixel(x, y);
        std::uint8_t* d = sheet.pixel(ox + x, oy + y);
        d[0] = s[0];
        d[1] = s[1];
        d[2] = s[2];
        d[3] = 255;
      }
  }
  return sheet;
}

ImageDiff compare_images(const Image& a, const Image& b, int threshold) {
  if (a.width != b.width || a.height != b.height)
    throw RenderError("image_size", "images differ in size: " + std::to_string(a.width) + "x" +
                                        std::to_string(a.height) + " vs " + std::to_string(b.width) + "x" +
                                        std::to_string(b.height));
  ImageDiff diff;
  std::size_t over = 0;
  double total = 0.0;
  const std::size_t pixels = static_cast<std::size_t>(a.width) * static_cast<std::size_t>(a.height);
  for (std::size_t i = 0; i < pixels; ++i) {
    int worst = 0;
    for (std::size_t c = 0; c < 3; ++c) {
      const int d = std::abs(int{a.rgba[i * 4 + c]} - int{b.rgba[i * 4 + c]});
      worst = std::max(worst, d);
      total += d;
    }
    diff.max_channel_difference = std::max(diff.max_channel_difference, worst);
    if (worst > threshold) ++over;
  }
  if (pixels > 0) {
    diff.fraction_over_threshold = static_cast<double>(over) / static_cast<double>(pixels);
    diff.mean_absolute_difference = total / static_cast<double>(pixels * 3u);
  }
  return diff;
}

}  // namespace xf::render
