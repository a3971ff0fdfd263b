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
  std::uint32_t seat = 0;  // where the NPC sits (0..); see arc_slot and table_of
  Temperament temperament;
  xf::Fitzpatrick skin = xf::Fitzpatrick::III;
  // Level of detail: 0 full (the regulars' table), 1 far (the guests' tables further back: no
  // particle emitters, and the game's contagion and breathing update every 4th tick, 4 ticks at a
  // time, staggered by seat). Fixed at spawn from where the NPC sits, so it is the same for any
  // camera path.
  std::uint8_t lod = 0;
};
constexpr auto xf_fields(const Npc*) {
  return std::tuple{&Npc::name, &Npc::seat, &Npc::temperament, &Npc::skin, &Npc::lod};
}

// "I".."VI".
const char* fitzpatrick_name(xf::Fitzpatrick type);

// Up to 8 NPCs sit on the arc round the regulars' table; with more (up to 64) the rest are guests
// at tables of 8 further back in the room.
inline constexpr std::uint32_t main_table_seats = 8;
inline constexpr std::uint32_t guests_per_table = 8;
inline constexpr std::uint32_t max_npcs = 64;
// 0 for the regulars' table, 1.. for the guests' tables.
std::uint32_t table_of(std::uint32_t seat);
// The place at its table: on the regulars' arc from the player's far left (0) — the four regulars
// in the middle (Ada, Bram, Cleo, Dario from the left), Edda on the far left next to Ada, Finn on
// the far right next to Dario, Greta and Hugo outside them; at a guests' table, round it (0..7).
std::uint32_t arc_slot(std::uint32_t seat, std::uint32_t npc_count);
// How many places apart two seats sit (1 = neighbours; round a guests' table either way), or
// `far_apart` at different tables. Neighbours catch each other's emotions most (contagion.hpp).
inline constexpr std::uint32_t far_apart = 1000;
std::uint32_t places_apart(std::uint32_t a, std::uint32_t b, std::uint32_t npc_count);
// Whether a far NPC's game systems run this tick (and then with dt × lod_stride).
inline constexpr std::uint32_t lod_stride = 4;
inline bool lod_runs(const Npc& npc, std::uint64_t tick) { return npc.lod == 0 || (tick + npc.seat) % lod_stride == 0; }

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
