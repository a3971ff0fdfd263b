#pragma once
// Shared helpers for the render tests: one invisible context per test process, the test heads,
// and pixel measurements (coverage, masks from projected face-space boxes, colour ratios).
#include <memory>
#include <string>

#include <xf/assets/face_mesh.hpp>
#include <xf/render/camera.hpp>
#include <xf/render/context.hpp>
#include <xf/render/image.hpp>
#include <xf/render/renderer.hpp>

namespace xf::render::testing {

inline constexpr int test_width = 320;
inline constexpr int test_height = 240;

// The process's context and renderer (created on first use, 320×240, 4× MSAA).
Renderer& test_renderer();

// The head the tests draw: the ICT head through xf::load_face when the assets module is built,
// else the procedural head. `name` says which ("ict" or "procedural").
const FaceMesh& test_face();
std::string test_face_name();

// A frame of `mesh` at rest from `preset`.
FrameDesc frame_for(const FaceMesh& mesh, CameraPreset preset, const FaceInstance* instance = nullptr);

// Fraction of pixels with alpha ≥ 128 (the face covers them).
double coverage(const Image& image);

// Pixel rectangle [x0, x1) × [y0, y1) (image rows top-down).
struct PixelBox {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  [[nodiscard]] bool contains(int x, int y) const { return x >= x0 && x < x1 && y >= y0 && y < y1; }
  [[nodiscard]] bool empty() const { return x1 <= x0 || y1 <= y0; }
};
// The screen box of face-space points (all corners of the face-space box lo..hi), clamped to the image.
PixelBox project_box(const Camera& camera, glm::vec3 lo, glm::vec3 hi, int width, int height);
glm::vec2 project_point(const Camera& camera, glm::vec3 p, int width, int height);

struct ChangeStats {
  std::size_t changed_inside = 0;
  std::size_t changed_outside = 0;
};
ChangeStats changes(const Image& before, const Image& after, const PixelBox& box, int threshold = 0);

// Mean R/G over the face pixels (alpha ≥ 250) inside `box`.
double red_green_ratio(const Image& image, const PixelBox& box);

}  // namespace xf::render::testing
