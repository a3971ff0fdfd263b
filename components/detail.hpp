#pragma once
// Detail: how much of ExtremeFace one character gets, chosen by the game (from its camera: distance
// or size on screen) before the fixed tick's stages read it. Near characters get everything. Far
// ones, for a crowd:
//  - their skin deforms and is re-coloured every far_update_stride ticks (staggered by entity), while
//    their action units, blood, eyes and emitters still step every tick;
//  - their sweat stays in the bead field (beads outgrowing a particle keep their volume instead of
//    handing it to the SPH) and their tears stay in the tear film; drops already running finish;
//  - the renderer draws their sweat as the texture sweat (the far look).
// Switching either way creates and removes nothing, so the fluid volume is the same on both sides
// of a switch. Detail is state (hashed, snapshotted): a replay of the same camera path gives the
// same bits, for any thread count.
#include <cstdint>
#include <tuple>

#include <xf/ecs/entity.hpp>

namespace xf {

enum class DetailLevel : std::uint8_t { near, far };

struct Detail {
  DetailLevel level = DetailLevel::near;
};
constexpr auto xf_fields(const Detail*) { return std::tuple{&Detail::level}; }

inline constexpr std::uint32_t far_update_stride = 4;

// Whether a character's per-vertex work (deformation, skin colour) runs this tick: every tick near
// (or without a Detail), every far_update_stride-th tick far, staggered by entity index so a crowd's
// far faces spread over the ticks.
inline bool full_update_due(const Detail* detail, Entity character, std::uint64_t tick) {
  return detail == nullptr || detail->level == DetailLevel::near || (tick + character.index) % far_update_stride == 0;
}

inline bool is_far(const Detail* detail) { return detail != nullptr && detail->level == DetailLevel::far; }

}  // namespace xf
