#include "xf/beads/bead_field.hpp"

#include <xf/fluid/neighbour_grid.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

namespace xf::beads {

namespace {
constexpr float pi = 3.14159265358979f;
// cos θ and sin θ of the contact angle, and V / R³ of its cap: (π / 3)(2 − 3 cos θ + cos³ θ).
constexpr float contact_cos = contact_angle_cos;
const float contact_sin = std::sqrt(1.0f - contact_cos * contact_cos);  // sqrt is correctly rounded everywhere
constexpr float max_sweep_reach = 0.01f;                                // m (sweep)
constexpr float cap_volume_per_cube = pi / 3.0f * (2.0f - 3.0f * contact_cos + contact_cos * contact_cos * contact_cos);
}  // namespace

Cap cap_of(float volume_m3) {
  if (!(volume_m3 > 0.0f)) return {};
  const float sphere = std::cbrt(volume_m3 / cap_volume_per_cube);
  return {sphere, sphere * contact_cos, sphere * contact_sin};
}

float cap_radius(float volume_m3) { return cap_of(volume_m3).base_radius; }

float gland_weight(std::uint32_t pore) {
  // An integer hash (a murmur3-style finaliser) to u in [0, 1), then a heavy tail: most glands near
  // the mean, one in twenty several times faster.
  std::uint32_t x = pore * 0x9e3779b9u + 0x7f4a7c15u;
  x ^= x >> 16;
  x *= 0x85ebca6bu;
  x ^= x >> 13;
  x *= 0xc2b2ae35u;
  x ^= x >> 16;
  const float u = static_cast<float>(x >> 8) / 16777216.0f;
  const float u4 = u * u * u * u;
  return 0.25f + 0.5f * u + 4.0f * u4 * u4 * u4;
}

std::vector<std::array<std::uint32_t, 2>> neighbour_pairs(std::span<const glm::vec3> pores, float reach) {
  std::vector<std::array<std::uint32_t, 2>> pairs;
  if (!(reach > 0.0f)) return pairs;
  // Sort by x, then sweep: each pore meets only those within `reach` in x.
  std::vector<std::uint32_t> order(pores.size());
  for (std::uint32_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    return pores[a].x < pores[b].x || (pores[a].x == pores[b].x && a < b);
  });
  const float reach2 = reach * reach;
  for (std::size_t i = 0; i < order.size(); ++i)
    for (std::size_t j = i + 1; j < order.size() && pores[order[j]].x - pores[order[i]].x < reach; ++j) {
      const glm::vec3 d = pores[order[j]] - pores[order[i]];
      if (glm::dot(d, d) < reach2) pairs.push_back({std::min(order[i], order[j]), std::max(order[i], order[j])});
    }
  std::sort(pairs.begin(), pairs.end());
  return pairs;
}

std::vector<float> pair_distances(std::span<const glm::vec3> pores,
                                  std::span<const std::array<std::uint32_t, 2>> pairs) {
  std::vector<float> out(pairs.size(), 0.0f);
  for (std::size_t i = 0; i < pairs.size(); ++i)
    if (pairs[i][0] < pores.size() && pairs[i][1] < pores.size())
      out[i] = glm::length(pores[pairs[i][1]] - pores[pairs[i][0]]);
  return out;
}

