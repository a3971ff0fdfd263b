#pragma once
// A game session: the world, its schedule, the NPCs at the inn, and the conversation being played.
// Used by the game executable (headless and windowed) and by the integration tests.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <xf/plugin/extreme_face.hpp>
#include <xf/render/face_frame.hpp>

#include "conversation.hpp"
#include "npc.hpp"

namespace game {

struct GameOptions {
  std::uint64_t seed = 1;
  std::uint32_t ticks_per_second = 60;
  std::uint32_t npc_count = 6;  // 1..64: the roster (game.cpp) in order, guests beyond 8 at tables further back
  std::filesystem::path head =
      std::filesystem::path(XF_GAME_ASSETS_DIR) / "ict-facekit" / "ICTFaceModel_57targets_sparse.glb";
  std::string script = std::string(default_script());
};

struct GameSession {
  xf::World world;
  xf::Schedule schedule;
  std::vector<xf::Entity> npcs;  // by seat
  xf::FaceMeshId mesh = xf::invalid_face_mesh;
  xf::render::FaceFrame head_frame;          // where the head's face parts are, at rest (face space)
  glm::vec3 head_min{0.0f}, head_max{0.0f};  // the head mesh's bounding box at rest (face space)
  std::vector<std::string> warnings;
  std::vector<ScriptedAction> script;  // the conversation being played (for captions)
};

// Builds the session; on failure returns null and says why in `error` (bad script line, head that
// will not load, ...).
std::unique_ptr<GameSession> create_session(const GameOptions& options, std::string& error);

// Runs whole fixed ticks for `seconds` of game time (frames of one tick each).
void advance(GameSession& session, double seconds);

// What a player would notice on one NPC's body, gathered from ExtremeFace's components.
struct BodySigns {
  std::uint32_t sweat_drops = 0, tear_drops = 0;    // particles on (or falling from) this face
  std::uint32_t sweat_beads = 0;                    // beads on the skin over 0.2 mm across, not yet running
  std::uint32_t running = 0, falling = 0;           // of those: sliding on the skin, falling free
  std::uint32_t wet_vertices = 0;                   // skin vertices wetter than 0.05
  glm::vec3 cheek_srgb{0.0f}, forehead_srgb{0.0f};  // mean skin colour, sRGB 0-255
};
BodySigns body_signs(const xf::World& world, xf::Entity npc);

// One JSON document: tick, time, state hash, and per NPC what they feel and what their body does.
std::string report_json(const GameSession& session);

}  // namespace game
