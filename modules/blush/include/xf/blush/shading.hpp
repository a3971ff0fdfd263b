#pragma once
// Blood in the face, shaded per vertex, without the ECS: how much each face region's blood shows at
// each vertex (blended across region and primitive borders into the rest of the head), the regions'
// blood stepped towards what the emotion asks (xf/blush/dynamics.hpp), and each vertex's linear-sRGB
// colour from the spectral skin table (xf::skin). Works on the component structs SkinTone, BloodState
// and Emotion, as xf::facs works on AuPose; the blush system (systems/blush) runs it per character.
#include <cstdint>
#include <glm/glm.hpp>
#include <memory>
#include <span>
#include <vector>

#include <components/emotion.hpp>
#include <components/skin_tone.hpp>
#include <xf/assets/face_mesh.hpp>
#include <xf/blush/dynamics.hpp>
#include <xf/skin/skin_table.hpp>

namespace xf {

// The spectral model and its table, shared (read-only) by every character: a transient resource
// named "skin_table".
struct SkinTableResource {
  std::shared_ptr<const skin::SkinModel> model;
  std::shared_ptr<const skin::SkinTable> table;
};
// Built once per process on first call and shared.
const SkinTableResource& default_skin_table();

// How much each face region's blood shows at each vertex. Every skin vertex belongs to the mesh's
// regions by their weights and to the "surround" (the rest of the head's skin: scalp, ears, neck)
// by what is left; each membership is then smoothed over the rest surface with a compact kernel of
// radius R (BlushDynamics::blend_radius_m):
//   influence(v, r) = Σ_u A_u K(|p_u − p_v|) m_r(u) / Σ_u A_u K(|p_u − p_v|),  K(d) = (1 − d²/R²)³,
// u over skin vertices, A_u their area. The influences at a vertex sum to 1, so region colours
// blend into each other and into the surround over about R with no edge anywhere; distances are in
// space, so primitive borders (M_Face / M_BackHead) and UV seams are crossed like any other place,
// and welded vertices read their group's value. Region index nr (= mesh.regions.size()) is the
// surround. Built once per mesh.
struct BlushMeshData {
  const FaceMesh* mesh = nullptr;
  float blend_radius_m = 0.0f;
  std::vector<RegionResponse> responses;  // per region, then the surround
  std::vector<std::uint32_t> offsets;     // CSR per vertex (size vertices + 1)
  std::vector<std::uint32_t> region;      // region index of each influence
  std::vector<float> influence;           // its weight in (0, 1], summing to 1 per skin vertex
  std::size_t influenced_vertices = 0;    // skin vertices (the others keep the rest colour)
};
BlushMeshData build_blush_mesh_data(const FaceMesh& mesh, float blend_radius_m);

// Cache of BlushMeshData per mesh (and blend radius): a transient resource named "blush_cache". Keyed by
// a weak reference, so a mesh dropped from the library (and another allocated where it was) can never
// be served stale data.
struct BlushCache {
  struct Entry {
    std::weak_ptr<const FaceMesh> mesh;
    std::shared_ptr<const BlushMeshData> data;
  };
  std::vector<Entry> entries;
  const BlushMeshData& get(const std::shared_ptr<const FaceMesh>& mesh, float blend_radius_m);
};

// Advances every region of `tone` (and the surround) by dt towards what `emotion` asks (regions
// sized to `responses`).
void update_region_blood(SkinTone& tone, std::span<const RegionResponse> responses, const Emotion& emotion, float dt);

// Per-vertex blood and colour: blood(v) = rest + Σ_r influence(v, r) (region_r − rest) / max(1, Σ influence),
// colour = slice(blood(v)), then, for exaggeration k ≠ 1, rest colour + k (colour − rest colour)
// clamped to 0–1. Vertices that are not skin get the rest colour.
void shade_vertices(const BlushMeshData& data, std::span<const BloodState> regions, BloodState rest,
                    const skin::BloodSlice& slice, std::vector<glm::vec3>& linear_rgb, std::vector<glm::vec2>& blood,
                    float exaggeration = 1.0f);

}  // namespace xf
