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

// Unnormalised (area-weighted) triangle normal, written out in scalars: this runs for every moved
// triangle every tick and must inline into the sweep.
[[gnu::always_inline]] inline void triangle_normal(const glm::vec3* p, const std::array<std::uint32_t, 3>& t,
                                                   glm::vec3& out) {
  const glm::vec3& a = p[t[0]];
  const glm::vec3& b = p[t[1]];
  const glm::vec3& c = p[t[2]];
  const float e1x = b.x - a.x, e1y = b.y - a.y, e1z = b.z - a.z;
  const float e2x = c.x - a.x, e2y = c.y - a.y, e2z = c.z - a.z;
  out.x = e1y * e2z - e1z * e2y;
  out.y = e1z * e2x - e1x * e2z;
  out.z = e1x * e2y - e1y * e2x;
}

// Adds w_t * delta_t for every target with a non-zero weight, in ascending target order, to the
// vertices `take` accepts. Per vertex that is the same sequence of float additions whichever
// vertices are being rebuilt, so a partial rebuild equals a full one bit for bit.
template <class Take>
void add_deltas(const FaceMesh& mesh, const std::vector<float>& w, std::vector<glm::vec3>& positions, Take take) {
  glm::vec3* out = positions.data();
  for (std::size_t t = 0; t < mesh.morph_targets.size(); ++t) {
    const float wt = w[t];
    if (wt == 0.0f) continue;
    const MorphTarget& m = mesh.morph_targets[t];
    const std::uint32_t* verts = m.vertices.data();
    const glm::vec3* deltas = m.position_deltas.data();
    const std::size_t n = m.vertices.size();
    for (std::size_t k = 0; k < n; ++k)
      if (take(verts[k])) out[verts[k]] += wt * deltas[k];
  }
}

void prepare(const DeformCache& c, DeformState& s) {
  if (s.vertex_mark.size() != c.vertex_count) s.vertex_mark.assign(c.vertex_count, 0);
  if (s.group_mark.size() != c.group_count) s.group_mark.assign(c.group_count, 0);
  s.triangle_normals.resize(c.triangle_count);
  if (++s.stamp == 0) {  // wrapped: clear once every 2^32 ticks
    std::fill(s.vertex_mark.begin(), s.vertex_mark.end(), 0u);
    std::fill(s.group_mark.begin(), s.group_mark.end(), 0u);
    s.stamp = 1;
  }
}

// A group's normal: the sum of its triangles' cross products (ascending triangle order, in
// registers), normalised, written to every member.
void write_group_normal(const DeformCache& c, const DeformState& s, std::uint32_t g, std::vector<glm::vec3>& normals) {
  glm::vec3 n(0.0f);
  for (std::uint32_t k = c.group_triangle_offsets[g]; k < c.group_triangle_offsets[g + 1]; ++k)
    n += s.triangle_normals[c.group_triangles[k]];
  const float len2 = n.x * n.x + n.y * n.y + n.z * n.z;
  // Degenerate (zero-area) neighbourhoods keep their rest normal: never a NaN.
  const glm::vec3 unit = (len2 > 1e-30f && std::isfinite(len2)) ? n * (1.0f / std::sqrt(len2)) : c.fallback_normals[g];
  for (std::uint32_t k = c.group_member_offsets[g]; k < c.group_member_offsets[g + 1]; ++k)
    normals[c.group_members[k]] = unit;
}

