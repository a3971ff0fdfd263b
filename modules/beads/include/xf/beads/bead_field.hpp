#pragma once
// The sweat bead field: one bead per pore, each a volume of sweat sitting on the skin as a
// spherical cap. Pores secrete at their own gland's rate; neighbouring beads that touch coalesce
// into the larger one; a bead that outgrows the hand-over volume is handed over to the SPH as
// particles (its volume leaves the field); drops on the skin sweep up the beads they touch. Small
// beads (0.2–2.7 mm) stay here, where they cost a float each, and the running drops are the SPH's.
// See docs/design.md, "Sweat beads".
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include <glm/glm.hpp>

namespace xf::beads {

// Sweat and tears sit on skin as spherical caps with this contact angle: water on skin measures
// 60–100° by site and sebum (Elkhyat et al. 2004, "Influence of the hydrophobic and hydrophilic
// characteristics of sliding and slipping surfaces"; Mavon et al. 1997: ~75° on the forehead).
// Kept as its cosine, cos 70°, so no compiler's cos() can change a bit of the state.
inline constexpr float contact_angle_cos = 0.34202014f;

// The sphere a cap of some volume is part of: its radius, how far its centre lies below the skin
// (the cap is the part above), and the radius of the cap's footprint on the skin.
struct Cap {
  float sphere_radius = 0.0f;
  float centre_below_skin = 0.0f;
  float base_radius = 0.0f;
};
// The cap of `volume` (m³) at that contact angle; all zero for a volume ≤ 0 or NaN.
Cap cap_of(float volume_m3);

// The footprint radius (m) of a bead of `volume` (m³): two beads touch when theirs sum past their distance.
float cap_radius(float volume_m3);

// Each pore's gland output (relative; 0.25 to 4.75), fixed per pore index: sweat glands differ,
// and the few fast ones are where the first drops run. Deterministic, no RNG state.
float gland_weight(std::uint32_t pore);

// Pairs (a < b) of pores closer than `reach` (m) at rest, sorted: the beads that can coalesce.
std::vector<std::array<std::uint32_t, 2>> neighbour_pairs(std::span<const glm::vec3> pores, float reach);
// Each pair's distance (m) at rest, in the pairs' order.
std::vector<float> pair_distances(std::span<const glm::vec3> pores,
                                  std::span<const std::array<std::uint32_t, 2>> pairs);

struct Handover {
  std::uint32_t pore = 0;
};

struct StepResult {
  double evaporated = 0.0;   // m³
  std::uint32_t merges = 0;  // beads that coalesced into a neighbour
};

// One tick of the field. Every bead first keeps `kept_fraction` of its volume (the rest
// evaporates; 1 keeps all). `secreted` (m³) is shared among the pores by gland weight; touching
// beads (cap radii summing past their distance) coalesce into the larger one (ties: the lower
// index; `distances` are the pairs' rest distances); then every bead holding at least `handover_volume` gives that
// volume up as one particle (at most 4 per bead and tick), appended to `out` in pore order. `volumes` and the result
// stay finite and non-negative; volume is conserved: before + secreted = after + handovers × handover_volume + the
// evaporated volume.
StepResult step(std::span<float> volumes, std::span<const std::array<std::uint32_t, 2>> pairs,
                std::span<const float> distances, double secreted, float handover_volume, float kept_fraction,
                std::vector<Handover>& out);

double total_volume(std::span<const float> volumes);

// A drop on the skin (a particle the field handed over, or any on the same skin), for sweeping:
// where it sits in the rest pose and the radius of its cap.
struct Drop {
  glm::vec3 rest_position{0.0f};
  float radius = 0.0f;
};

// Beads a drop touches coalesce into it, as a running drop takes up the beads in its path and
// leaves wet skin without beads behind it (found on xf::fluid's neighbour grid). A bead whose cap
// reaches a drop's (radii summing past their rest distance) gives its whole volume to the first
// such drop in `drops`' order; `taken[k]` (m³, zeroed first, sized as `drops`) is what drop k took.
// `pores` are the beads' rest positions.
// Returns the beads swept. Volume is conserved: the field's loss is the sum of `taken`.
std::uint32_t sweep(std::span<float> volumes, std::span<const glm::vec3> pores, std::span<const Drop> drops,
                    std::span<float> taken);

}  // namespace xf::beads
