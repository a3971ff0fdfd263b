#pragma once
// Steps that turn raw glTF geometry into the runtime FaceMesh (internal).
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include <xf/assets/face_mesh.hpp>
#include <xf/assets/loader.hpp>

namespace xf::detail {

// Topology on welded vertices. `original_index` (one per vertex, or empty) is the exporter's
// pre-split vertex id (ICT's _ICT_VERTEX_INDEX); without it vertices weld by exact position.
// Vertices only weld within one material class (skin does not weld to the eyeball it touches).
void build_topology(FaceMesh& mesh, const std::vector<std::int64_t>& original_index);

struct RegionInputs {
  std::filesystem::path asset_path;
  const nlohmann::json* mesh_extras = nullptr;  // the face mesh's "extras", if any
  std::vector<std::int64_t> original_index;     // as for build_topology
  bool use_sidecar = true, use_landmarks = true;
};
// Fills mesh.landmarks and mesh.regions: sidecar JSON, else landmarks, else automatic derivation
// from ARKit-named morph targets plus geometry (region by region: a sidecar may name only some).
void build_regions(FaceMesh& mesh, const RegionInputs& in, std::vector<std::string>& warnings);

// Region derivations, exposed for the tests that compare them.
std::vector<FaceRegion> regions_from_landmarks(const FaceMesh& mesh);
std::vector<FaceRegion> regions_automatic(const FaceMesh& mesh, std::vector<std::string>& warnings);

}  // namespace xf::detail
