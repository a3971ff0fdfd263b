// extreme_face_game — the sample game. Talk to the NPCs at the inn, scare them, amuse them, insult
// them, bring them bad news, and watch them sweat, cry and blush.
//
//   extreme_face_game --headless [--seconds 20] [--seed 1] [--npcs 6] [--script FILE] [--timeline]
//   extreme_face_game --playthrough DIR [--size 640x360] [--fps 8] [--beats 1,3.5,...] [--ids] [--no-video]
//                                         (pictures of the evening; no display needed)
//   extreme_face_game [--size WxH] [--frames N] [--screenshot PNG]   (a window; needs a display)
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include <algorithm>
#include <chrono>
#include <filesystem>

#include "game.hpp"
#include "playthrough.hpp"
#include "window.hpp"

namespace {

int usage(const char* why) {
  std::fprintf(
      stderr,
      "extreme_face_game: %s\n"
      "usage: extreme_face_game [--headless] [--seconds S] [--seed N] [--npcs N] [--script FILE] [--timeline]\n"
      "       extreme_face_game --playthrough DIR [--size WxH] [--fps F] [--beats T1,T2,...] [--ids] [--no-video]\n"
      "                         [--seconds S] [--seed N] [--npcs N] [--script FILE]\n"
      "       extreme_face_game [--size WxH] [--frames N] [--screenshot PNG]   (windowed)\n",
      why);
  return 2;
}

bool read_file(const std::string& path, std::string& out) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::ostringstream s;
  s << in.rdbuf();
  out = s.str();
  return out.size() < (1u << 20);  // a script is small; refuse anything huge
}

}  // namespace

int main(int argc, char** argv) {
  game::GameOptions options;
  bool headless = false, timeline = false;
  game::WindowOptions window;
  game::PlaythroughOptions play;
  bool playthrough = false, size_given = false;
  double seconds = 20.0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&](const char* name) -> const char* {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "extreme_face_game: %s needs a value\n", name);
        std::exit(2);
      }
      return argv[++i];
    };
    try {
      if (a == "--headless")
        headless = true;
      else if (a == "--timeline")
        timeline = true;
      else if (a == "--playthrough") {
        playthrough = true;
        play.out_dir = value("--playthrough");
      } else if (a == "--fps") {
        play.video_fps = std::stod(value("--fps"));
        if (!(play.video_fps >= 0.0 && play.video_fps <= 60.0)) return usage("--fps must be 0..60");
      } else if (a == "--no-video")
        play.encode_mp4 = false;
      else if (a == "--ids")
        play.ids = true;
      else if (a == "--beats") {
        play.beats.clear();
        std::stringstream list(value("--beats"));
        std::string item;
        while (std::getline(list, item, ',')) play.beats.push_back(std::stod(item));
      } else if (a == "--seconds")
        seconds = std::stod(value("--seconds"));
      else if (a == "--seed")
        options.seed = std::stoull(value("--seed"));
      else if (a == "--frames")
        window.max_frames = std::stol(value("--frames"));
      else if (a == "--screenshot")
        window.screenshot = value("--screenshot");
      else if (a == "--size") {
        const std::string size = value("--size");
        if (std::sscanf(size.c_str(), "%dx%d", &window.width, &window.height) != 2 || window.width < 64 ||
            window.height < 64 || window.width > 8192 || window.height > 8192)
          return usage("--size must be WxH, 64..8192 each");
        size_given = true;
      } else if (a == "--npcs")
        options.npc_count = static_cast<std::uint32_t>(std::stoul(value("--npcs")));
      else if (a == "--script") {
        const std::string path = value("--script");
        if (!read_file(path, options.script)) return usage(("cannot read script " + path).c_str());
      } else
        return usage(("unknown option " + a).c_str());
    } catch (const std::exception&) {
      return usage(("bad value for " + a).c_str());
    }
  }
  if (!(seconds >= 0.0 && seconds <= 3600.0)) return usage("--seconds must be 0..3600");
  if (window.max_frames < 0) return usage("--frames must be >= 0");
  std::string error;
  auto session = game::create_session(options, error);
  if (!session) {
    std::fprintf(stderr, "extreme_face_game: %s\n", error.c_str());
    return 1;
  }
  for (const auto& w : session->warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
  if (playthrough) {
    play.seconds = seconds;
    if (size_given) {
      play.width = window.width;
      play.height = window.height;
    }
    game::PlaythroughReport report;
    if (!game::play_evening(*session, play, report, error)) {
      std::fprintf(stderr, "extreme_face_game: %s\n", error.c_str());
      return 1;
    }
    std::fputs(game::report_json(*session).c_str(), stdout);
    const auto abs = [](const std::filesystem::path& p) {
      return std::filesystem::absolute(p).lexically_normal().string();
    };
    std::printf("\nThe evening in pictures (%s, %s):\n", report.backend.c_str(), report.gl_renderer.c_str());
    std::printf("  contact sheet   %s\n", abs(report.contact_sheet).c_str());
    if (!report.beats.empty())
      std::printf(
          "  beat frames     %s/beat_NN_focus.png (%zu beats: the NPC in focus at the table, with the HUD),\n"
          "                  beat_NN_detail.png (the body up close), beat_NN_table.png (the whole table), tiles/ "
          "(close-ups)\n",
          abs(play.out_dir).c_str(), report.beats.size());
    if (!report.video.empty())
      std::printf("  video           %s\n", abs(report.video).c_str());
    else if (!report.video_note.empty())
      std::printf("  video           none: %s\n", report.video_note.c_str());
    std::printf("  summary         %s\n", abs(report.summary).c_str());
    const auto per = [](const game::PlaythroughReport::Kind& k) {
      return k.frames > 0 ? 1000.0 * k.seconds / k.frames : 0.0;
    };
    std::printf(
        "  rendered %d frames in %.1f s: %d beat frames %dx%d %dx MSAA at %.0f ms, %d close-ups %dx%d at %.0f ms, %d "
        "video "
        "frames %dx%d %s at %.0f ms (HUD and readback included)\n",
        report.frames_rendered, report.render_seconds, report.beat_frames.frames, play.width, play.height, play.msaa,
        per(report.beat_frames), report.closeups.frames, std::max(play.width / 2, 16), std::max(play.height / 2, 16),
        per(report.closeups), report.video_frames.frames, play.width, play.height,
        play.video_msaa > 1 ? "with MSAA" : "no MSAA", per(report.video_frames));
    std::printf("  simulation %.1f s; playthrough wall %.1f s\n", report.simulate_seconds, report.wall_seconds);
    return 0;
  }
  if (!headless) {
    const int rc = game::run_window(*session, window);
    std::fputs(game::report_json(*session).c_str(), stdout);
    return rc;
  }
  if (timeline) {
    for (double t = 0.0; t < seconds; t += 1.0) {
      game::advance(*session, std::min(1.0, seconds - t));
      std::fputs(game::report_json(*session).c_str(), stderr);
    }
  } else {
    game::advance(*session, seconds);
  }
  std::fputs(game::report_json(*session).c_str(), stdout);
  return 0;
}
