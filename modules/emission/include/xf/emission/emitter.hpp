#pragma once
// What one FluidEmitter does each tick, without the ECS: its lagged drive and the rate it gives,
// where its sources sit (sweat pores over the pattern's regions, tear sources along the lower lid
// and the inner eye corner), and its sweat bead field's step. Works on the FluidEmitter component
// (and reads Emotion), as xf::facs works on AuPose; the emit stage (systems/fluid) runs it per
// emitter and turns what it hands over into particles with the world's RNG.
#include <cstdint>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include <components/detail.hpp>
#include <components/emotion.hpp>
#include <components/fluid_emitter.hpp>
#include <xf/assets/face_mesh.hpp>
#include <xf/beads/bead_field.hpp>
#include <xf/math/rng.hpp>

namespace xf::emission {

inline constexpr float bead_reach = 0.003f;          // m: beads further apart at rest never touch
inline constexpr float bead_evaporation_s = 300.0f;  // s, e-folding time of a bead drying on warm skin
// Particles a bead is handed over as once it holds their volume: 3 µL, a bead 2.7 mm across, runs
// at once as one drop (a single particle's pinning outweighs gravity; three together do not).
inline constexpr std::uint32_t bead_run_particles = 3;

// Sweat in bead mode: a bead field that hands beads over to the SPH.
bool bead_mode(const FluidEmitter& em);

// Whether the emitter's sources must be sampled (first use, or state that no longer fits).
bool needs_sources(const FluidEmitter& em);

// The emitter's pores (sweat) or lacrimal sources (tears), sampled on `positions` with `rng`; in bead
// mode each pore gets an empty bead and its neighbours within bead_reach. False: no skin to sample.
bool sample_sources(const FaceMesh& mesh, const std::vector<glm::vec3>& positions, FluidEmitter& em, Pcg32& rng);

// The lagged arousal's step (first-order, rise and fall times of their own) towards what `emotion`
// (or the manual drive) asks, and the emission rate (µL/s) it gives.
double step_drive(FluidEmitter& em, const Emotion* emotion, float dt);

// One tick of a bead-mode emitter's field (touches only `em`, draws no random numbers): the
// secretion feeds the pores' beads; a bead big enough to run (bead_run_particles particles' volume)
// is handed over, in `out`. A far character's beads hand nothing over and step every
// far_update_stride ticks (`due`), the secretion of the ticks between kept in `owed` (µL), so no
// volume is lost. False: nothing to do (nothing secreted yet, nothing to dry).
bool step_bead_field(FluidEmitter& em, double rate_ul, float dt, float particle_volume, bool far, bool due,
                     std::vector<beads::Handover>& out);

// A drop on the skin as the emit stage found it: the triangle and barycentric it sits on, its
// velocity (relative to the skin) and its cap radius.
struct SkinDrop {
  std::uint32_t triangle = 0;
  glm::vec2 barycentric{0.0f};
  glm::vec3 velocity{0.0f};
  float radius = 0.0f;
};

// A bead-mode emitter's beads that touch `drops` coalesce into them (beads::sweep, at rest): a
// running drop takes up the beads in its path. The volume taken is kept in `em.swept` (µL) and, for
// each whole particle's volume, `joins` names the drop (index into `drops`) that completed it: the
// emit stage adds a particle to the drop there. Touches only `em`, draws no random numbers.
void sweep_beads(FluidEmitter& em, const FaceMesh& mesh, std::span<const SkinDrop> drops, float particle_volume,
                 std::vector<std::uint32_t>& joins);

}  // namespace xf::emission
