#pragma once
// ImGuiLayer: Dear ImGui on a GlContext's window through the GLFW and OpenGL 3 backends that
// Debian's libimgui-dev ships. One per window; begin_frame() before building widgets with the
// ImGui:: API, end_frame() after drawing the scene to draw the panel over it.
#include "xf/render/context.hpp"

namespace xf::render {

class ImGuiLayer {
 public:
  explicit ImGuiLayer(const GlContext& context);
  ~ImGuiLayer();
  ImGuiLayer(const ImGuiLayer&) = delete;
  ImGuiLayer& operator=(const ImGuiLayer&) = delete;

  void begin_frame();
  void end_frame();
  // Whether ImGui wants the mouse/keyboard this frame (then the viewer's own controls ignore them).
  [[nodiscard]] bool wants_mouse() const;
  [[nodiscard]] bool wants_keyboard() const;
};

}  // namespace xf::render
