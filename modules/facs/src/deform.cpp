#include "xf/facs/deform.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace xf::facs {

namespace {

// CSR from (key, value) pairs: offsets of size keys + 1, values grouped by key in input order.
void build_csr(std::size_t keys, const std::vector<std::pair<std::uint32_t, std::uint32_t>>& pairs,
               std::vector<std::uint32_t>& offsets, std::vector<std::uint32_t>& values) {
  offsets.assign(keys + 1, 0);
  for (const auto& [k, v] : pairs) ++offsets[k + 1];
  for (std::size_t i = 0; i < keys; ++i) offsets[i + 1] += offsets[i];
  values.resize(pairs.size());
  std::vector<std::uint32_t> cursor(offsets.begin(), offsets.end() - 1);
  for (const auto& [k, v] : pairs) values[cursor[k]++] = v;
}

glm::vec3 triangle_normal(const std::vector<glm::vec3>& p, const std::array<std::uint32_t, 3>& t) {
  const glm::vec3 a = p[t[0]], b = p[t[1]], c = p[t[2]];
  return glm::cross(b - a, c - a);
}

void blend_vertex(const FaceMesh& mesh, const DeformCache& c, const std::vector<float>& w, std::uint32_t v,
                  std::vector<glm::vec3>& positions) {
  glm::vec3 p = mesh.rest_positions[v];
  for (std::uint32_t k = c.vertex_entry_offsets[v]; k < c.vertex_entry_offsets[v + 1]; ++k) {
    const float wt = w[c.entry_target[k]];
    if (wt != 0.0f) p += wt * c.entry_delta[k];
  }
  positions[v] = p;
}

void group_normal(const DeformCache& c, const DeformState& s, std::uint32_t g, std::vector<glm::vec3>& normals) {
  glm::vec3 n(0.0f);
  for (std::uint32_t k = c.group_triangle_offsets[g]; k < c.group_triangle_offsets[g + 1]; ++k)
    n += s.triangle_normals[c.group_triangles[k]];
  const float len2 = glm::dot(n, n);
  // Degenerate (zero-area) neighbourhoods keep their rest normal: never a NaN.
  const glm::vec3 unit = (len2 > 1e-30f && std::isfinite(len2)) ? n / std::sqrt(len2) : c.fallback_normals[g];
  for (std::uint32_t k = c.group_member_offsets[g]; k < c.group_member_offsets[g + 1]; ++k) normals[c.group_members[k]] = unit;
}

void prepare(const DeformCache& c, DeformState& s) {
  if (s.vertex_mark.size() != c.vertex_count) s.vertex_mark.assign(c.vertex_count, 0);
  if (s.triangle_mark.size() != c.triangle_count) s.triangle_mark.assign(c.triangle_count, 0);
  if (s.group_mark.size() + 1 != c.group_member_offsets.size()) s.group_mark.assign(c.group_member_offsets.size() - 1, 0);
  if (++s.stamp == 0) {  // wrapped: clear once every 2^32 ticks
    std::fill(s.vertex_mark.begin(), s.vertex_mark.end(), 0u);
    std::fill(s.triangle_mark.begin(), s.triangle_mark.end(), 0u);
    std::fill(s.group_mark.begin(), s.group_mark.end(), 0u);
    s.stamp = 1;
  }
}

}  // namespace