// Normals after positions changed. `moved(v)` says whether vertex v moved. One sweep recomputes
// the cross product of every triangle with a moved corner and marks its corners' groups; then each
// marked group sums all its triangles (moved or not).
template <class Moved>
void update_normals(const FaceMesh& mesh, const DeformCache& c, DeformState& s, const std::vector<glm::vec3>& positions,
                    std::vector<glm::vec3>& normals, Moved moved) {
  const std::uint32_t stamp = s.stamp;
  const glm::vec3* p = positions.data();
  for (std::size_t t = 0; t < c.triangle_count; ++t) {
    const auto& tri = mesh.triangles[t];
    if (!(moved(tri[0]) || moved(tri[1]) || moved(tri[2]))) continue;
    triangle_normal(p, tri, s.triangle_normals[t]);
    for (std::uint32_t g : c.triangle_groups[t])
      if (g != DeformCache::no_group) s.group_mark[g] = stamp;
  }
  for (std::uint32_t g = 0; g < c.group_count; ++g)
    if (s.group_mark[g] == stamp) write_group_normal(c, s, g, normals);
}

// Every triangle and group.
void all_normals(const FaceMesh& mesh, const DeformCache& c, DeformState& s, const std::vector<glm::vec3>& positions,
                 std::vector<glm::vec3>& normals) {
  const glm::vec3* p = positions.data();
  for (std::size_t t = 0; t < c.triangle_count; ++t) triangle_normal(p, mesh.triangles[t], s.triangle_normals[t]);
  for (std::uint32_t g = 0; g < c.group_count; ++g) write_group_normal(c, s, g, normals);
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
      if (v >= nv)
        throw std::invalid_argument("xf::facs::DeformCache: triangle index " + std::to_string(v) + " out of range");
  for (const MorphTarget& m : mesh.morph_targets) {
    if (m.vertices.size() != m.position_deltas.size())
      throw std::invalid_argument("xf::facs::DeformCache: morph target '" + m.name +
                                  "' has mismatched vertex/delta counts");
    for (std::uint32_t v : m.vertices)
      if (v >= nv)
        throw std::invalid_argument("xf::facs::DeformCache: morph target '" + m.name + "' vertex out of range");
  }

  // Weld groups (identity when the asset has no weld map).
  const bool has_weld = mesh.topology.weld.size() == nv;
  std::vector<std::uint32_t> group_of_rep(nv, no_group);
  c.group_of.resize(nv);
  std::uint32_t groups = 0;
  for (std::size_t v = 0; v < nv; ++v) {
    std::uint32_t rep = has_weld ? mesh.topology.weld[v] : static_cast<std::uint32_t>(v);
    if (rep >= nv) rep = static_cast<std::uint32_t>(v);
    if (group_of_rep[rep] == no_group) group_of_rep[rep] = groups++;
    c.group_of[v] = group_of_rep[rep];
  }
  c.group_count = groups;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
  pairs.reserve(nv);
  for (std::size_t v = 0; v < nv; ++v) pairs.emplace_back(c.group_of[v], static_cast<std::uint32_t>(v));
  build_csr(groups, pairs, c.group_member_offsets, c.group_members);

  c.triangle_groups.resize(c.triangle_count);
  for (std::size_t t = 0; t < c.triangle_count; ++t) {
    const auto& tri = mesh.triangles[t];
    auto& tg = c.triangle_groups[t];
    for (std::size_t k = 0; k < 3; ++k) {
      const std::uint32_t g = c.group_of[tri[k]];
      bool seen = false;
      for (std::size_t j = 0; j < k; ++j) seen = seen || c.group_of[tri[j]] == g;
      tg[k] = seen ? no_group : g;
    }
  }

  pairs.clear();
  for (std::uint32_t t = 0; t < c.triangle_count; ++t)
    for (std::uint32_t g : c.triangle_groups[t])
      if (g != no_group) pairs.emplace_back(g, t);
  build_csr(groups, pairs, c.group_triangle_offsets, c.group_triangles);  // ascending t per group

  std::vector<std::uint8_t> morphable(nv, 0), dense_group(groups, 0);
  for (const MorphTarget& m : mesh.morph_targets)
    for (std::uint32_t v : m.vertices) morphable[v] = 1;
  for (std::uint32_t v = 0; v < nv; ++v)
    if (morphable[v]) c.morphable_vertices.push_back(v);
  for (std::uint32_t t = 0; t < c.triangle_count; ++t) {
    const auto& tri = mesh.triangles[t];
    if (!(morphable[tri[0]] || morphable[tri[1]] || morphable[tri[2]])) continue;
    c.dense_triangles.push_back(t);
    for (std::uint32_t v : tri) dense_group[c.group_of[v]] = 1;
  }
  for (std::uint32_t g = 0; g < groups; ++g)
    if (dense_group[g]) c.dense_groups.push_back(g);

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
  if (weights.size() != c.target_count)
    throw std::invalid_argument("xf::facs::deform_full: one weight per morph target expected");
  positions.resize(c.vertex_count);
  normals.resize(c.vertex_count);
  prepare(c, s);
  std::copy(mesh.rest_positions.begin(), mesh.rest_positions.end(), positions.begin());
  add_deltas(mesh, weights, positions, [](std::uint32_t) { return true; });
  all_normals(mesh, c, s, positions, normals);
  s.dirty_vertices.clear();
}

