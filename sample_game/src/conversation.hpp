#pragma once
// Scripted conversations: what the player does, when, to whom. The headless game and the tests
// play one back; the interactive game queues the same actions from the keyboard.
//
// Script format, one action per line ('#' starts a comment):
//   <seconds> <seat> <talk|scare|amuse|insult|bad_news|comfort> [strength 0..2]
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "npc.hpp"

namespace game {

struct ScriptedAction {
  double at_s = 0.0;
  std::uint32_t seat = 0;
  PlayerAction action = PlayerAction::talk;
  float strength = 1.0f;
};

struct ScriptError {
  std::size_t line = 0;
  std::string message;
};

// Parses a script; on the first bad line returns false and fills `error` (line number, why).
bool parse_script(std::string_view text, std::vector<ScriptedAction>& out, ScriptError& error);

// The built-in evening: four NPCs — one scared until sweating, one amused until crying with
// laughter, one insulted until flushed with anger, one given bad news until in tears.
std::string_view default_script();

// Queues every action at its tick for the given tick length.
void queue_script(xf::World& world, const std::vector<ScriptedAction>& script, std::int64_t tick_ns);

}  // namespace game
