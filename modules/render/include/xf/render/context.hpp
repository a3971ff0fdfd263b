#pragma once
// GlContext: a GLFW window holding an OpenGL 3.3 core context, made current on construction. The
// window is invisible for headless rendering (Xvfb + Mesa llvmpipe) and visible for the viewer; the
// renderer draws into its own framebuffers either way, so the window size does not limit frames.
//
// Without a display (no DISPLAY, X server unreachable) construction throws
// RenderError{"no_display", ...} naming the fix (run under `xvfb-run -a`); without a 3.3 core
// context it throws RenderError{"no_gl33", ...}. Never a crash.
#include <string>

struct GLFWwindow;

namespace xf::render {

struct ContextOptions {
  int width = 1280;
  int height = 720;
  bool visible = false;
  bool vsync = true;
  std::string title = "ExtremeFace";
};

class GlContext {
 public:
  explicit GlContext(const ContextOptions& options = {});
  ~GlContext();
  GlContext(const GlContext&) = delete;
  GlContext& operator=(const GlContext&) = delete;

  [[nodiscard]] GLFWwindow* window() const { return window_; }
  [[nodiscard]] bool visible() const { return visible_; }
  void make_current() const;
  void swap_buffers() const;
  [[nodiscard]] bool should_close() const;
  // Size of the window's default framebuffer in pixels.
  void framebuffer_size(int& width, int& height) const;
  // GL_RENDERER / GL_VERSION strings of the current context.
  [[nodiscard]] std::string renderer_name() const;
  [[nodiscard]] std::string version() const;

 private:
  GLFWwindow* window_ = nullptr;
  bool visible_ = false;
};

}  // namespace xf::render
