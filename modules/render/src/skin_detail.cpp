#include "skin_detail.hpp"

#include <algorithm>
#include <cmath>
#include <string_view>

#include <xf/math/smoothstep.hpp>

namespace xf::render {
namespace {

constexpr int fold_smoothing_passes = 8;  // ~a centimetre of neighbourhood on a face's ~2 mm edges
constexpr float fold_depth_m = 0.003f;    // a concavity this deep is fully occluded
// How deep a region's expression lines go, as a fraction of a frown's. The lines are deepest where
// muscles fold the skin across them every day (the glabella, the forehead, the nose's bridge); the
// lids' thin skin crinkles finely (lid tightening would otherwise streak the lower lid like a
// frown); round the mouth, on the cheeks and down the neck the skin is thicker and more mobile and
// a squeeze shows as shallow lines, not furrows.
float wrinkle_depth(std::string_view region) {
  const auto has = [&](std::string_view part) { return region.find(part) != std::string_view::npos; };
  if (has("brow") || has("nose")) return 1.0f;
  if (has("forehead")) return 0.8f;
  if (has("cheek")) return 0.6f;
  if (has("lid") || has("eye_corner")) return 0.3f;
  if (has("lip") || has("chin") || has("jaw")) return 0.45f;
  return 0.4f;  // the surround: scalp, ears, neck
}
// How much of a region's lines are the wide set (the shader's WRINKLE_SPACING_WIDE) rather than the fine one:
// the forehead's few long lines lie about a centimetre apart (3–5 over its height in surprise), the
// frown's, the nose's and the crow's feet closer. A weight, not a spacing, so that where regions meet
// the two sets cross-fade instead of the lines bunching up.
float wrinkle_wide(std::string_view region) { return region.find("forehead") != std::string_view::npos ? 1.0f : 0.0f; }
// The squeeze (tensor strength, see update) over which a line goes from nothing to its full depth.
constexpr float squeeze_onset = 0.05f, squeeze_full = 0.25f;

}  // namespace

SkinDetail::SkinDetail(const FaceMesh& mesh, const FacePaint& paint) {
  const std::size_t nv = mesh.rest_positions.size();
  weld_.resize(nv);
  for (std::size_t v = 0; v < nv; ++v)
    weld_[v] = mesh.topology.weld.size() == nv && mesh.topology.weld[v] < nv ? mesh.topology.weld[v]
                                                                             : static_cast<std::uint32_t>(v);
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& tri = mesh.triangles[t];
    if (tri[0] >= nv || tri[1] >= nv || tri[2] >= nv) continue;
    for (int e = 0; e < 3; ++e) {
      std::uint32_t a = weld_[tri[static_cast<std::size_t>(e)]], b = weld_[tri[static_cast<std::size_t>((e + 1) % 3)]];
      if (a == b) continue;
      if (a > b) std::swap(a, b);
      edges_.push_back({a, b});
    }
    if (t >= paint.triangle_kinds.size() || paint.triangle_kinds[t] != SurfaceKind::skin) continue;
    const glm::vec3 p0 = mesh.rest_positions[tri[0]], e1 = mesh.rest_positions[tri[1]] - p0,
                    e2 = mesh.rest_positions[tri[2]] - p0;
    const glm::vec3 n = glm::cross(e1, e2);
    const float area = 0.5f * glm::length(n), len1 = glm::length(e1);
    if (!(area > 1e-12f) || !(len1 > 0.0f)) continue;
    RestTriangle rt;
    rt.v = tri;
    rt.u = e1 / len1;
    rt.w = glm::normalize(glm::cross(n, rt.u));
    const glm::mat2 rest(glm::vec2(len1, 0.0f), glm::vec2(glm::dot(e2, rt.u), glm::dot(e2, rt.w)));
    rt.inverse_rest = glm::inverse(rest);
    rt.area = area;
    triangles_.push_back(rt);
  }
  std::sort(edges_.begin(), edges_.end());
  edges_.erase(std::unique(edges_.begin(), edges_.end()), edges_.end());
  edge_count_.assign(nv, 0.0f);
  for (const auto& e : edges_) edge_count_[e[0]] += 1.0f, edge_count_[e[1]] += 1.0f;
  wrinkles_.assign(nv, glm::vec4(0.0f, 1.0f, 0.0f, 0.0f));
  depth_.assign(nv, wrinkle_depth(""));
  wide_.assign(nv, wrinkle_wide(""));
  for (std::size_t v = 0; v < nv && v < paint.region.size(); ++v)
    if (const auto r = static_cast<std::size_t>(paint.region[v]); r >= 1 && r <= mesh.regions.size()) {
      depth_[v] = wrinkle_depth(mesh.regions[r - 1].name);
      wide_[v] = wrinkle_wide(mesh.regions[r - 1].name);
    }
  folds_.assign(nv, 1.0f);
  tensors_.assign(nv, {});
  smooth_a_.resize(nv);
  smooth_b_.resize(nv);
}

