#pragma once
// The expression pipeline without the ECS: Emotion + hand-set AUs -> AU targets -> envelopes ->
// blink -> rules -> final AU intensities (step_pose), and AU intensities -> morph weights ->
// deformed positions and normals (pose_face). systems/expression runs these per entity per tick;
// the `xf pose` tool runs them on one face.
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <components/au_pose.hpp>
#include <components/emotion.hpp>
#include <components/face.hpp>
#include <xf/assets/face_mesh.hpp>
#include <xf/math/rng.hpp>

#include "xf/facs/catalogue.hpp"
#include "xf/facs/deform.hpp"
#include "xf/facs/presets.hpp"
#include "xf/facs/rig.hpp"
#include "xf/facs/rules.hpp"

namespace xf::facs {

// Everything the expression stage reads that is data, not state: presets, rules, the rig table and
// per-asset overrides (by FaceMesh::name). A game edits it (world.resource<FacsLibrary>()) to load
// its own presets or rules, before the first tick that uses them.
struct FacsLibrary {
  PresetLibrary presets = builtin_presets();
  RuleSet rules = builtin_rules();
  RigMapTable rig_table = builtin_arkit_map();
  std::map<std::string, RigOverride> rig_overrides;  // FaceMesh::name -> override
  // Bumped by a game after editing rig_table or rig_overrides, so cached rig mappings rebuild.
  std::uint64_t rig_revision = 0;
};

// Hand-set AUs ("12R" at 0.8). Side both sets both slots. Throws FacsError for a bad code or value.
void set_au(AuPose& pose, std::string_view code, float intensity);
void set_au(AuPose& pose, std::size_t au, Side side, float intensity);
void clear_au(AuPose& pose, std::size_t au, Side side = Side::both);
void clear_manual(AuPose& pose);

// Intensity of an AU slot pair (the larger side), for tools and tests.
float au_intensity(const AuPose& pose, std::size_t au, Side side = Side::both);

// The AU targets this pose asks for at the moment (emotion preset blend, hand-set AUs, target
// rules). Throws FacsError when pose.family names no loaded family.
void pose_targets(const FacsLibrary& lib, const AuPose& pose, const Emotion* emotion,
                  std::array<float, au_slot_count>& targets);

// One fixed tick from t0_ns to t1_ns: targets (re)start envelope segments at t0, values are the
// envelopes at t1, plus the autonomic blink (drawn from `rng`), then the output rules.
void step_pose(const FacsLibrary& lib, AuPose& pose, const Emotion* emotion, std::int64_t t0_ns, std::int64_t t1_ns,
               Pcg32& rng);

// The rig of one mesh: AU->morph mapping and deformation precomputation.
struct FaceRig {
  RigMapping mapping;
  DeformCache deform;
  static FaceRig build(const FaceMesh& mesh, const FacsLibrary& lib);
};

// Writes face.morph_weights from the pose and, where weights changed (or `full`), positions and
// normals. Returns true when positions changed. Face arrays of the wrong size are reset from the
// mesh first. previous_positions is the caller's business (the system keeps it at tick start).
bool pose_face(const FaceMesh& mesh, const FaceRig& rig, DeformState& state,
               const std::array<float, au_slot_count>& intensity, Face& face, bool full);

}  // namespace xf::facs
