#include "render_helpers.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "procedural_face.hpp"

#ifdef XF_RENDER_HAVE_ASSETS
#include <xf/assets/loader.hpp>
#endif

namespace xf::render::testing {

Renderer& test_renderer() {
  static GlContext context(ContextOptions{test_width, test_height, false, false, "xf_render_tests"});
  static Renderer renderer(RendererOptions{test_width, test_height, 4});
  return renderer;
}

namespace {
std::shared_ptr<const FaceMesh> load_test_face() {
#ifdef XF_RENDER_HAVE_ASSETS
  LoadResult r = load_face(std::string(XF_TEST_ASSETS_DIR) + "/ict-facekit/ICTFaceModel_57targets_sparse.glb");
  if (!r.face) throw std::runtime_error("cannot load the ICT head: " + (r.error ? r.error->message : std::string("?")));
  return r.face;
#else
  return std::make_shared<const FaceMesh>(make_procedural_face());
#endif
}
}  // namespace

const FaceMesh& test_face() {
  static const std::shared_ptr<const FaceMesh> face = load_test_face();
  return *face;
}

std::string test_face_name() {
#ifdef XF_RENDER_HAVE_ASSETS
  return "ict";
#else
  return "procedural";
#endif
}

FrameDesc frame_for(const FaceMesh& mesh, CameraPreset preset, const FaceInstance* instance) {
  Renderer& r = test_renderer();
  FrameDesc frame;
  frame.camera =
      preset_camera(preset, r.face_frame(mesh), static_cast<float>(r.width()) / static_cast<float>(r.height()));
  FaceInstance face;
  if (instance) face = *instance;
  face.mesh = &mesh;
  frame.faces.push_back(face);
  return frame;
}

double coverage(const Image& image) {
  std::size_t covered = 0;
  for (std::size_t i = 3; i < image.rgba.size(); i += 4)
    if (image.rgba[i] >= 128) ++covered;
  return static_cast<double>(covered) / static_cast<double>(image.rgba.size() / 4);
}

glm::vec2 project_point(const Camera& camera, glm::vec3 p, int width, int height) {
  const glm::vec4 clip =
      camera.projection(static_cast<float>(width) / static_cast<float>(height)) * camera.view() * glm::vec4(p, 1.0f);
  const glm::vec2 ndc = glm::vec2(clip) / clip.w;
  return {(ndc.x * 0.5f + 0.5f) * static_cast<float>(width),
          (1.0f - (ndc.y * 0.5f + 0.5f)) * static_cast<float>(height)};
}

PixelBox project_box(const Camera& camera, glm::vec3 lo, glm::vec3 hi, int width, int height) {
  glm::vec2 mn{1e9f}, mx{-1e9f};
  for (int i = 0; i < 8; ++i) {
    const glm::vec3 c{(i & 1) ? hi.x : lo.x, (i & 2) ? hi.y : lo.y, (i & 4) ? hi.z : lo.z};
    const glm::vec2 s = project_point(camera, c, width, height);
    mn = glm::min(mn, s);
    mx = glm::max(mx, s);
  }
  PixelBox b;
  b.x0 = std::clamp(static_cast<int>(std::floor(mn.x)), 0, width);
  b.y0 = std::clamp(static_cast<int>(std::floor(mn.y)), 0, height);
  b.x1 = std::clamp(static_cast<int>(std::ceil(mx.x)), 0, width);
  b.y1 = std::clamp(static_cast<int>(std::ceil(mx.y)), 0, height);
  return b;
}

ChangeStats changes(const Image& before, const Image& after, const PixelBox& box, int threshold) {
  ChangeStats s;
  for (int y = 0; y < before.height; ++y)
    for (int x = 0; x < before.width; ++x) {
      const std::uint8_t* a = before.pixel(x, y);
      const std::uint8_t* b = after.pixel(x, y);
      int worst = 0;
      for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(int{a[c]} - int{b[c]}));
      if (worst <= threshold) continue;
      if (box.contains(x, y))
        ++s.changed_inside;
      else
        ++s.changed_outside;
    }
  return s;
}

double red_green_ratio(const Image& image, const PixelBox& box) {
  double r = 0.0, g = 0.0;
  for (int y = box.y0; y < box.y1; ++y)
    for (int x = box.x0; x < box.x1; ++x) {
      const std::uint8_t* p = image.pixel(x, y);
      if (p[3] < 250) continue;
      r += p[0];
      g += p[1];
    }
  return g > 0.0 ? r / g : 0.0;
}

}  // namespace xf::render::testing
