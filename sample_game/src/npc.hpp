#pragma once
// The sample game's own components and systems: NPCs with a temperament, an appraisal of what the
// player does, and emotions that build and fade. This is gameplay code a studio would write; it
// only writes xf::Emotion, and ExtremeFace does the rest (face, sweat, tears, blush).
#include <array>
#include <cstdint>
#include <string>
#include <tuple>
#include <vector>

#include <components/detail.hpp>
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
};
constexpr auto xf_fields(const Npc*) { return std::tuple{&Npc::name, &Npc::seat, &Npc::temperament, &Npc::skin}; }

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
// Who the camera frames (-1: the whole table): the target of the player's last action other than
// talk. Game state, so the level of detail it decides replays with the game.
struct GameCamera {
  std::int32_t focus_seat = -1;
};
constexpr auto xf_fields(const GameCamera*) { return std::tuple{&GameCamera::focus_seat}; }

// Each NPC's xf::Detail from the camera: near at the regulars' table and for the NPC in focus, far
// for the guests further back (gameplay stage, after the appraisal).
void choose_detail_system(xf::World& world);

// Level of detail is ExtremeFace's (xf::Detail, set from the camera by choose_detail in game.hpp).
// A far NPC's game systems (contagion, breathing) run every xf::far_update_stride-th tick,
// staggered by seat, with dt × that stride; the near ones every tick.
inline bool game_systems_run(const xf::Detail* detail, const Npc& npc, std::uint64_t tick) {
  return !xf::is_far(detail) || (tick + npc.seat) % xf::far_update_stride == 0;
}
inline float game_step(const xf::Detail* detail, float dt) {
  return xf::is_far(detail) ? dt * static_cast<float>(xf::far_update_stride) : dt;
}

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