StepResult step(std::span<float> volumes, std::span<const std::array<std::uint32_t, 2>> pairs,
                std::span<const float> distances, double secreted, float handover_volume, float kept_fraction,
                std::vector<Handover>& out) {
  StepResult result;
  const std::size_t n = volumes.size();
  if (n == 0) return result;
  double& evaporated = result.evaporated;
  if (kept_fraction >= 0.0f && kept_fraction < 1.0f)
    for (float& v : volumes) {
      const float left = v * kept_fraction;
      evaporated += static_cast<double>(v) - static_cast<double>(left);
      v = left;
    }
  if (std::isfinite(secreted) && secreted > 0.0) {
    thread_local std::vector<float> weight;
    weight.resize(n);
    double weight_sum = 0.0;
    for (std::uint32_t i = 0; i < n; ++i) weight[i] = gland_weight(i), weight_sum += weight[i];
    for (std::uint32_t i = 0; i < n; ++i) volumes[i] += static_cast<float>(secreted * weight[i] / weight_sum);
  }
  for (float& v : volumes)
    if (!std::isfinite(v) || v < 0.0f) v = 0.0f;
  // Touching needs r_a + r_b > d, so the larger bead's radius past d / 2: pairs whose beads are both
  // well under the volume of a d / 2 cap are passed over without a cube root (1 % margin, so the
  // shortcut never decides a pair the exact test would merge). Radii are taken once a tick and bead
  // (-1: not yet), and again after a merge.
  thread_local std::vector<float> radius;
  radius.assign(n, -1.0f);
  const auto radius_of = [&](std::uint32_t i) {
    if (radius[i] < 0.0f) radius[i] = cap_radius(volumes[i]);
    return radius[i];
  };
  // × d³: the volume of a cap whose footprint radius is d / 2, less 1 %.
  const float half_cap = cap_volume_per_cube / (8.0f * contact_sin * contact_sin * contact_sin) * 0.99f;
  for (std::size_t k = 0; k < pairs.size() && k < distances.size(); ++k) {
    const auto [a, b] = pairs[k];
    if (a >= n || b >= n || volumes[a] <= 0.0f || volumes[b] <= 0.0f) continue;
    const float d = distances[k];
    if (std::max(volumes[a], volumes[b]) < half_cap * d * d * d) continue;
    if (!(radius_of(a) + radius_of(b) > d)) continue;
    const std::uint32_t keep = volumes[b] > volumes[a] ? b : a, gone = keep == a ? b : a;
    volumes[keep] += volumes[gone];
    volumes[gone] = 0.0f;
    radius[keep] = -1.0f;
    ++result.merges;
  }
  if (!(handover_volume > 0.0f)) return result;
  // At most a few particles per bead and tick: a flood (a game's absurd rate) stays on the skin and
  // leaves over the following ticks instead of allocating without bound.
  constexpr int max_per_tick = 4;
  for (std::uint32_t i = 0; i < n; ++i)
    for (int k = 0; k < max_per_tick && volumes[i] >= handover_volume; ++k) {
      volumes[i] -= handover_volume;
      out.push_back({i});
    }
  return result;
}

std::uint32_t sweep(std::span<float> volumes, std::span<const glm::vec3> pores, std::span<const Drop> drops,
                    std::span<float> taken) {
  std::fill(taken.begin(), taken.end(), 0.0f);
  const std::size_t n = std::min(volumes.size(), pores.size());
  if (n == 0 || drops.empty() || taken.size() < drops.size()) return 0;
  // Reaches are capped at 1 cm (a bead that size holds 3 mL): absurd volumes from a game cost no
  // more than a handful of cells each.
  const auto reach_of = [](float radius) { return radius < max_sweep_reach ? radius : max_sweep_reach; };
  const auto finite = [](const glm::vec3& p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z); };
  // The live beads on the SPH's neighbour grid (xf::fluid), cells as wide as the longest reach, so
  // a drop meets only the beads in the 27 cells around its own.
  thread_local std::vector<std::uint32_t> live;
  live.clear();
  float max_bead = 0.0f, max_drop = 0.0f;
  for (std::uint32_t i = 0; i < n; ++i)
    if (volumes[i] > 0.0f && finite(pores[i])) live.push_back(i), max_bead = std::max(max_bead, volumes[i]);
  for (const Drop& d : drops)
    if (std::isfinite(d.radius)) max_drop = std::max(max_drop, reach_of(d.radius));
  if (live.empty() || !(max_drop > 0.0f)) return 0;
  thread_local fluid::NeighbourGrid grid;
  const fluid::PointArrays points{&pores[0].x, &pores[0].y, &pores[0].z, sizeof(glm::vec3), live.data()};
  grid.build(points, live.size(), reach_of(cap_radius(max_bead)) + max_drop);
  std::uint32_t swept = 0;
  std::array<fluid::IndexRange, fluid::NeighbourGrid::max_ranges> ranges;
  for (std::size_t k = 0; k < drops.size(); ++k) {
    const Drop& d = drops[k];
    if (!(d.radius > 0.0f) || !finite(d.rest_position)) continue;
    // Summed in double, where a drop's handful of beads add exactly: what it takes does not depend
    // on the order the grid lists them in.
    double took = 0.0;
    const auto [cx, cy, cz] = grid.cell_of(d.rest_position.x, d.rest_position.y, d.rest_position.z);
    const std::size_t count = grid.neighbour_ranges(cx, cy, cz, ranges);
    for (std::size_t r = 0; r < count; ++r)
      for (std::uint32_t slot = ranges[r].begin; slot < ranges[r].end; ++slot) {
        const std::uint32_t i = live[grid.order()[slot]];
        if (!(volumes[i] > 0.0f)) continue;  // already swept by an earlier drop
        const float reach = reach_of(cap_radius(volumes[i])) + reach_of(d.radius);
        const glm::vec3 between = pores[i] - d.rest_position;
        if (!(glm::dot(between, between) < reach * reach)) continue;
        took += volumes[i];
        volumes[i] = 0.0f;
        ++swept;
      }
    taken[k] = static_cast<float>(took);
  }
  return swept;
}

double total_volume(std::span<const float> volumes) {
  double sum = 0.0;
  for (float v : volumes) sum += v;
  return sum;
}

}  // namespace xf::beads
