#pragma once
// Deriving face regions from one source explicitly (load_face already fills FaceMesh::regions,
// taking each region from the first source that has it: sidecar, landmarks, automatic).
#include <string>
#include <vector>

#include <xf/assets/face_mesh.hpp>

namespace xf {

// RegionSource::landmarks needs mesh.landmarks (68 multi-PIE points); RegionSource::automatic needs
// ARKit-named targets (eyeBlink, browInnerUp, browOuterUp, mouthSmile, jawOpen; cheekSquint and
// eyeSquint where present). A sidecar is a file: use load_face. Reasons for missing regions go to
// `warnings`.
std::vector<FaceRegion> derive_regions(const FaceMesh& mesh, RegionSource source,
                                       std::vector<std::string>* warnings = nullptr);

// How well two versions of one region agree: the share of each one's core (weight >= 0.5) that
// the other contains (at any weight). Both at least 0.8 is what the tests ask of the landmark and
// automatic routes on the ICT head.
struct RegionAgreement {
  double a_core_in_b = 0.0, b_core_in_a = 0.0;
  [[nodiscard]] double worst() const { return a_core_in_b < b_core_in_a ? a_core_in_b : b_core_in_a; }
};
RegionAgreement region_agreement(const FaceRegion& a, const FaceRegion& b);

}  // namespace xf
