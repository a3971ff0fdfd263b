#include "xf/render/context.hpp"

#include <epoxy/gl.h>
// GLFW after epoxy: GLFW must not pull in its own GL header.
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <cstdlib>
#include <mutex>
#include <string>

#include "xf/render/error.hpp"

namespace xf::render {
namespace {

// GLFW reports errors through a callback; keep the last message so the exception can say why.
std::string& last_glfw_error() {
  static std::string message;
  return message;
}
void on_glfw_error(int code, const char* description) {
  last_glfw_error() = std::string(description ? description : "unknown GLFW error") + " (GLFW error " + std::to_string(code) + ")";
}

// glfwInit is process-wide and done once, on the first context. GLFW is deliberately never
// terminated: glfwTerminate closes the X connection and unloads the GL driver, and a driver
// unloaded before exit turns its (by design) unfreed allocations into unattributable reports under
// LeakSanitizer; the process exit releases everything anyway.
std::mutex& glfw_mutex() {
  static std::mutex m;
  return m;
}

void acquire_glfw() {
  const std::lock_guard lock(glfw_mutex());
  static bool initialised = false;
  if (initialised) return;
  glfwSetErrorCallback(on_glfw_error);
  const char* display = std::getenv("DISPLAY");
  if (display == nullptr || *display == '\0') {
    // GLFW would fail too; say it in our words, with the fix.
    throw RenderError("no_display",
                      "no display available: DISPLAY is not set. Run under a display, or headless with "
                      "xvfb-run -a -s \"-screen 0 1920x1080x24\" <command>");
  }
  if (glfwInit() != GLFW_TRUE) {
    throw RenderError("no_display", "no display available: cannot initialise GLFW on DISPLAY=" + std::string(display) + " (" +
                                        last_glfw_error() + "). Run headless with xvfb-run -a -s \"-screen 0 1920x1080x24\" <command>");
  }
  initialised = true;
}

}  // namespace

GlContext::GlContext(const ContextOptions& options) : visible_(options.visible) {
  if (options.width <= 0 || options.height <= 0 || options.width > 16384 || options.height > 16384)
    throw RenderError("bad_size", "window size must be between 1x1 and 16384x16384, got " + std::to_string(options.width) +
                                      "x" + std::to_string(options.height));
  acquire_glfw();
  glfwDefaultWindowHints();
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  glfwWindowHint(GLFW_VISIBLE, options.visible ? GLFW_TRUE : GLFW_FALSE);
  // The renderer does its own MSAA offscreen; the window itself needs no samples or depth.
  glfwWindowHint(GLFW_SAMPLES, 0);
  glfwWindowHint(GLFW_DEPTH_BITS, 0);
  last_glfw_error().clear();
  window_ = glfwCreateWindow(options.width, options.height, options.title.c_str(), nullptr, nullptr);
  if (window_ == nullptr) {
    const std::string why = last_glfw_error();
    throw RenderError("no_gl33", "cannot create an OpenGL 3.3 core context: " + (why.empty() ? std::string("unknown reason") : why));
  }
  glfwMakeContextCurrent(window_);
  glfwSwapInterval(options.vsync ? 1 : 0);
  if (epoxy_gl_version() < 33) {
    glfwDestroyWindow(window_);
    window_ = nullptr;
    throw RenderError("no_gl33", "the OpenGL context is older than 3.3 core");
  }
}

GlContext::~GlContext() {
  if (window_ != nullptr) glfwDestroyWindow(window_);
}

void GlContext::make_current() const { glfwMakeContextCurrent(window_); }
void GlContext::swap_buffers() const { glfwSwapBuffers(window_); }
bool GlContext::should_close() const { return glfwWindowShouldClose(window_) == GLFW_TRUE; }
void GlContext::framebuffer_size(int& width, int& height) const { glfwGetFramebufferSize(window_, &width, &height); }

std::string GlContext::renderer_name() const {
  const auto* s = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  return s ? s : "";
}
std::string GlContext::version() const {
  const auto* s = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  return s ? s : "";
}

}  // namespace xf::render

// LeakSanitizer: the GL driver stack (Mesa's llvmpipe and its LLVM, the X client libraries, GLFW's
// X11 state) and the UBSan runtime's per-thread data for the driver's threads keep allocations
// until process exit by design. Under XF_SANITIZE every program that opens a context would
// otherwise fail at exit on memory that is not ours; our own leaks are still reported. Weak, so a
// program with its own suppressions keeps them.
extern "C" __attribute__((weak, visibility("default"))) const char* __lsan_default_suppressions() {
  return "leak:libubsan\nleak:libGLX_mesa\nleak:libGLX\nleak:libGL.so\nleak:swrast_dri\nleak:libgallium\nleak:libLLVM\n"
         "leak:libX11\nleak:libxcb\nleak:libglfw\nleak:libepoxy\nleak:libdrm\n";
}
