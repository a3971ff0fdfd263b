#include "conversation.hpp"

#include <charconv>
#include <cmath>
#include <sstream>

namespace game {

namespace {
// A whole-token finite number in [lo, hi].
template <class T>
bool parse_number(const std::string& text, double lo, double hi, T& out) {
  try {
    std::size_t used = 0;
    const double v = std::stod(text, &used);
    if (used != text.size() || !std::isfinite(v) || v < lo || v > hi) return false;
    out = static_cast<T>(v);
    return true;
  } catch (const std::exception&) {
    return false;
  }
}
}  // namespace

bool parse_script(std::string_view text, std::vector<ScriptedAction>& out, ScriptError& error) {
  std::size_t line_no = 0;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    const std::size_t end = std::min(text.find('\n', pos), text.size());
    std::string line(text.substr(pos, end - pos));
    pos = end + 1;
    ++line_no;
    if (const auto hash = line.find('#'); hash != std::string::npos) line.resize(hash);
    std::istringstream in(line);
    std::string at, seat, action, strength;
    if (!(in >> at)) {
      if (end >= text.size()) break;
      continue;  // blank line
    }
    auto fail = [&](std::string why) {
      error = ScriptError{line_no, std::move(why)};
      return false;
    };
    if (!(in >> seat >> action)) return fail("expected '<seconds> <seat> <action> [strength]'");
    ScriptedAction a;
    if (!parse_number(at, 0.0, 86400.0, a.at_s))
      return fail("time '" + at + "' is not a number of seconds in 0..86400");
    const auto [p, ec] = std::from_chars(seat.data(), seat.data() + seat.size(), a.seat);
    if (ec != std::errc{} || p != seat.data() + seat.size() || a.seat > 64)
      return fail("seat '" + seat + "' is not an NPC seat number (0..64)");
    if (!parse_action(action, a.action))
      return fail("unknown action '" + action + "' (talk, scare, amuse, insult, bad_news, comfort)");
    if (in >> strength && !parse_number(strength, 0.0, 2.0, a.strength))
      return fail("strength '" + strength + "' is not a number in 0..2");
    std::string extra;
    if (in >> extra) return fail("unexpected '" + extra + "' after the action");
    out.push_back(a);
    if (end >= text.size()) break;
  }
  return true;
}

std::string_view default_script() {
  return R"(# The evening at the inn. Seats: 0 Ada (jumpy), 1 Bram (loves a joke), 2 Cleo (short fuse), 3 Dario (tender).
0.5  0 talk
0.5  1 talk
0.5  2 talk
0.5  3 talk
1.5  0 scare 1.0
2.0  1 amuse
2.5  2 insult
3.0  3 bad_news
3.5  0 scare 1.2
4.0  1 amuse 1.2
4.5  2 insult 1.2
5.0  0 scare 1.5
5.5  1 amuse 1.5
6.0  3 bad_news 1.2
6.5  2 insult 1.5
7.0  1 amuse 1.5
8.0  0 scare 1.5
9.0  1 amuse 1.5
10.0 3 bad_news 1.5
12.0 2 insult 1.0
15.0 0 comfort
16.0 2 talk
18.0 3 comfort
)";
}

void queue_script(xf::World& world, const std::vector<ScriptedAction>& script, std::int64_t tick_ns) {
  for (const ScriptedAction& a : script) {
    const auto tick = static_cast<std::uint64_t>(std::llround(a.at_s * 1e9 / static_cast<double>(tick_ns)));
    queue_action(world, PlayerEvent{tick, a.seat, a.action, a.strength});
  }
}

}  // namespace game
