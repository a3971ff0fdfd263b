#pragma once
// Emotions that spread round the table: each NPC appraises the others a little every tick. What
// one shows, the neighbours catch, each by their own temperament (docs/game.md):
//
//   fear is contagious           fear      ← others' fear,        × the catcher's fearfulness
//   laughter is contagious       happiness ← others' laughter,    × humour
//   a crying friend saddens      sadness   ← others' crying,      × sensitivity (the tender one)
//   an angry outburst frightens  fear      ← others' anger,       × fearfulness (the jumpy one)
//
// Each channel pulls the catcher's emotion up towards gain × temperament × the source's emotion
// (never past it; contagion only adds, the appraisal's fading takes it away again) at `rate` per
// second, weighted by how close the two sit (next to each other 1, two seats apart 0.5, further
// 0.25). All deltas are computed from the tick's starting emotions, so the order NPCs are visited
// in does not matter. Channels only fire over a threshold of the source (an outburst, a sob).
#include <array>
#include <tuple>

#include <xf/ecs/world.hpp>

namespace game {

struct ContagionChannel {
  float threshold = 0.3f;  // the source's emotion must exceed this to be caught
  float gain = 0.7f;       // target = gain × temperament trait × source emotion
  float rate = 0.3f;       // 1/s: how fast the catcher's emotion approaches the target
};
constexpr auto xf_fields(const ContagionChannel*) {
  return std::tuple{&ContagionChannel::threshold, &ContagionChannel::gain, &ContagionChannel::rate};
}

// A state resource ("game.contagion"): in the hash, tunable at run time.
struct Contagion {
  bool enabled = true;
  ContagionChannel fear{0.3f, 0.7f, 0.35f};                   // fear → fear, by fearfulness
  ContagionChannel laughter{0.45f, 0.6f, 0.3f};               // happiness → happiness, by humour
  ContagionChannel crying{0.5f, 0.8f, 0.25f};                 // sadness (tears) → sadness, by sensitivity
  ContagionChannel outburst{0.5f, 0.75f, 0.5f};               // anger → fear, by fearfulness
  std::array<float, 3> neighbour_weights{1.0f, 0.5f, 0.25f};  // one seat apart, two, further
};
constexpr auto xf_fields(const Contagion*) {
  return std::tuple{&Contagion::enabled, &Contagion::fear,     &Contagion::laughter,
                    &Contagion::crying,  &Contagion::outburst, &Contagion::neighbour_weights};
}

void install_contagion(xf::World& world);
// Gameplay stage, after the appraisal of the player's actions.
void contagion_system(xf::World& world);

}  // namespace game