void SkinDetail::update(std::span<const glm::vec3> positions, std::span<const glm::vec3> normals) {
  const std::size_t nv = weld_.size();
  if (positions.size() != nv || normals.size() != nv) return;
  // Strain: F maps the rest triangle's plane onto the current triangle; the smaller eigenvalue of
  // FᵀF is the squared stretch along the most squeezed direction, its eigenvector that direction.
  std::fill(tensors_.begin(), tensors_.end(), std::array<float, 7>{});
  for (const RestTriangle& t : triangles_) {
    const glm::vec3 x0 = positions[t.v[0]], f1 = positions[t.v[1]] - x0, f2 = positions[t.v[2]] - x0;
    const glm::vec3 fu = f1 * t.inverse_rest[0][0] + f2 * t.inverse_rest[0][1];
    const glm::vec3 fw = f1 * t.inverse_rest[1][0] + f2 * t.inverse_rest[1][1];
    const float c11 = glm::dot(fu, fu), c12 = glm::dot(fu, fw), c22 = glm::dot(fw, fw);
    if (!std::isfinite(c11 + c12 + c22)) continue;
    const float mean = 0.5f * (c11 + c22), spread = std::sqrt(0.25f * (c11 - c22) * (c11 - c22) + c12 * c12);
    const float s_min = std::sqrt(std::max(mean - spread, 0.0f)), s_max = std::sqrt(mean + spread);
    // Only an anisotropic squeeze buckles the skin into lines; a uniform one just thickens it.
    const float drive = std::max(0.0f, 1.0f - s_min) * smoothstep(0.0f, 0.06f, s_max - s_min);
    if (!(drive > 0.0f)) continue;
    glm::vec2 e =
        std::abs(c12) > 1e-12f ? glm::vec2(mean - spread - c22, c12) : (c11 < c22 ? glm::vec2(1, 0) : glm::vec2(0, 1));
    e = glm::normalize(e);
    const glm::vec3 d = e.x * t.u + e.y * t.w;
    const float k = t.area * drive;
    for (std::uint32_t corner : t.v) {
      std::array<float, 7>& m = tensors_[weld_[corner]];
      m[0] += k * d.x * d.x, m[1] += k * d.x * d.y, m[2] += k * d.x * d.z;
      m[3] += k * d.y * d.y, m[4] += k * d.y * d.z, m[5] += k * d.z * d.z;
      m[6] += t.area;
    }
  }
  // Per vertex the dominant squeeze direction of its triangles (sign-free: the structure tensor's
  // principal eigenvector, by power iteration) and its strength.
  for (std::size_t v = 0; v < nv; ++v) {
    if (weld_[v] != v) continue;
    const std::array<float, 7>& m = tensors_[v];
    if (!(m[6] > 0.0f) || !(m[0] + m[3] + m[5] > 0.0f)) {
      wrinkles_[v] = glm::vec4(0.0f, 1.0f, 0.0f, 0.0f);
      continue;
    }
    const glm::mat3 tensor(m[0], m[1], m[2], m[1], m[3], m[4], m[2], m[4], m[5]);
    glm::vec3 x = glm::normalize(glm::vec3(m[0], m[1] + m[3], m[2]) + glm::vec3(0.0f, 1e-6f, 0.0f));
    float mu = 0.0f;
    for (int i = 0; i < 6; ++i) {
      const glm::vec3 y = tensor * x;
      mu = glm::length(y);
      if (!(mu > 0.0f)) break;
      x = y / mu;
    }
    wrinkles_[v] = glm::vec4(x, depth_[v] * smoothstep(squeeze_onset, squeeze_full, mu / m[6]));
  }
  // Folds: the vertex's offset from its smoothed neighbourhood along the normal; positive where
  // the neighbourhood bulges in front of it.
  for (std::size_t v = 0; v < nv; ++v) smooth_a_[v] = positions[weld_[v]];
  for (int pass = 0; pass < fold_smoothing_passes; ++pass) {
    std::fill(smooth_b_.begin(), smooth_b_.end(), glm::vec3(0.0f));
    for (const auto& e : edges_) smooth_b_[e[0]] += smooth_a_[e[1]], smooth_b_[e[1]] += smooth_a_[e[0]];
    for (std::size_t v = 0; v < nv; ++v)
      smooth_a_[v] = edge_count_[v] > 0.0f ? smooth_b_[v] / edge_count_[v] : smooth_a_[v];
  }
  for (std::size_t v = 0; v < nv; ++v) {
    const std::uint32_t r = weld_[v];
    wrinkles_[v] = wrinkles_[r];
    const float depth = glm::dot(smooth_a_[r] - positions[r], normals[v]);
    folds_[v] = std::isfinite(depth) ? 1.0f - smoothstep(0.0f, fold_depth_m, depth) : 1.0f;
  }
}

