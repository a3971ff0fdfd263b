#include "contagion.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include <components/emotion.hpp>
#include <xf/ecs/clock.hpp>

#include "npc.hpp"

namespace game {

void install_contagion(xf::World& world) {
  world.set_resource<Contagion>("game.contagion", {}, xf::Persistence::state);
}

void contagion_system(xf::World& world) {
  const auto& c = world.resource<Contagion>();
  if (!c.enabled) return;
  const float dt = xf::clock(world).dt();
  const std::uint64_t tick = xf::clock(world).tick;
  struct Seated {
    std::uint32_t seat;
    bool runs;   // level of detail: a far NPC catches emotions every far_update_stride ticks ...
    float step;  // ... for that many ticks at a time
    Temperament t;
    xf::Emotion before;
    xf::Emotion* now;
  };
  std::vector<Seated> table;
  std::uint32_t count = 0;
  world.view<const Npc, xf::Emotion>().each([&](const Npc&, xf::Emotion&) { ++count; });
  const bool details = world.is_registered<xf::Detail>();
  world.view<const Npc, xf::Emotion>().each([&](xf::Entity id, const Npc& npc, xf::Emotion& e) {
    const xf::Detail* detail = details ? world.try_get<xf::Detail>(id) : nullptr;
    table.push_back({npc.seat, game_systems_run(detail, npc, tick), game_step(detail, dt), npc.temperament, e, &e});
  });
  const auto v = [](const xf::Emotion& e, xf::EmotionKind k) {
    return std::isfinite(e[k]) ? std::clamp(e[k], 0.0f, 1.0f) : 0.0f;
  };
  // Pull `value` up towards `target` at `rate` for dt (exact for a held target); never down.
  const auto pull = [](float value, float target, float rate, float step) {
    if (!(target > value) || !(rate > 0.0f)) return value;
    return target + (value - target) * std::exp(-rate * step);
  };
  for (Seated& catcher : table) {
    if (!catcher.runs) continue;
    // The strongest pull of each channel over the others at the table, weighted by distance.
    float fear_target = 0.0f, joy_target = 0.0f, sad_target = 0.0f, fright_target = 0.0f;
    float fear_rate = 0.0f, joy_rate = 0.0f, sad_rate = 0.0f, fright_rate = 0.0f;
    for (const Seated& source : table) {
      if (&source == &catcher) continue;
      const std::uint32_t apart = places_apart(catcher.seat, source.seat, count);
      if (apart == 0 || apart >= far_apart) continue;  // only at the same table
      const float w = c.neighbour_weights[std::min<std::uint32_t>(apart, 3u) - 1u];
      const auto channel = [&](const ContagionChannel& ch, float src, float trait, float& target, float& rate) {
        if (!(src > ch.threshold)) return;
        const float t = std::min(src, ch.gain * std::clamp(trait, 0.0f, 1.0f) * src);
        if (t * w > target) target = t * w;
        rate = std::max(rate, ch.rate * w);
      };
      channel(c.fear, v(source.before, xf::EmotionKind::fear), catcher.t.fearfulness, fear_target, fear_rate);
      channel(c.laughter, v(source.before, xf::EmotionKind::happiness), catcher.t.humour, joy_target, joy_rate);
      channel(c.crying, v(source.before, xf::EmotionKind::sadness), catcher.t.sensitivity, sad_target, sad_rate);
      channel(c.outburst, v(source.before, xf::EmotionKind::anger), catcher.t.fearfulness, fright_target, fright_rate);
    }
    const float step = catcher.step;
    xf::Emotion& e = *catcher.now;
    auto& fear = e[xf::EmotionKind::fear];
    fear = pull(pull(fear, fear_target, fear_rate, step), fright_target, fright_rate, step);
    auto& joy = e[xf::EmotionKind::happiness];
    joy = pull(joy, joy_target, joy_rate, step);
    auto& sad = e[xf::EmotionKind::sadness];
    sad = pull(sad, sad_target, sad_rate, step);
  }
}

}  // namespace game
