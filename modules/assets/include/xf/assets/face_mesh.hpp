#pragma once
// FaceMesh: the immutable runtime face built from an asset (see loader.hpp), shared by every
// character that wears it. Face space: metres, +Y up, the face looking down +Z; "left" is the
// character's own left (+X).
#include <array>
#include <cstdint>
#include <glm/glm.hpp>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace xf {

enum class MaterialClass : std::uint8_t { skin, eye, teeth, lacrimal_fluid, lashes, other };
std::string_view material_class_name(MaterialClass m);

struct FacePrimitive {
  std::string name;  // glTF mesh/primitive or material name it came from
  std::string material_name;
  MaterialClass material = MaterialClass::other;
  std::uint32_t first_vertex = 0, vertex_count = 0;
  std::uint32_t first_triangle = 0, triangle_count = 0;
};

// Sparse morph target: only the vertices it moves.
struct MorphTarget {
  std::string name;
  std::vector<std::uint32_t> vertices;     // ascending
  std::vector<glm::vec3> position_deltas;  // one per entry of `vertices`, face space metres
  std::vector<glm::vec3> normal_deltas;    // empty when the asset has none
  std::vector<glm::vec3> tangent_deltas;   // empty when the asset has none
  float default_weight = 0.0f;
};

enum class RegionSource : std::uint8_t { sidecar, landmarks, automatic };
std::string_view region_source_name(RegionSource s);

// A named part of the face with smooth membership weights (1 inside, falling to 0 at the border).
struct FaceRegion {
  std::string name;                      // see region_names below
  std::vector<std::uint32_t> vertices;   // ascending
  std::vector<float> weights;            // one per entry of `vertices`, in (0, 1]
  std::vector<std::uint32_t> triangles;  // ascending; triangles whose vertices are all in the region
  RegionSource source = RegionSource::automatic;
};

namespace region_names {
inline constexpr std::string_view forehead_left = "forehead_left";
inline constexpr std::string_view forehead_middle = "forehead_middle";
inline constexpr std::string_view forehead_right = "forehead_right";
inline constexpr std::string_view brow_left = "brow_left";
inline constexpr std::string_view brow_right = "brow_right";
inline constexpr std::string_view upper_lid_left = "upper_lid_left";
inline constexpr std::string_view upper_lid_right = "upper_lid_right";
inline constexpr std::string_view lower_lid_left = "lower_lid_left";
inline constexpr std::string_view lower_lid_right = "lower_lid_right";
inline constexpr std::string_view inner_eye_corner_left = "inner_eye_corner_left";
inline constexpr std::string_view inner_eye_corner_right = "inner_eye_corner_right";
inline constexpr std::string_view lower_lid_margin_left = "lower_lid_margin_left";
inline constexpr std::string_view lower_lid_margin_right = "lower_lid_margin_right";
inline constexpr std::string_view cheek_left = "cheek_left";
inline constexpr std::string_view cheek_right = "cheek_right";
inline constexpr std::string_view nose = "nose";
inline constexpr std::string_view upper_lip = "upper_lip";
inline constexpr std::string_view chin = "chin";
inline constexpr std::string_view jaw_line = "jaw_line";
}  // namespace region_names

inline constexpr std::uint32_t no_neighbour = 0xffffffffu;

struct FaceTopology {
  // For triangle t with corners (a, b, c): the triangles across edges ab, bc, ca, or no_neighbour
  // on a boundary. Computed on welded vertices, so seams where the exporter split vertices (UV
  // seams) are crossed.
  std::vector<std::array<std::uint32_t, 3>> triangle_neighbours;
  std::vector<std::uint32_t> weld;  // vertex -> representative vertex of its welded group
  // CSR over welded groups, indexed by representative: the triangles around group r are
  // vertex_triangles[offsets[r] .. offsets[r + 1]) (empty for a vertex that is not its group's
  // representative). Size vertices + 1. Each group's list is stored once, so the table stays
  // linear in the triangles however many vertices weld together; read a vertex's triangles with
  // triangles_around(v), which goes through weld[] (a split seam vertex sees both sides).
  std::vector<std::uint32_t> vertex_triangle_offsets;
  std::vector<std::uint32_t> vertex_triangles;

  [[nodiscard]] std::span<const std::uint32_t> triangles_around(std::uint32_t v) const {
    if (v >= weld.size() || std::size_t{weld[v]} + 1 >= vertex_triangle_offsets.size()) return {};
    const std::uint32_t r = weld[v];
    return {vertex_triangles.data() + vertex_triangle_offsets[r],
            vertex_triangle_offsets[r + 1] - vertex_triangle_offsets[r]};
  }
};

struct FaceMesh {
  std::string name;
  std::string source_path;
  std::vector<glm::vec3> rest_positions;
  std::vector<glm::vec3> rest_normals;
  std::vector<glm::vec2> uvs;  // empty when the asset has none
  std::vector<std::array<std::uint32_t, 3>> triangles;
  std::vector<MaterialClass> triangle_materials;  // one per triangle (from its primitive)
  std::vector<FacePrimitive> primitives;
  std::vector<MorphTarget> morph_targets;
  FaceTopology topology;
  std::vector<FaceRegion> regions;
  std::vector<std::uint32_t> landmarks;  // vertex indices (68 multi-PIE points where the asset has them)
  glm::vec3 bounds_min{0.0f}, bounds_max{0.0f};

  [[nodiscard]] const FaceRegion* find_region(std::string_view region_name) const;
  [[nodiscard]] std::optional<std::uint32_t> find_morph_target(std::string_view target_name) const;
};

// rest_positions + sum of weight * position_deltas, into `positions` (resized). A zero weight adds
// nothing, so all-zero weights give the rest positions bit for bit. `weights` may be shorter than
// morph_targets (missing weights count as zero); non-finite weights are treated as zero.
void apply_morph_targets(const FaceMesh& mesh, const std::vector<float>& weights, std::vector<glm::vec3>& positions);

// Area-weighted vertex normals of `positions` over mesh.triangles, shared across welded vertices
// (topology.weld) so UV seams do not show. Needed after morphing: the ICT targets carry no normal
// deltas. Degenerate neighbourhoods fall back to the rest normal.
void compute_normals(const FaceMesh& mesh, const std::vector<glm::vec3>& positions, std::vector<glm::vec3>& normals);

}  // namespace xf
