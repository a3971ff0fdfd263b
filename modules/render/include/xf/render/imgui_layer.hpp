#pragma once
// ImGuiLayer: Dear ImGui on a GlContext through the OpenGL 3 backend that Debian's libimgui-dev
// ships, with its GLFW backend (mouse, keyboard, window size) on a window. On the EGL surfaceless
// backend (no window) it draws the same widgets into the pbuffer: the display size is the
// context's, time advances by `frame_seconds` per frame, and there is no input. One per context;
// begin_frame() before building widgets with the ImGui:: API, end_frame() after drawing the scene
// to draw the panel over it.
#include "xf/render/context.hpp"

namespace xf::render {

struct ImGuiOptions {
  float font_pixels = 13.0f;           // > 13: DejaVu Sans at that size when the system has it, else ImGui's own font
  float frame_seconds = 1.0f / 30.0f;  // without a window: the time one frame advances ImGui's clock
};

class ImGuiLayer {
 public:
  explicit ImGuiLayer(const GlContext& context, const ImGuiOptions& options = {});
  ~ImGuiLayer();
  ImGuiLayer(const ImGuiLayer&) = delete;
  ImGuiLayer& operator=(const ImGuiLayer&) = delete;

  void begin_frame();
  // Without a window: a frame for a target of this size (an offscreen framebuffer the caller binds
  // before end_frame), e.g. a contact sheet larger than the context's pbuffer.
  void begin_frame(int display_width, int display_height);
  void end_frame();
  // Whether ImGui wants the mouse/keyboard this frame (then the viewer's own controls ignore them).
  [[nodiscard]] bool wants_mouse() const;
  [[nodiscard]] bool wants_keyboard() const;

 private:
  const GlContext* context_ = nullptr;
  bool has_window_ = false;
  float frame_seconds_ = 1.0f / 30.0f;
};

}  // namespace xf::render
