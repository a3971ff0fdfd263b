#pragma once
// The blush stage: blood follows emotion per face region (blush_dynamics.hpp), spreads smoothly
// across region borders, and becomes a per-vertex linear-sRGB colour through the spectral skin
// table (modules/skin).
//
//   xf::install_blush(world, schedule);      // components, resources, the "blush" system
//   world.add<xf::SkinTone>(npc, xf::skin_tone_preset(xf::Fitzpatrick::III));
//   // each tick: Emotion → SkinTone::regions → SkinColor::linear_rgb (one per mesh vertex)
//
// Reads: Face (mesh id), Emotion (optional: none means at rest), the FaceLibrary resource.
// Writes: SkinTone::regions, SkinColor (added on the first tick an entity has a Face and SkinTone).
#include <cstdint>
#include <glm/glm.hpp>
#include <memory>
#include <span>
#include <vector>

#include <components/skin_color.hpp>
#include <components/skin_tone.hpp>
#include <systems/blush/blush_dynamics.hpp>
#include <xf/assets/face_mesh.hpp>
#include <xf/ecs/schedule.hpp>
#include <xf/ecs/world.hpp>
#include <xf/skin/skin_table.hpp>

namespace xf {

// The spectral model and its table, shared (read-only) by every character: a transient resource
// named "skin_table".
struct SkinTableResource {
  std::shared_ptr<const skin::SkinModel> model;
  std::shared_ptr<const skin::SkinTable> table;
};
// Built once per process on first call (a few milliseconds) and shared.
const SkinTableResource& default_skin_table();

// How much each face region's blood shows at each vertex: influence(v, r) =
// smoothstep(1 − d / falloff), d = min over the region's vertices u of (surface distance u→v +
// (1 − w_u) · falloff), w_u the region's own membership weight. Distances run over the mesh edges of
// skin triangles (welded across UV seams), so colour never jumps the lips or the eyelid gap.
struct BlushMeshData {
  const FaceMesh* mesh = nullptr;
  float falloff_m = 0.0f;
  std::vector<RegionResponse> responses;      // per region
  std::vector<std::uint32_t> offsets;         // CSR per vertex (size vertices + 1)
  std::vector<std::uint32_t> region;          // region index of each influence
  std::vector<float> influence;               // its weight in (0, 1]
  std::size_t influenced_vertices = 0;        // vertices with at least one influence
};
BlushMeshData build_blush_mesh_data(const FaceMesh& mesh, float falloff_m);

// Cache of BlushMeshData per mesh (and falloff): a transient resource named "blush_cache". Keyed by
// a weak reference, so a mesh dropped from the library (and another allocated where it was) can never
// be served stale data.
struct BlushCache {
  struct Entry {
    std::weak_ptr<const FaceMesh> mesh;
    std::shared_ptr<const BlushMeshData> data;
  };
  std::vector<Entry> entries;
  const BlushMeshData& get(const std::shared_ptr<const FaceMesh>& mesh, float falloff_m);
};

// Advances every region of `tone` by dt towards what `emotion` asks (regions sized to `responses`).
void update_region_blood(SkinTone& tone, std::span<const RegionResponse> responses, const Emotion& emotion, float dt);

// Per-vertex blood and colour: blood(v) = rest + Σ_r influence(v, r) (region_r − rest) / max(1, Σ influence),
// colour = slice(blood(v)). Vertices outside every region get the rest colour.
void shade_vertices(const BlushMeshData& data, std::span<const BloodState> regions, BloodState rest,
                    const skin::BloodSlice& slice, std::vector<glm::vec3>& linear_rgb, std::vector<glm::vec2>& blood);

void blush_system(World& world);

// Registers SkinTone ("SkinTone", state) and SkinColor ("SkinColor", transient), the "skin_table"
// and "blush_cache" resources, and adds blush_system to stage "blush" as "blush". Face (and
// Emotion, if characters feel anything) are registered by whoever owns them (the plugin); the world
// needs the core clock (install_core) and, for anything to be coloured, a FaceLibrary resource.
void install_blush(World& world, Schedule& schedule);

}  // namespace xf
