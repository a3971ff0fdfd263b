#include "xf/surface/sampling.hpp"

#include <algorithm>
#include <cmath>

#include "xf/surface/geometry.hpp"

namespace xf::surface {

namespace {

void region_triangles(const FaceMesh& mesh, const std::vector<glm::vec3>& positions, const FaceRegion& r, float weight,
                      std::vector<std::uint32_t>& tris, std::vector<double>& weights) {
  auto push = [&](std::uint32_t t, float w) {
    if (!walkable(mesh, t)) return;
    const auto& k = mesh.triangles[t];
    const float area =
        0.5f * glm::length(glm::cross(positions[k[1]] - positions[k[0]], positions[k[2]] - positions[k[0]]));
    tris.push_back(t);
    weights.push_back(double(area) * w * weight);
  };
  if (!r.triangles.empty()) {
    for (std::uint32_t t : r.triangles) push(t, 1.0f);
    return;
  }
  for (std::size_t i = 0; i < r.vertices.size(); ++i)
    for (const std::uint32_t t : mesh.topology.triangles_around(r.vertices[i])) push(t, r.weights[i]);
}

}  // namespace

bool sample_skin(const FaceMesh& mesh, const std::vector<glm::vec3>& positions, std::span<const WeightedRegion> regions,
                 std::uint32_t count, Pcg32& rng, std::vector<std::uint32_t>& triangles,
                 std::vector<glm::vec2>& barycentrics) {
  std::vector<std::uint32_t> tris;
  std::vector<double> weights;
  for (const WeightedRegion& wr : regions)
    if (const FaceRegion* r = mesh.find_region(wr.name))
      region_triangles(mesh, positions, *r, wr.weight, tris, weights);
  if (tris.empty()) return false;
  std::vector<double> cumulative(weights.size());
  double total = 0.0;
  for (std::size_t i = 0; i < weights.size(); ++i) cumulative[i] = total += weights[i];
  if (!(total > 0.0)) return false;
  triangles.clear();
  barycentrics.clear();
  for (std::uint32_t i = 0; i < count; ++i) {
    const double u = double(rng.uniform01()) * total;
    const auto it = std::upper_bound(cumulative.begin(), cumulative.end(), u);
    const std::size_t k = std::min(static_cast<std::size_t>(it - cumulative.begin()), tris.size() - 1);
    const float r1 = std::sqrt(rng.uniform01()), r2 = rng.uniform01();
    triangles.push_back(tris[k]);
    barycentrics.emplace_back(r1 * (1.0f - r2), r1 * r2);
  }
  return true;
}

}  // namespace xf::surface