const std::vector<glm::vec3>& SkinDetail::film_slope(std::span<const float> wetness) {
  const std::size_t nv = weld_.size();
  film_slope_.assign(nv, glm::vec3(0.0f));
  if (wetness.size() != nv) return film_slope_;
  // The wetness is linear over each rest triangle: its gradient there, from the corners' values
  // through the rest edge matrix; then per vertex the area-weighted mean of its triangles'.
  std::vector<float>& area = film_area_;
  area.assign(nv, 0.0f);
  for (const RestTriangle& t : triangles_) {
    const float w0 = wetness[t.v[0]], d1 = wetness[t.v[1]] - w0, d2 = wetness[t.v[2]] - w0;
    if (w0 == 0.0f && d1 == 0.0f && d2 == 0.0f) continue;  // dry
    const float du = d1 * t.inverse_rest[0][0] + d2 * t.inverse_rest[0][1];
    const float dw = d1 * t.inverse_rest[1][0] + d2 * t.inverse_rest[1][1];
    const glm::vec3 g = (du * t.u + dw * t.w) * t.area;
    if (!std::isfinite(g.x + g.y + g.z)) continue;
    for (std::uint32_t corner : t.v) film_slope_[weld_[corner]] += g, area[weld_[corner]] += t.area;
  }
  for (std::size_t v = 0; v < nv; ++v) {
    const std::uint32_t r = weld_[v];
    if (r == v && area[v] > 0.0f) film_slope_[v] /= area[v];
  }
  for (std::size_t v = 0; v < nv; ++v) film_slope_[v] = film_slope_[weld_[v]];
  return film_slope_;
}

