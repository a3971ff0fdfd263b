#include "xf/render/context.hpp"

#include <epoxy/egl.h>
#include <epoxy/gl.h>
// GLFW after epoxy: GLFW must not pull in its own GL header.
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <dlfcn.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <string>
#include <vector>

#include "xf/render/error.hpp"

namespace xf::render {
namespace {

// GLFW reports errors through a callback; keep the last message so the exception can say why.
std::string& last_glfw_error() {
  static std::string message;
  return message;
}
void on_glfw_error(int code, const char* description) {
  last_glfw_error() =
      std::string(description ? description : "unknown GLFW error") + " (GLFW error " + std::to_string(code) + ")";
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
    throw RenderError("no_display", "no display available: cannot initialise GLFW on DISPLAY=" + std::string(display) +
                                        " (" + last_glfw_error() +
                                        "). Run headless with xvfb-run -a -s \"-screen 0 1920x1080x24\" <command>");
  }
  initialised = true;
}

// libEGL present (epoxy aborts the process when it cannot load it, so ask the loader first) and
// offering Mesa's surfaceless platform.
bool egl_loadable() {
  static const bool loadable = dlopen("libEGL.so.1", RTLD_LAZY | RTLD_LOCAL) != nullptr;
  return loadable;
}

bool has_extension(const char* list, const char* name) {
  if (list == nullptr) return false;
  const std::size_t n = std::strlen(name);
  for (const char* p = list; (p = std::strstr(p, name)) != nullptr; p += n)
    if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0')) return true;
  return false;
}

std::string egl_error_name(EGLint code) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "EGL error 0x%04x", static_cast<unsigned>(code));
  return buffer;
}

}  // namespace

bool GlContext::egl_surfaceless_available() {
  if (!egl_loadable()) return false;
  const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  return has_extension(client, "EGL_MESA_platform_surfaceless") && has_extension(client, "EGL_EXT_platform_base");
}

GlContext::GlContext(const ContextOptions& options) : visible_(options.visible) {
  if (options.width <= 0 || options.height <= 0 || options.width > 16384 || options.height > 16384)
    throw RenderError("bad_size", "window size must be between 1x1 and 16384x16384, got " +
                                      std::to_string(options.width) + "x" + std::to_string(options.height));
  const bool egl = options.backend == ContextBackend::egl_surfaceless ||
                   (options.backend == ContextBackend::automatic && !options.visible && egl_surfaceless_available());
  if (egl)
    create_egl(options);
  else
    create_window(options);
}

