#pragma once
// The windowed game: the inn in a GLFW window, NPCs side by side, a Dear ImGui panel, the keyboard.
#include <filesystem>
#include <optional>

#include "game.hpp"

namespace game {

struct WindowOptions {
  int width = 1280, height = 720;
  long max_frames = 0;                              // > 0: stop after this many frames (tests, screenshots)
  std::optional<std::filesystem::path> screenshot;  // written after the last frame
};

// Runs until the window closes (or max_frames). Returns the process exit code; without a display
// it prints why and returns 1.
int run_window(GameSession& session, const WindowOptions& options);

}  // namespace game