std::vector<float> preintegrated_skin_table(int size) {
  // d'Eon & Luebke 2007 (GPU Gems 3, ch. 14): skin's diffusion profile as six Gaussians, variances
  // in mm², with RGB weights.
  struct Gaussian {
    float variance;
    glm::vec3 weight;
  };
  constexpr std::array<Gaussian, 6> profile{{{0.0064f, {0.233f, 0.455f, 0.649f}},
                                             {0.0484f, {0.100f, 0.336f, 0.344f}},
                                             {0.187f, {0.118f, 0.198f, 0.0f}},
                                             {0.567f, {0.113f, 0.007f, 0.007f}},
                                             {1.99f, {0.358f, 0.004f, 0.0f}},
                                             {7.41f, {0.078f, 0.0f, 0.0f}}}};
  const auto diffusion = [&](float r_mm) {
    glm::vec3 sum(0.0f);
    for (const Gaussian& g : profile)
      sum += g.weight * std::exp(-r_mm * r_mm / (2.0f * g.variance)) / (2.0f * 3.14159265f * g.variance);
    return sum;
  };
  std::vector<float> table(static_cast<std::size_t>(size) * static_cast<std::size_t>(size) * 3u);
  constexpr int samples = 384;
  for (int j = 0; j < size; ++j) {
    // Penner's integral around a ring of radius r: light falling at angle θ + x scatters to the
    // point at arc angle x, weighted by the profile at the chord 2r sin(x/2).
    const float curvature =
        (static_cast<float>(j) + 0.5f) / static_cast<float>(size) * preintegrated_max_curvature_per_m;
    const float r_mm = 1000.0f / curvature;
    const float arc_mm = std::min(3.14159265f * r_mm, 9.0f);
    for (int i = 0; i < size; ++i) {
      const float cos_theta = (static_cast<float>(i) + 0.5f) / static_cast<float>(size) * 2.0f - 1.0f;
      const float theta = std::acos(cos_theta);
      glm::vec3 num(0.0f), den(0.0f);
      for (int s = 0; s < samples; ++s) {
        const float arc = (static_cast<float>(s) + 0.5f) / static_cast<float>(samples) * 2.0f * arc_mm - arc_mm;
        const float x = arc / r_mm;
        const glm::vec3 w = diffusion(2.0f * r_mm * std::sin(std::abs(x) * 0.5f));
        num += w * std::max(0.0f, std::cos(theta + x));
        den += w;
      }
      const glm::vec3 d = num / glm::max(den, glm::vec3(1e-20f));
      float* texel =
          &table[(static_cast<std::size_t>(j) * static_cast<std::size_t>(size) + static_cast<std::size_t>(i)) * 3u];
      texel[0] = d.r, texel[1] = d.g, texel[2] = d.b;
    }
  }
  return table;
}

std::vector<std::uint8_t> noise_texture() {
  constexpr int size = noise_texture_size, cells = noise_texture_cells, per_cell = size / cells;
  const auto lattice = [](int i, int j) {
    std::uint32_t x = static_cast<std::uint32_t>(i & (cells - 1)) * 73856093u ^
                      static_cast<std::uint32_t>(j & (cells - 1)) * 19349663u;
    x ^= x >> 16;
    x *= 0x7feb352du;
    x ^= x >> 15;
    x *= 0x846ca68bu;
    x ^= x >> 16;
    return static_cast<float>(x >> 8) / 16777216.0f;
  };
  std::vector<std::uint8_t> rgba(static_cast<std::size_t>(size) * size * 4u);
  const auto to_byte = [](float v) {
    return static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f));
  };
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      const float fx = (static_cast<float>(x) + 0.5f) / per_cell, fy = (static_cast<float>(y) + 0.5f) / per_cell;
      const int i = static_cast<int>(std::floor(fx)), j = static_cast<int>(std::floor(fy));
      const float tx = fx - static_cast<float>(i), ty = fy - static_cast<float>(j);
      const float sx = tx * tx * (3.0f - 2.0f * tx), sy = ty * ty * (3.0f - 2.0f * ty);
      const float dsx = 6.0f * tx * (1.0f - tx), dsy = 6.0f * ty * (1.0f - ty);
      const float a = lattice(i, j), b = lattice(i + 1, j), c = lattice(i, j + 1), d = lattice(i + 1, j + 1);
      const float value = a + (b - a) * sx + (c - a) * sy + (a - b - c + d) * sx * sy;
      const float ddx = ((b - a) + (a - b - c + d) * sy) * dsx, ddy = ((c - a) + (a - b - c + d) * sx) * dsy;
      std::uint8_t* texel = &rgba[(static_cast<std::size_t>(y) * size + static_cast<std::size_t>(x)) * 4u];
      texel[0] = to_byte(ddx / 3.0f + 0.5f);
      texel[1] = to_byte(ddy / 3.0f + 0.5f);
      texel[2] = to_byte(value);
      texel[3] = 255;
    }
  return rgba;
}

}  // namespace xf::render
