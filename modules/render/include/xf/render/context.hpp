#pragma once
// GlContext: an OpenGL 3.3 core context, made current on construction, from one of two backends:
//
// - `ContextBackend::window` (the default): a GLFW window, invisible for headless rendering under
//   Xvfb + Mesa llvmpipe, visible for the viewer and the game;
// - `ContextBackend::egl_surfaceless`: no window and no display at all — EGL on Mesa's surfaceless
//   platform (EGL_MESA_platform_surfaceless) with a pbuffer of the requested size as the default
//   framebuffer, so `Renderer::present`, Dear ImGui and `read_framebuffer` work exactly as they do
//   on a window (the same code path, no X server needed);
// - `ContextBackend::automatic`: EGL surfaceless when it is available, else the GLFW window.
//
// The renderer draws into its own framebuffers either way, so the window size does not limit frames.
//
// Without a display (no DISPLAY, X server unreachable) a window throws RenderError{"no_display", ...}
// naming the fix (run under `xvfb-run -a`, or use EGL); without libEGL or Mesa's surfaceless
// platform EGL throws RenderError{"no_egl", ...}; without a 3.3 core context either throws
// RenderError{"no_gl33", ...}. Never a crash.
#include <string>

#include "xf/render/image.hpp"

struct GLFWwindow;

namespace xf::render {

enum class ContextBackend : unsigned char { window, egl_surfaceless, automatic };

struct ContextOptions {
  int width = 1280;
  int height = 720;
  bool visible = false;
  bool vsync = true;
  std::string title = "ExtremeFace";
  ContextBackend backend = ContextBackend::window;
};

class GlContext {
 public:
  explicit GlContext(const ContextOptions& options = {});
  ~GlContext();
  GlContext(const GlContext&) = delete;
  GlContext& operator=(const GlContext&) = delete;

  // The GLFW window; null on the EGL backend.
  [[nodiscard]] GLFWwindow* window() const { return window_; }
  [[nodiscard]] bool visible() const { return visible_; }
  [[nodiscard]] ContextBackend backend() const {
    return egl_ ? ContextBackend::egl_surfaceless : ContextBackend::window;
  }
  void make_current() const;
  void swap_buffers() const;  // no-op on EGL (a pbuffer has nothing to show)
  [[nodiscard]] bool should_close() const;
  // Size of the default framebuffer (window or pbuffer) in pixels.
  void framebuffer_size(int& width, int& height) const;
  // The default framebuffer's pixels (what the window shows: the presented frame and any overlay
  // drawn after it), top row first. Reads the back buffer: call before swap_buffers.
  [[nodiscard]] Image read_framebuffer() const;
  // GL_RENDERER / GL_VERSION strings of the current context.
  [[nodiscard]] std::string renderer_name() const;
  [[nodiscard]] std::string version() const;
  // Whether EGL with Mesa's surfaceless platform can be used in this process (libEGL loads and
  // offers EGL_MESA_platform_surfaceless). Cheap; opens no display.
  [[nodiscard]] static bool egl_surfaceless_available();

 private:
  void create_window(const ContextOptions& options);
  void create_egl(const ContextOptions& options);

  GLFWwindow* window_ = nullptr;
  bool visible_ = false;
  bool egl_ = false;
  void* egl_display_ = nullptr;
  void* egl_context_ = nullptr;
  void* egl_surface_ = nullptr;
  int egl_width_ = 0, egl_height_ = 0;
};

}  // namespace xf::render
