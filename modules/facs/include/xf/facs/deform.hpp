#pragma once
// Mesh deformation: sparse morph blend and area-weighted normals, consistent across UV seams.
//
// Positions are rebuilt from the rest pose as rest + sum_t w_t * delta_t over the targets that
// move a vertex, added in ascending target order (targets at weight zero add nothing). So a vertex's position depends
// only on the current weights — never on history — and updating just the vertices of targets whose weight changed gives
// bit-for-bit the same mesh as rebuilding everything. Normals are the normalised sum of the (unnormalised, hence
// area-weighted) cross products of every triangle around a vertex's weld group (FaceTopology::weld), so vertices split
// at UV seams get one shared normal.
#include <array>
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>
#include <xf/assets/face_mesh.hpp>

namespace xf::facs {

// Per-mesh precomputation (immutable, shared by every face wearing the mesh).
struct DeformCache {
  static constexpr std::uint32_t no_group = 0xffffffffu;
  std::size_t vertex_count = 0, triangle_count = 0, target_count = 0, group_count = 0;
  // Weld groups: dense group id per vertex and the members of each group (CSR).
  std::vector<std::uint32_t> group_of;
  std::vector<std::uint32_t> group_member_offsets, group_members;
  // Per triangle, the weld groups of its corners; a corner whose group repeats an earlier corner's
  // (a collapsed edge) is no_group, so each triangle counts once per group.
  std::vector<std::array<std::uint32_t, 3>> triangle_groups;
  // Per group, the triangles around it, ascending (CSR): a group's normal sums these in this order.
  std::vector<std::uint32_t> group_triangle_offsets, group_triangles;
  std::vector<glm::vec3> fallback_normals;  // per group: used when a group's area vanishes
  // What any morph target can move, for the dense update (ascending lists): the vertices, the
  // triangles with such a corner, and the groups of those triangles' corners.
  std::vector<std::uint32_t> morphable_vertices, dense_triangles, dense_groups;

  // Throws std::invalid_argument on a mesh whose indices are out of range.
  static DeformCache build(const FaceMesh& mesh);
};

// Per-face working state that is not simulation state (rebuilt by a full deform when missing).
struct DeformState {
  std::vector<glm::vec3> triangle_normals;  // unnormalised cross products of the current positions
  // Scratch marks (stamps avoid clearing per tick).
  std::vector<std::uint32_t> vertex_mark, group_mark;
  std::uint32_t stamp = 0;
  std::vector<std::uint32_t> dirty_vertices;  // rebuilt by the last deform_changed
  [[nodiscard]] bool valid_for(const DeformCache& c) const { return triangle_normals.size() == c.triangle_count; }
};

// Everything from the rest pose: positions, triangle normals, vertex normals.
void deform_full(const FaceMesh& mesh, const DeformCache& cache, DeformState& state, const std::vector<float>& weights,
                 std::vector<glm::vec3>& positions, std::vector<glm::vec3>& normals);

// Only what the targets in `changed` touch: their vertices, the triangles with a moved corner, and
// the normals of the weld groups around those triangles. Triangles are visited in index order in
// one sequential sweep (cache-friendly); each group then sums its triangles in ascending order, as
// in the full path. Requires state.valid_for(cache) and
// positions/normals/state consistent with the weights before the change. Returns the number of
// vertices rebuilt.
std::size_t deform_changed(const FaceMesh& mesh, const DeformCache& cache, DeformState& state,
                           const std::vector<std::uint32_t>& changed, const std::vector<float>& weights,
                           std::vector<glm::vec3>& positions, std::vector<glm::vec3>& normals);

}  // namespace xf::facs