namespace {

// Everything a morph target can move, nothing else: the groups that can change get the same sums
// as all_normals gives them; the others keep their cached normals, which those sums would reproduce.
void deform_dense(const FaceMesh& mesh, const DeformCache& c, DeformState& s, const std::vector<float>& weights,
                  std::vector<glm::vec3>& positions, std::vector<glm::vec3>& normals) {
  for (std::uint32_t v : c.morphable_vertices) positions[v] = mesh.rest_positions[v];
  add_deltas(mesh, weights, positions, [](std::uint32_t) { return true; });
  const glm::vec3* p = positions.data();
  for (std::uint32_t t : c.dense_triangles) triangle_normal(p, mesh.triangles[t], s.triangle_normals[t]);
  for (std::uint32_t g : c.dense_groups) write_group_normal(c, s, g, normals);
}

}  // namespace

std::size_t deform_changed(const FaceMesh& mesh, const DeformCache& c, DeformState& s,
                           const std::vector<std::uint32_t>& changed, const std::vector<float>& weights,
                           std::vector<glm::vec3>& positions, std::vector<glm::vec3>& normals) {
  if (weights.size() != c.target_count || !s.valid_for(c) || positions.size() != c.vertex_count ||
      normals.size() != c.vertex_count)
    throw std::invalid_argument("xf::facs::deform_changed: state does not match the mesh (run deform_full first)");
  s.dirty_vertices.clear();
  if (changed.empty()) return 0;
  // When the changed targets touch most of what is morphed, rebuilding everything morphable
  // (sequential, no marks) is cheaper than tracking what moved; both give the same bits.
  std::size_t changed_entries = 0, active_entries = 0;
  for (std::uint32_t t : changed) changed_entries += mesh.morph_targets.at(t).vertices.size();
  for (std::size_t t = 0; t < c.target_count; ++t)
    if (weights[t] != 0.0f) active_entries += mesh.morph_targets[t].vertices.size();
  prepare(c, s);
  if (changed_entries * 2 > active_entries + c.morphable_vertices.size()) {
    deform_dense(mesh, c, s, weights, positions, normals);
    return c.morphable_vertices.size();
  }
  const std::uint32_t stamp = s.stamp;
  for (std::uint32_t t : changed) {
    for (std::uint32_t v : mesh.morph_targets.at(t).vertices) {
      if (s.vertex_mark[v] == stamp) continue;
      s.vertex_mark[v] = stamp;
      s.dirty_vertices.push_back(v);
    }
  }
  for (std::uint32_t v : s.dirty_vertices) positions[v] = mesh.rest_positions[v];
  const auto moved = [&](std::uint32_t v) { return s.vertex_mark[v] == stamp; };
  add_deltas(mesh, weights, positions, moved);
  update_normals(mesh, c, s, positions, normals, moved);
  return s.dirty_vertices.size();
}

}  // namespace xf::facs