void GlContext::create_egl(const ContextOptions& options) {
  if (options.visible)
    throw RenderError("no_egl", "the EGL surfaceless backend has no window to show; use ContextBackend::window");
  if (!egl_loadable())
    throw RenderError("no_egl",
                      "cannot load libEGL.so.1 (install libegl1 and libegl-mesa0), or render under a display: "
                      "xvfb-run -a <command>");
  if (!egl_surfaceless_available())
    throw RenderError(
        "no_egl",
        "this EGL has no Mesa surfaceless platform (EGL_MESA_platform_surfaceless); install libegl-mesa0, "
        "or render under a display: xvfb-run -a <command>");
  EGLDisplay display = eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  EGLint major = 0, minor = 0;
  if (display == EGL_NO_DISPLAY || eglInitialize(display, &major, &minor) != EGL_TRUE)
    throw RenderError("no_egl",
                      "cannot initialise EGL on Mesa's surfaceless platform (" + egl_error_name(eglGetError()) + ")");
  // On failure the display stays initialised: Mesa shares it between every context of the
  // process, and another GlContext may be using it.
  const auto fail = [&](const std::string& code, const std::string& what) {
    throw RenderError(code, what + " (" + egl_error_name(eglGetError()) + ")");
  };
  const EGLint config_attributes[] = {EGL_SURFACE_TYPE,
                                      EGL_PBUFFER_BIT,
                                      EGL_RENDERABLE_TYPE,
                                      EGL_OPENGL_BIT,
                                      EGL_RED_SIZE,
                                      8,
                                      EGL_GREEN_SIZE,
                                      8,
                                      EGL_BLUE_SIZE,
                                      8,
                                      EGL_ALPHA_SIZE,
                                      8,
                                      EGL_NONE};
  EGLConfig config = nullptr;
  EGLint configs = 0;
  if (eglChooseConfig(display, config_attributes, &config, 1, &configs) != EGL_TRUE || configs < 1)
    fail("no_egl", "EGL offers no RGBA8 pbuffer config for desktop OpenGL");
  if (eglBindAPI(EGL_OPENGL_API) != EGL_TRUE) fail("no_egl", "EGL cannot bind the desktop OpenGL API");
  const EGLint context_attributes[] = {
      EGL_CONTEXT_MAJOR_VERSION,           3,       EGL_CONTEXT_MINOR_VERSION, 3, EGL_CONTEXT_OPENGL_PROFILE_MASK,
      EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
  EGLContext context = eglCreateContext(display, config, EGL_NO_CONTEXT, context_attributes);
  if (context == EGL_NO_CONTEXT) fail("no_gl33", "cannot create an OpenGL 3.3 core context with EGL");
  const EGLint surface_attributes[] = {EGL_WIDTH, options.width, EGL_HEIGHT, options.height, EGL_NONE};
  EGLSurface surface = eglCreatePbufferSurface(display, config, surface_attributes);
  if (surface == EGL_NO_SURFACE) {
    eglDestroyContext(display, context);
    fail("no_egl",
         "cannot create a " + std::to_string(options.width) + "x" + std::to_string(options.height) + " EGL pbuffer");
  }
  if (eglMakeCurrent(display, surface, surface, context) != EGL_TRUE) {
    eglDestroySurface(display, surface);
    eglDestroyContext(display, context);
    fail("no_egl", "cannot make the EGL context current");
  }
  if (epoxy_gl_version() < 33) {
    eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    eglDestroySurface(display, surface);
    eglDestroyContext(display, context);
    throw RenderError("no_gl33", "the EGL OpenGL context is older than 3.3 core");
  }
  egl_ = true;
  egl_display_ = display;
  egl_context_ = context;
  egl_surface_ = surface;
  egl_width_ = options.width;
  egl_height_ = options.height;
}

void GlContext::create_window(const ContextOptions& options) {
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
    throw RenderError(
        "no_gl33", "cannot create an OpenGL 3.3 core context: " + (why.empty() ? std::string("unknown reason") : why));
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
  if (egl_) {
    // The display is left initialised (not eglTerminate'd): Mesa shares it between every
    // eglGetPlatformDisplay of the process, and other contexts may still use it.
    auto* display = static_cast<EGLDisplay>(egl_display_);
    if (eglGetCurrentContext() == static_cast<EGLContext>(egl_context_))
      eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    if (egl_surface_ != nullptr) eglDestroySurface(display, static_cast<EGLSurface>(egl_surface_));
    if (egl_context_ != nullptr) eglDestroyContext(display, static_cast<EGLContext>(egl_context_));
    egl_surface_ = egl_context_ = nullptr;
    return;
  }
  if (window_ != nullptr) glfwDestroyWindow(window_);
}

void GlContext::make_current() const {
  if (egl_) {
    eglMakeCurrent(static_cast<EGLDisplay>(egl_display_), static_cast<EGLSurface>(egl_surface_),
                   static_cast<EGLSurface>(egl_surface_), static_cast<EGLContext>(egl_context_));
    return;
  }
  glfwMakeContextCurrent(window_);
}
void GlContext::swap_buffers() const {
  if (!egl_) glfwSwapBuffers(window_);
}
bool GlContext::should_close() const { return egl_ ? false : glfwWindowShouldClose(window_) == GLFW_TRUE; }
void GlContext::framebuffer_size(int& width, int& height) const {
  if (egl_) {
    width = egl_width_;
    height = egl_height_;
    return;
  }
  glfwGetFramebufferSize(window_, &width, &height);
}

Image GlContext::read_framebuffer() const {
  int width = 0, height = 0;
  framebuffer_size(width, height);
  Image image(width, height);
  if (image.empty()) return image;
  std::vector<std::uint8_t> rows(image.rgba.size());
  glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
  if (!egl_) glReadBuffer(GL_BACK);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, rows.data());
  const std::size_t stride = static_cast<std::size_t>(width) * 4u;
  for (int y = 0; y < height; ++y)
    std::memcpy(image.rgba.data() + static_cast<std::size_t>(y) * stride,
                rows.data() + static_cast<std::size_t>(height - 1 - y) * stride, stride);
  for (std::size_t i = 3; i < image.rgba.size(); i += 4) image.rgba[i] = 255;  // what the window shows is opaque
  return image;
}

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
// NOLINTNEXTLINE(bugprone-reserved-identifier): the name LeakSanitizer looks for.
extern "C" __attribute__((weak, visibility("default"))) const char* __lsan_default_suppressions() {
  return "leak:libubsan\nleak:libGLX_mesa\nleak:libGLX\nleak:libGL.so\nleak:swrast_dri\nleak:libgallium\nleak:libLLVM\n"
         "leak:libX11\nleak:libxcb\nleak:libglfw\nleak:libepoxy\nleak:libdrm\nleak:libEGL\nleak:libgbm\n";
}
