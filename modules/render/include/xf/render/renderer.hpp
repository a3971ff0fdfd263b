#pragma once
// Renderer: draws faces, their droplets and texture sweat into an offscreen MSAA framebuffer
// (linear half-float colour), resolves it, and writes gamma-correct sRGB 8-bit frames that can be
// read back (PNG) or shown in the window. Needs a current GlContext (context.hpp).
//
// Frame order: opaque surfaces (skin, eyes, teeth, mouth) → the blended lashes and tear film → a
// resolved copy of the scene → droplet impostors, which refract that copy → resolve → sRGB encode
// over the background; then, when asked, the ids image (what is where, for tests and artists).
#include <cstdint>
#include <map>
#include <memory>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include <xf/assets/face_mesh.hpp>

#include "xf/render/camera.hpp"
#include "xf/render/face_frame.hpp"
#include "xf/render/image.hpp"
#include "xf/render/lights.hpp"
#include "xf/render/props.hpp"
#include "xf/render/sweat_texture.hpp"

namespace xf::render {

struct RendererOptions {
  int width = 1280;
  int height = 720;
  int msaa_samples = 4;  // clamped to what the context supports; 0 or 1 = no MSAA
};

// One face to draw. Spans may be empty: positions/normals then come from the rest pose, skin
// colour from the default skin material, wetness is zero.
struct FaceInstance {
  const FaceMesh* mesh = nullptr;
  glm::mat4 face_to_world{1.0f};
  std::span<const glm::vec3> positions;  // face space, one per mesh vertex
  std::span<const glm::vec3> normals;
  std::span<const glm::vec3> skin_albedo;  // linear RGB diffuse albedo per vertex (the skin model's output)
  std::span<const float> wetness;          // 0..1 per vertex: water film left by sweat and tears
  float oiliness = 0.3f;                   // 0 dry .. 1 very oily (sebum)
  float tear_film = 0.0f;                  // 0 resting film .. 1 brimming (crying)
  float pupil_dilation = 0.35f;            // 0 constricted (2 mm pupil) .. 1 dilated (7.6 mm); 0.35 indoor rest
  float sclera_redness = 0.0f;             // 0 white .. 1 bloodshot (after crying)
  float sweat_sheen = 0.0f;                // 0..1: a film of sweat over the sweat zone between the beads
  TextureSweat texture_sweat{};
  // The skin model's colour of this character at rest (its melanin, resting blood; linear RGB); zero
  // when not known. A head's base-colour texture is multiplied by skin_albedo / skin_rest_albedo, so
  // the texture flushes and pales with the blood; the painted brows take their hair colour from it.
  glm::vec3 skin_rest_albedo{0.0f};
};

// A water bead to draw as a sphere impostor.
struct Droplet {
  glm::vec3 position{0.0f};  // world space, metres
  float radius = 0.001f;     // metres
};

struct FrameDesc {
  Camera camera{};
  LightRig lights = three_point_rig();
  std::vector<FaceInstance> faces;
  std::vector<Droplet> droplets;
  float exposure = 1.0f;
  glm::vec3 background_top{0.10f, 0.11f, 0.13f};  // sRGB-encoded gradient behind the face
  glm::vec3 background_bottom{0.03f, 0.03f, 0.035f};
  bool ids = false;         // also render the ids image (read_ids)
  std::vector<Prop> props;  // the room around the faces (xf/render/props.hpp), drawn opaque before them
  PropLamp lamp{};          // a point light for the props only (the faces keep the light rig)
};

// Statistics of the last frame, for tests and the CLI.
struct FrameStats {
  std::size_t triangles = 0;
  std::size_t droplets = 0;
  std::size_t sweat_decals = 0;
  int msaa_samples = 0;
};

class Renderer {
 public:
  explicit Renderer(const RendererOptions& options = {});
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  void resize(int width, int height);
  [[nodiscard]] int width() const;
  [[nodiscard]] int height() const;

  // Draws one frame into the offscreen target. Throws RenderError for invalid input (a face whose
  // spans do not match its mesh, non-finite positions are drawn as degenerate, never crash).
  void render(const FrameDesc& frame);
  // The last frame, top row first; alpha = coverage.
  [[nodiscard]] Image read_pixels() const;
  // The last frame's ids image (FrameDesc::ids), same size, one sample per pixel: R = material
  // (PixelMaterial), G = 1 + the index of the face region (0 none), B = 255 under a droplet.
  [[nodiscard]] Image read_ids() const;
  // Copies the last frame into the current context's default framebuffer (the window), scaled to
  // the given size.
  void present(int framebuffer_width, int framebuffer_height) const;
  [[nodiscard]] const FrameStats& stats() const;

  // The face frame of a mesh (cached per mesh).
  const FaceFrame& face_frame(const FaceMesh& mesh);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace xf::render
