#include "xf/render/imgui_layer.hpp"

#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>

#include <filesystem>

#include "xf/render/error.hpp"

namespace xf::render {

ImGuiLayer::ImGuiLayer(const GlContext& context, const ImGuiOptions& options)
    : context_(&context), has_window_(context.window() != nullptr), frame_seconds_(options.frame_seconds) {
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;  // no imgui.ini left in the user's folder
  ImGui::StyleColorsDark();
  if (options.font_pixels > 13.0f) {
    const char* dejavu = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
    std::error_code ec;
    if (std::filesystem::exists(dejavu, ec))
      io.Fonts->AddFontFromFileTTF(dejavu, options.font_pixels);
    else {
      ImFontConfig config;
      config.SizePixels = options.font_pixels;
      io.Fonts->AddFontDefault(&config);
    }
  }
  const bool platform = !has_window_ || ImGui_ImplGlfw_InitForOpenGL(context.window(), true);
  if (!platform || !ImGui_ImplOpenGL3_Init("#version 330 core")) {
    if (platform && has_window_) ImGui_ImplGlfw_Shutdown();
    ImGui::DestroyContext();
    throw RenderError("imgui", "cannot initialise Dear ImGui's GLFW/OpenGL3 backends");
  }
}

ImGuiLayer::~ImGuiLayer() {
  ImGui_ImplOpenGL3_Shutdown();
  if (has_window_) ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
}

void ImGuiLayer::begin_frame() {
  if (has_window_) {
    ImGui_ImplOpenGL3_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    ImGui::NewFrame();
    return;
  }
  int w = 0, h = 0;
  context_->framebuffer_size(w, h);
  begin_frame(w, h);
}

void ImGuiLayer::begin_frame(int display_width, int display_height) {
  if (has_window_) {
    begin_frame();
    return;
  }
  ImGui_ImplOpenGL3_NewFrame();
  ImGuiIO& io = ImGui::GetIO();
  io.DisplaySize = ImVec2(static_cast<float>(display_width), static_cast<float>(display_height));
  io.DisplayFramebufferScale = ImVec2(1.0f, 1.0f);
  io.DeltaTime = frame_seconds_ > 0.0f ? frame_seconds_ : 1.0f / 30.0f;
  ImGui::NewFrame();
}

void ImGuiLayer::end_frame() {
  ImGui::Render();
  ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
}

bool ImGuiLayer::wants_mouse() const { return ImGui::GetIO().WantCaptureMouse; }
bool ImGuiLayer::wants_keyboard() const { return ImGui::GetIO().WantCaptureKeyboard; }

}  // namespace xf::render
