#pragma once
// RenderError: every failure of the renderer (no display, no OpenGL 3.3 core context, a shader that
// does not compile, a PNG that cannot be written) is thrown as this, with a stable machine-readable
// code for the CLI's JSON error and a message a person can act on.
#include <stdexcept>
#include <string>

namespace xf::render {

class RenderError : public std::runtime_error {
 public:
  RenderError(std::string code, const std::string& message) : std::runtime_error(message), code_(std::move(code)) {}
  [[nodiscard]] const std::string& code() const { return code_; }

 private:
  std::string code_;
};

}  // namespace xf::render