DeformCache DeformCache::build(const FaceMesh& mesh) {
  DeformCache c;
  const std::size_t nv = mesh.rest_positions.size();
  c.vertex_count = nv;
  c.triangle_count = mesh.triangles.size();
  c.target_count = mesh.morph_targets.size();
  for (const auto& t : mesh.triangles)
    for (std::uint32_t v : t)
      if (v >= nv) throw std::invalid_argument("xf::facs::DeformCache: triangle index " + std::to_string(v) + " out of range");

  // Transposed morph deltas, per vertex in ascending target order.
  std::vector<std::uint32_t> counts(nv + 1, 0);
  for (std::size_t t = 0; t < mesh.morph_targets.size(); ++t) {
    const MorphTarget& m = mesh.morph_targets[t];
    if (m.vertices.size() != m.position_deltas.size())
      throw std::invalid_argument("xf::facs::DeformCache: morph target '" + m.name + "' has mismatched vertex/delta counts");
    for (std::uint32_t v : m.vertices) {
      if (v >= nv) throw std::invalid_argument("xf::facs::DeformCache: morph target '" + m.name + "' vertex out of range");
      ++counts[v + 1];
    }
  }
  for (std::size_t i = 0; i < nv; ++i) counts[i + 1] += counts[i];
  c.vertex_entry_offsets = counts;
  c.entry_target.resize(counts[nv]);
  c.entry_delta.resize(counts[nv]);
  std::vector<std::uint32_t> cursor(counts.begin(), counts.end() - 1);
  for (std::size_t t = 0; t < mesh.morph_targets.size(); ++t) {
    const MorphTarget& m = mesh.morph_targets[t];
    for (std::size_t k = 0; k < m.vertices.size(); ++k) {
      const std::uint32_t slot = cursor[m.vertices[k]]++;
      c.entry_target[slot] = static_cast<std::uint32_t>(t);
      c.entry_delta[slot] = m.position_deltas[k];
    }
  }

  // Weld groups (identity when the asset has no weld map).
  const bool has_weld = mesh.topology.weld.size() == nv;
  std::vector<std::uint32_t> group_of_rep(nv, 0xffffffffu);
  c.group_of.resize(nv);
  std::uint32_t groups = 0;
  for (std::size_t v = 0; v < nv; ++v) {
    std::uint32_t rep = has_weld ? mesh.topology.weld[v] : static_cast<std::uint32_t>(v);
    if (rep >= nv) rep = static_cast<std::uint32_t>(v);
    if (group_of_rep[rep] == 0xffffffffu) group_of_rep[rep] = groups++;
    c.group_of[v] = group_of_rep[rep];
  }
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
  pairs.reserve(nv);
  for (std::size_t v = 0; v < nv; ++v) pairs.emplace_back(c.group_of[v], static_cast<std::uint32_t>(v));
  build_csr(groups, pairs, c.group_member_offsets, c.group_members);

  pairs.clear();
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    for (std::uint32_t v : mesh.triangles[t]) pairs.emplace_back(v, static_cast<std::uint32_t>(t));
  build_csr(nv, pairs, c.vertex_triangle_offsets, c.vertex_triangles);

  pairs.clear();
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& tri = mesh.triangles[t];
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t g = c.group_of[tri[static_cast<std::size_t>(k)]];
      // A triangle with two corners in one group (collapsed edge) counts once for that group.
      bool seen = false;
      for (int j = 0; j < k; ++j) seen = seen || c.group_of[tri[static_cast<std::size_t>(j)]] == g;
      if (!seen) pairs.emplace_back(g, static_cast<std::uint32_t>(t));
    }
  }
  build_csr(groups, pairs, c.group_triangle_offsets, c.group_triangles);

  c.fallback_normals.assign(groups, glm::vec3(0.0f, 0.0f, 1.0f));
  for (std::uint32_t g = 0; g < groups; ++g) {
    const std::uint32_t v = c.group_members[c.group_member_offsets[g]];
    if (v < mesh.rest_normals.size()) {
      const glm::vec3 n = mesh.rest_normals[v];
      const float len2 = glm::dot(n, n);
      if (len2 > 1e-12f && std::isfinite(len2)) c.fallback_normals[g] = n / std::sqrt(len2);
    }
  }
  return c;
}

void deform_full(const FaceMesh& mesh, const DeformCache& c, DeformState& s, const std::vector<float>& weights,
                 std::vector<glm::vec3>& positions, std::vector<glm::vec3>& normals) {
  if (weights.size() != c.target_count) throw std::invalid_argument("xf::facs::deform_full: one weight per morph target expected");
  positions.resize(c.vertex_count);
  normals.resize(c.vertex_count);
  for (std::uint32_t v = 0; v < c.vertex_count; ++v) blend_vertex(mesh, c, weights, v, positions);
  s.triangle_normals.resize(c.triangle_count);
  for (std::size_t t = 0; t < c.triangle_count; ++t) s.triangle_normals[t] = triangle_normal(positions, mesh.triangles[t]);
  const auto groups = static_cast<std::uint32_t>(c.group_member_offsets.size() - 1);
  for (std::uint32_t g = 0; g < groups; ++g) group_normal(c, s, g, normals);
}

std::size_t deform_changed(const FaceMesh& mesh, const DeformCache& c, DeformState& s, const std::vector<std::uint32_t>& changed,
                           const std::vector<float>& weights, std::vector<glm::vec3>& positions, std::vector<glm::vec3>& normals) {
  if (weights.size() != c.target_count || !s.valid_for(c) || positions.size() != c.vertex_count || normals.size() != c.vertex_count)
    throw std::invalid_argument("xf::facs::deform_changed: state does not match the mesh (run deform_full first)");
  if (changed.empty()) return 0;
  prepare(c, s);
  const std::uint32_t stamp = s.stamp;
  s.dirty_vertices.clear();
  s.dirty_triangles.clear();
  s.dirty_groups.clear();
  for (std::uint32_t t : changed) {
    for (std::uint32_t v : mesh.morph_targets.at(t).vertices) {
      if (s.vertex_mark[v] == stamp) continue;
      s.vertex_mark[v] = stamp;
      s.dirty_vertices.push_back(v);
    }
  }
  for (std::uint32_t v : s.dirty_vertices) blend_vertex(mesh, c, weights, v, positions);
  for (std::uint32_t v : s.dirty_vertices) {
    for (std::uint32_t k = c.vertex_triangle_offsets[v]; k < c.vertex_triangle_offsets[v + 1]; ++k) {
      const std::uint32_t t = c.vertex_triangles[k];
      if (s.triangle_mark[t] == stamp) continue;
      s.triangle_mark[t] = stamp;
      s.dirty_triangles.push_back(t);
    }
  }
  for (std::uint32_t t : s.dirty_triangles) {
    s.triangle_normals[t] = triangle_normal(positions, mesh.triangles[t]);
    for (std::uint32_t v : mesh.triangles[t]) {
      const std::uint32_t g = c.group_of[v];
      if (s.group_mark[g] == stamp) continue;
      s.group_mark[g] = stamp;
      s.dirty_groups.push_back(g);
    }
  }
  for (std::uint32_t g : s.dirty_groups) group_normal(c, s, g, normals);
  return s.dirty_vertices.size();
}

}  // namespace xf::facs
