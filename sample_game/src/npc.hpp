#pragma once
// The sample game's own components and systems: NPCs with a temperament, an appraisal of what the
// player does, and emotions that build and fade. This is gameplay code a studio would write; it
// only writes xf::Emotion, and ExtremeFace does the rest (face, sweat, tears, blush).
#include <array>
#include <cstdint>
#include <string>
#include <tuple>
#include <vector>

#include <components/emotion.hpp>
#include <components/skin_tone.hpp>
#include <xf/ecs/schedule.hpp>
#include <xf/ecs/world.hpp>

namespace game {

// How strongly this NPC reacts to each kind of provocation (0..1 each).
struct Temperament {
  float fearfulness = 0.5f;
  float humour = 0.5f;
  float sensitivity = 0.5f;
  float temper = 0.5f;
};
constexpr auto xf_fields(const Temperament*) {
  return std::tuple{&Temperament::fearfulness, &Temperament::humour, &Temperament::sensitivity, &Temperament::temper};
}

struct Npc {
  std::string name;
  std::uint32_t seat = 0;  // where the NPC sits at the table (0..); see arc_slot
  Temperament temperament;
  xf::Fitzpatrick skin = xf::Fitzpatrick::III;
};
constexpr auto xf_fields(const Npc*) { return std::tuple{&Npc::name, &Npc::seat, &Npc::temperament, &Npc::skin}; }

// "I".."VI".
const char* fitzpatrick_name(xf::Fitzpatrick type);

// The place on the arc round the table (0 = the player's far left) of each seat when `npc_count`
// NPCs sit there: the four regulars in the middle (Ada, Bram, Cleo, Dario from the left), Edda on
// the far left next to Ada, Finn on the far right next to Dario, Greta and Hugo outside them.
// Neighbours on the arc catch each other's emotions most (contagion.hpp).
std::uint32_t arc_slot(std::uint32_t seat, std::uint32_t npc_count);

enum class PlayerAction : std::uint8_t { talk, scare, amuse, insult, bad_news, comfort };
const char* action_name(PlayerAction a);
bool parse_action(const std::string& text, PlayerAction& out);

// One thing the player does to one NPC, due at a tick.
struct PlayerEvent {
  std::uint64_t tick = 0;
  std::uint32_t npc_seat = 0;
  PlayerAction action = PlayerAction::talk;
  float strength = 1.0f;
};
constexpr auto xf_fields(const PlayerEvent*) {
  return std::tuple{&PlayerEvent::tick, &PlayerEvent::npc_seat, &PlayerEvent::action, &PlayerEvent::strength};
}

// What the player has done and not yet been appraised (a state resource: part of the hash).
struct PlayerEvents {
  std::vector<PlayerEvent> pending;  // kept sorted by tick (stable for equal ticks)
  std::uint64_t handled = 0;
};
constexpr auto xf_fields(const PlayerEvents*) { return std::tuple{&PlayerEvents::pending, &PlayerEvents::handled}; }

// How fast each felt emotion fades back to calm once nothing feeds it (seconds, exponential time
// constant). Sadness lingers longest, fear and surprise go fastest.
struct EmotionDecay {
  std::array<float, xf::emotion_count> time_constant_s{12.0f, 8.0f, 10.0f, 25.0f, 2.0f, 8.0f, 8.0f, 6.0f};
};
constexpr auto xf_fields(const EmotionDecay*) { return std::tuple{&EmotionDecay::time_constant_s}; }

// Queue an action (gameplay/UI side). Events for the same tick keep the order they were queued in.
void queue_action(xf::World& world, PlayerEvent event);

// Registers the game's components/resources and adds, in this order, npc_appraisal_system,
// contagion_system (contagion.hpp) and breathing_system (breathing.hpp) to the gameplay stage.
void install_game(xf::World& world, xf::Schedule& schedule);

// Gameplay stage: appraise due player events into each NPC's Emotion, then let emotions fade.
void npc_appraisal_system(xf::World& world);

// The emotion impulse one action gives one NPC (pure: used by the system and the tests).
std::array<float, xf::emotion_count> appraise(PlayerAction action, float strength, const Temperament& t);

}  // namespace game
