#include "xf/render/sweat_texture.hpp"

#include <algorithm>
#include <cmath>

#include <xf/math/rng.hpp>

namespace xf::render {
namespace {

// Stateless per-drop random numbers: a PCG32 seeded by (seed, drop index), so drop k's draw does
// not depend on how many drops were looked at before it.
Pcg32 drop_rng(std::uint32_t seed, std::uint64_t k) { return Pcg32::seeded(seed, k * 2654435761ull + 1ull); }

}  // namespace

SweatNormalMap make_sweat_normal_map(int size, std::uint32_t seed, int beads) {
  SweatNormalMap map;
  size = std::clamp(size, 16, 2048);
  map.size = size;
  const auto n = static_cast<std::size_t>(size);
  std::vector<float> height(n * n, 0.0f);
  Pcg32 rng = Pcg32::seeded(seed);
  for (int b = 0; b < beads; ++b) {
    // Bead radius in texels: sweat beads at pores are 0.2–1 mm; the tile spans ~30 mm.
    const float r = rng.uniform(1.5f, 6.0f) * static_cast<float>(size) / 256.0f;
    const float cx = rng.uniform01() * static_cast<float>(size);
    const float cy = rng.uniform01() * static_cast<float>(size);
    // Beads sag: slightly longer downwards (texture v runs up the face, so +y is up).
    const float stretch = rng.uniform(1.0f, 1.35f);
    const int reach = static_cast<int>(std::ceil(r * stretch)) + 1;
    for (int dy = -reach; dy <= reach; ++dy) {
      for (int dx = -reach; dx <= reach; ++dx) {
        const float px = static_cast<float>(dx) + 0.5f - (cx - std::floor(cx));
        const float py = static_cast<float>(dy) + 0.5f - (cy - std::floor(cy));
        const float qy = py < 0.0f ? py / stretch : py;
        const float d2 = (px * px + qy * qy) / (r * r);
        if (d2 >= 1.0f) continue;
        // Spherical cap profile, height in texels.
        const float h = r * 0.6f * std::sqrt(1.0f - d2);
        const auto x = static_cast<std::size_t>((static_cast<int>(cx) + dx + size) % size);
        const auto y = static_cast<std::size_t>((static_cast<int>(cy) + dy + size) % size);
        height[y * n + x] = std::max(height[y * n + x], h);
      }
    }
  }
  map.rgba.resize(n * n * 4);
  for (std::size_t y = 0; y < n; ++y) {
    for (std::size_t x = 0; x < n; ++x) {
      // Central differences on the wrapped height field → tangent-space normal.
      const float hl = height[y * n + (x + n - 1) % n], hr = height[y * n + (x + 1) % n];
      const float hd = height[((y + n - 1) % n) * n + x], hu = height[((y + 1) % n) * n + x];
      const glm::vec3 normal = glm::normalize(glm::vec3(-(hr - hl) * 0.5f, -(hu - hd) * 0.5f, 1.0f));
      const float coverage = std::clamp(height[y * n + x] * 2.0f, 0.0f, 1.0f);
      std::uint8_t* p = &map.rgba[(y * n + x) * 4];
      p[0] = static_cast<std::uint8_t>(std::lround((normal.x * 0.5f + 0.5f) * 255.0f));
      p[1] = static_cast<std::uint8_t>(std::lround((normal.y * 0.5f + 0.5f) * 255.0f));
      p[2] = static_cast<std::uint8_t>(std::lround((normal.z * 0.5f + 0.5f) * 255.0f));
      p[3] = static_cast<std::uint8_t>(std::lround(coverage * 255.0f));
    }
  }
  return map;
}

std::vector<SweatDecal> sweat_decals(const TextureSweat& sweat, const FaceFrame& frame) {
  std::vector<SweatDecal> out;
  if (!(sweat.drops_per_second > 0.0f) || !(sweat.time_s > 0.0) || !std::isfinite(sweat.time_s)) return out;
  const double rate = std::min(static_cast<double>(sweat.drops_per_second), 50.0);
  const float top = frame.hairline_y - 0.008f;
  const float bottom = frame.brow_y + 0.004f;
  const float span = std::max(top - bottom, 0.005f);
  const float middle = sweat_pattern_middle_weight(sweat.pattern);
  // The slowest drop (3 mm/s) crossing the zone bounds how far back spawned drops can still show.
  const double max_life = static_cast<double>(span) / 0.003 + 1.0;
  const auto newest = static_cast<std::int64_t>(std::floor(sweat.time_s * rate));
  const auto oldest =
      std::max<std::int64_t>(0, static_cast<std::int64_t>(std::floor((sweat.time_s - max_life) * rate)));
  for (std::int64_t k = newest; k >= oldest && static_cast<int>(out.size()) < max_sweat_decals; --k) {
    const double birth = static_cast<double>(k) / rate;
    const double age = sweat.time_s - birth;
    if (age < 0.0) continue;
    Pcg32 rng = drop_rng(sweat.seed, static_cast<std::uint64_t>(k));
    // x across the zone: the side patterns put drops at |x| > 0.35 of the half width, the middle
    // only with probability `middle`.
    float u = rng.uniform(-1.0f, 1.0f);
    if (std::abs(u) < 0.35f && rng.uniform01() >= middle) u = u < 0.0f ? u - 0.35f : u + 0.35f;
    u = std::clamp(u, -0.98f, 0.98f);
    const float speed = rng.uniform(0.003f, 0.009f);  // m/s
    const float start = top - rng.uniform(0.0f, 0.35f) * span;
    const float radius = rng.uniform(0.0012f, 0.0022f);
    // Stick-slip: drops pause on dry skin and then run; a smooth periodic modulation of speed.
    const float phase = rng.uniform(0.0f, 6.2831853f);
    const auto a = static_cast<float>(age);
    const float travelled = speed * (a + 0.35f * (std::sin(2.1f * a + phase) - std::sin(phase)) / 2.1f);
    const float y = start - travelled;
    if (y < bottom - 0.002f) continue;
    SweatDecal d;
    d.head = {frame.centre.x + u * frame.forehead_half_width, y};
    d.tail = {d.head.x, std::min(start, y + 0.012f + 0.25f * travelled)};
    d.radius = radius * std::min(1.0f, 0.4f + a * 1.5f);  // grows as it gathers sweat
    d.fade = std::clamp((y - bottom) / 0.006f, 0.0f, 1.0f);
    out.push_back(d);
  }
  std::reverse(out.begin(), out.end());  // oldest first: stable order for the shader
  return out;
}

}  // namespace xf::render
