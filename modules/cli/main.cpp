// xf — ExtremeFace's command-line tool. `xf help` lists the subcommands.
#include <cstdio>
#include <exception>
#include <stdexcept>
#include <string>

#include "command.hpp"

int main(int argc, char** argv) {
  using namespace xf::cli;
  const std::string name = argc >= 2 ? argv[1] : "help";
  if (name == "help" || name == "--help" || name == "-h") {
    std::printf("xf — ExtremeFace tools\n\nusage: xf COMMAND ...\n\n");
    for (const auto& [n, c] : registry())
      std::printf("  xf %s %s\n      %s\n", n.c_str(), c.usage.c_str(), c.summary.c_str());
    return 0;
  }
  const auto it = registry().find(name);
  if (it == registry().end()) {
    print_error("unknown_command", "no subcommand '" + name + "'; run 'xf help'");
    return 2;
  }
  try {
    const Args args(argc - 2, argv + 2, it->second.flags);
    return it->second.run(args);
  } catch (const std::invalid_argument& e) {
    print_error("usage", e.what(), "xf " + name + " " + it->second.usage);
    return 2;
  } catch (const std::exception& e) {
    print_error("failed", e.what());
    return 1;
  }
}
