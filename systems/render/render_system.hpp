#pragma once
// The render stage. Once per frame, after the fixed ticks, it reads the world — every Face (its
// deformed positions and normals), SkinColor (per-vertex colour and oiliness from the blush
// stage), Wetness (per-vertex water film), Particle (droplets), FluidEmitter (the lagged sweat and
// tear drives, for the texture sweat and the tear film; Emotion where a face has no emitters) —
// and draws one frame with xf::render. It
// changes nothing in the world; the frame is left in the renderer for the caller to read back
// (PNG) or present (window).
//
//   xf::render::GlContext context({.width = 1280, .height = 720});          // or visible = true
//   auto renderer = std::make_shared<xf::render::Renderer>(xf::render::RendererOptions{1280, 720});
//   xf::install_render(world, schedule, renderer);
//   xf::run_frame(world, schedule, frame_ns);                                 // renders
//   xf::render::write_png("frame.png", renderer->read_pixels());
#include <cstdint>
#include <memory>
#include <optional>
#include <string_view>
#include <vector>

#include <components/emotion.hpp>
#include <xf/ecs/schedule.hpp>
#include <xf/ecs/world.hpp>
#include <xf/render/renderer.hpp>

namespace xf {

// How sweat is shown (the extreme-sweating paper lets the user choose at run time): as the fluid's particles on the
// skin, as particles dropping off the face, as the bead texture with sliding decals, or not at all.
// `particle` and `dropping` draw whatever particles the fluid stages made; `texture` draws the
// texture sweat instead of the particles.
enum class SweatStyle : std::uint8_t { particle, texture, dropping, off };
std::string_view sweat_style_name(SweatStyle style);
std::optional<SweatStyle> parse_sweat_style(std::string_view name);

struct RenderSettings {
  render::CameraPreset camera = render::CameraPreset::front;
  std::optional<render::Camera> camera_override;  // the viewer's orbit camera
  SweatStyle sweat = SweatStyle::particle;
  // Texture sweat: at full drive the bead map covers the zone at `texture_intensity` and
  // `texture_drops_per_second` decals slide down. The drive is the face's sweat emitters' lagged
  // drive (and their pattern), else the emotion's (the sweat emitters' thresholds,
  // sweat_thresholds()), unless `texture_drive` is set (0..1).
  float texture_intensity = 1.0f;
  float texture_drops_per_second = 2.0f;
  SweatPattern pattern = SweatPattern::forehead;
  std::optional<float> texture_drive;
  bool draw_particles = true;
  // Tear film on the lid margins thickens with the eyes' state, else the tear emitters' drive, else
  // the emotion's (tear_thresholds(): tears of joy only at the extreme), unless tears are off.
  bool tears = true;
  float exposure = 1.0f;
  bool ids = false;  // also draw the ids image (Renderer::read_ids)
  // The scene around the faces (a room, furniture, bodies: xf/render/props.hpp), its lamp, and the
  // light rig (the renderer's three-point rig when unset).
  std::vector<render::Prop> props;
  render::PropLamp lamp{};
  std::optional<render::LightRig> lights;
  // Skip faces whose bounding sphere lies wholly outside the camera's view (crowds, close-ups).
  bool cull_offscreen_faces = false;
};

// Transient resources: the renderer the stage draws with, and its settings.
struct RenderTarget {
  std::shared_ptr<render::Renderer> renderer;
};

// How strongly an Emotion makes the forehead sweat (0..1), for the texture sweat.
float texture_sweat_drive(const Emotion& emotion);

// How full the tear film is (0..1) for an Emotion.
float tear_film_drive(const Emotion& emotion);

// The frame the stage would draw (for tests and tools that draw it themselves). `renderer` is
// used only for its cached face frames and size.
render::FrameDesc build_frame(const World& world, render::Renderer& renderer, const RenderSettings& settings);

// The render stage's system: build_frame + Renderer::render. Does nothing without a RenderTarget
// or without faces.
void render_system(const World& world);

// Registers the RenderTarget ("render_target") and RenderSettings ("render_settings") transient
// resources and adds render_system to the render stage as "render".
void install_render(World& world, Schedule& schedule, std::shared_ptr<render::Renderer> renderer,
                    const RenderSettings& settings = {});

}  // namespace xf
