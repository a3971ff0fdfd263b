#pragma once
// Subcommand registry for the `xf` tool. A subcommand is one .cpp file in commands/:
//
//   static int run_inspect(const xf::cli::Args& args) { ... return 0; }
//   XF_COMMAND(inspect, "FILE [--mesh NAME] ...", "print what a glTF face asset holds, as JSON", run_inspect)
//
// Subcommands print one JSON document on stdout; on failure they print {"error": {...}} and return
// non-zero (never die by a signal).
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace xf::cli {

// Parsed command line: positional arguments and `--name value` / `--flag` options. Options that
// repeat (`--au 12R:0.8 --au 6:0.5`) keep every value in order.
class Args {
 public:
  Args(int argc, const char* const* argv, const std::vector<std::string>& flags_without_value);
  [[nodiscard]] const std::vector<std::string>& positional() const { return positional_; }
  [[nodiscard]] bool has(std::string_view name) const;
  [[nodiscard]] std::optional<std::string> get(std::string_view name) const;
  [[nodiscard]] std::string get_or(std::string_view name, std::string fallback) const;
  [[nodiscard]] std::vector<std::string> all(std::string_view name) const;
  // Numeric options: a malformed number is a usage error (std::invalid_argument naming the option).
  [[nodiscard]] double number_or(std::string_view name, double fallback) const;
  [[nodiscard]] std::vector<std::string> names() const;

 private:
  std::vector<std::string> positional_;
  std::vector<std::pair<std::string, std::string>> options_;
};

struct Command {
  std::string name;
  std::string usage;
  std::string summary;
  std::vector<std::string> flags;  // options that take no value
  std::function<int(const Args&)> run;
};

std::map<std::string, Command>& registry();
bool register_command(Command command);

// Prints {"error": {"code": ..., "message": ..., "where": ...}} on stdout.
void print_error(std::string_view code, std::string_view message, std::string_view where = "");
// JSON string escaping for hand-written output.
std::string json_escape(std::string_view s);

}  // namespace xf::cli

#define XF_COMMAND_CONCAT2(a, b) a##b
#define XF_COMMAND_CONCAT(a, b) XF_COMMAND_CONCAT2(a, b)
#define XF_COMMAND(name, usage, summary, flags, fn)                   \
  static const bool XF_COMMAND_CONCAT(xf_command_registered_, name) = \
      ::xf::cli::register_command(::xf::cli::Command{#name, usage, summary, flags, fn})
