#include "command.hpp"

#include <cstdio>
#include <stdexcept>

namespace xf::cli {

Args::Args(int argc, const char* const* argv, const std::vector<std::string>& flags_without_value) {
  for (int i = 0; i < argc; ++i) {
    std::string a = argv[i];
    if (a.size() > 2 && a.rfind("--", 0) == 0) {
      std::string name = a.substr(2);
      std::string value;
      if (const auto eq = name.find('='); eq != std::string::npos) {
        value = name.substr(eq + 1);
        name = name.substr(0, eq);
      } else {
        bool is_flag = false;
        for (const auto& f : flags_without_value) is_flag = is_flag || f == name;
        if (!is_flag) {
          if (i + 1 >= argc) throw std::invalid_argument("option --" + name + " needs a value");
          value = argv[++i];
        }
      }
      options_.emplace_back(std::move(name), std::move(value));
    } else {
      positional_.push_back(std::move(a));
    }
  }
}

bool Args::has(std::string_view name) const {
  for (const auto& [n, v] : options_)
    if (n == name) return true;
  return false;
}

std::optional<std::string> Args::get(std::string_view name) const {
  std::optional<std::string> last;
  for (const auto& [n, v] : options_)
    if (n == name) last = v;
  return last;
}

std::string Args::get_or(std::string_view name, std::string fallback) const {
  auto v = get(name);
  return v ? *v : std::move(fallback);
}

std::vector<std::string> Args::all(std::string_view name) const {
  std::vector<std::string> out;
  for (const auto& [n, v] : options_)
    if (n == name) out.push_back(v);
  return out;
}

double Args::number_or(std::string_view name, double fallback) const {
  const auto v = get(name);
  if (!v) return fallback;
  // Accept fractions like 1/60 for tick lengths.
  const auto slash = v->find('/');
  try {
    std::size_t used = 0;
    if (slash != std::string::npos) {
      const double num = std::stod(v->substr(0, slash), &used);
      const double den = std::stod(v->substr(slash + 1));
      if (den == 0.0) throw std::invalid_argument("zero denominator");
      return num / den;
    }
    const double x = std::stod(*v, &used);
    if (used != v->size()) throw std::invalid_argument("trailing characters");
    return x;
  } catch (const std::exception&) {
    throw std::invalid_argument("option --" + std::string(name) + " expects a number, got '" + *v + "'");
  }
}

std::vector<std::string> Args::names() const {
  std::vector<std::string> out;
  for (const auto& [n, v] : options_) out.push_back(n);
  return out;
}

std::map<std::string, Command>& registry() {
  static std::map<std::string, Command> commands;
  return commands;
}

bool register_command(Command command) {
  auto name = command.name;
  return registry().emplace(std::move(name), std::move(command)).second;
}

std::string json_escape(std::string_view s) {
  std::string out;
  out.reserve(s.size() + 2);
  for (const char c : s) {
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\r':
        out += "\\r";
        break;
      case '\t':
        out += "\\t";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", static_cast<unsigned>(static_cast<unsigned char>(c)));
          out += buf;
        } else {
          out += c;
        }
    }
  }
  return out;
}

void print_error(std::string_view code, std::string_view message, std::string_view where) {
  std::printf("{\"error\": {\"code\": \"%s\", \"message\": \"%s\", \"where\": \"%s\"}}\n", json_escape(code).c_str(),
              json_escape(message).c_str(), json_escape(where).c_str());
}

}  // namespace xf::cli
