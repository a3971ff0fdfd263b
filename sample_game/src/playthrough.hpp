#pragma once
// The headless playthrough: plays the scripted evening with the renderer on and writes what a
// player would have seen — at each beat a frame of the NPC in focus (with the others at the table
// and the HUD), a close-up of every NPC, a contact sheet (rows = NPCs, columns = beats, each tile
// captioned with the time, the player's last action on that NPC and their leading emotion), the
// JSON summary, and an MP4 of the evening when ffmpeg is on PATH. No display needed: EGL on Mesa's
// surfaceless platform, else a hidden GLFW window where a display exists.
#include <filesystem>
#include <string>
#include <vector>

#include "game.hpp"

namespace game {

struct PlaythroughOptions {
  std::filesystem::path out_dir = "playthrough";
  int width = 640, height = 360, msaa = 4;  // beat frames; the close-ups are half the size, same MSAA
  int video_msaa = 0;                       // video frames (llvmpipe shades every sample: 4× costs ~4×)
  double seconds = 20.0;                    // how long the evening runs
  // Seconds: the calm before, then just after each provocation worth seeing (the script's).
  std::vector<double> beats = {1.0, 3.2, 5.2, 7.2, 10.5, 12.5, 15.5, 20.0};
  double video_fps = 3.0;  // 0: no video frames
  bool encode_mp4 = true;  // when ffmpeg is on PATH
  bool ids = false;        // also write ids_*.png of the focus frames
};

struct BeatRecord {
  double at_s = 0.0;
  int focus_seat = -1;                // -1: the table shot
  std::string focus_frame;            // path, relative to out_dir
  std::string table_frame;            // the whole table (first and last beats), else empty
  std::string detail_frame;           // the focus NPC's sweat, tears or face up close, else empty
  std::vector<std::string> tiles;     // per seat, relative to out_dir
  std::vector<std::string> captions;  // per seat
};

struct PlaythroughReport {
  std::vector<BeatRecord> beats;
  std::filesystem::path contact_sheet, summary, video;  // video empty when none was made
  std::string video_note;                               // why there is no video
  std::string gl_renderer, backend;
  struct Kind {
    int frames = 0;
    double seconds = 0.0;
  };
  Kind beat_frames, closeups, video_frames;  // by kind (the contact sheet is in render_seconds only)
  int frames_rendered = 0;
  double render_seconds = 0.0;  // renderer + HUD + readback, all frames
  double simulate_seconds = 0.0;
  double wall_seconds = 0.0;
};

// Runs the session's script for `seconds`, writing into out_dir. False with `error` on failure
// (no GL context possible, a file that cannot be written).
bool play_evening(GameSession& session, const PlaythroughOptions& options, PlaythroughReport& report,
                  std::string& error);

// Where ffmpeg is on PATH (empty if not).
std::filesystem::path find_on_path(const std::string& program);

}  // namespace game
