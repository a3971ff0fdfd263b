// extreme_face_game — the sample game. Talk to the NPCs at the inn, scare them, amuse them, insult
// them, bring them bad news, and watch them sweat, cry and blush.
//
//   extreme_face_game --headless [--seconds 20] [--seed 1] [--npcs 4] [--script FILE] [--timeline]
//   extreme_face_game [--size WxH] [--frames N] [--screenshot PNG]   (a window; needs a display)
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include "game.hpp"
#include "window.hpp"

namespace {

int usage(const char* why) {
  std::fprintf(stderr,
               "extreme_face_game: %s\n"
               "usage: extreme_face_game [--headless] [--seconds S] [--seed N] [--npcs N] [--script FILE] [--timeline]\n"
               "                         [--size WxH] [--frames N] [--screenshot PNG]   (windowed)\n",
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
      if (a == "--headless") headless = true;
      else if (a == "--timeline") timeline = true;
      else if (a == "--seconds") seconds = std::stod(value("--seconds"));
      else if (a == "--seed") options.seed = std::stoull(value("--seed"));
      else if (a == "--frames") window.max_frames = std::stol(value("--frames"));
      else if (a == "--screenshot") window.screenshot = value("--screenshot");
      else if (a == "--size") {
        const std::string size = value("--size");
        if (std::sscanf(size.c_str(), "%dx%d", &window.width, &window.height) != 2 || window.width < 64 ||
            window.height < 64 || window.width > 8192 || window.height > 8192)
          return usage("--size must be WxH, 64..8192 each");
      } else if (a == "--npcs") options.npc_count = static_cast<std::uint32_t>(std::stoul(value("--npcs")));
      else if (a == "--script") {
        const std::string path = value("--script");
        if (!read_file(path, options.script)) return usage(("cannot read script " + path).c_str());
      } else return usage(("unknown option " + a).c_str());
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
