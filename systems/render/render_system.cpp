#include "systems/render/render_system.hpp"

#include <algorithm>
#include <cmath>

#include <components/face.hpp>
#include <components/skin_color.hpp>
#include <xf/assets/face_mesh.hpp>
#include <xf/ecs/clock.hpp>

namespace xf {
namespace {

float smoothstep(float e0, float e1, float x) {
  const float t = std::clamp((x - e0) / (e1 - e0), 0.0f, 1.0f);
  return t * t * (3.0f - 2.0f * t);
}

}  // namespace

std::string_view sweat_style_name(SweatStyle style) {
  switch (style) {
    case SweatStyle::particle: return "particle";
    case SweatStyle::texture: return "texture";
    case SweatStyle::dropping: return "dropping";
    case SweatStyle::off: return "off";
  }
  return "particle";
}

std::optional<SweatStyle> parse_sweat_style(std::string_view name) {
  for (SweatStyle s : {SweatStyle::particle, SweatStyle::texture, SweatStyle::dropping, SweatStyle::off})
    if (name == sweat_style_name(s)) return s;
  if (name == "particles") return SweatStyle::particle;
  return std::nullopt;
}

float texture_sweat_drive(const Emotion& emotion) {
  const float fear = emotion[EmotionKind::fear], anger = emotion[EmotionKind::anger];
  const float drive = std::max(smoothstep(0.6f, 1.0f, fear), 0.5f * smoothstep(0.85f, 1.0f, anger));
  return std::isfinite(drive) ? drive : 0.0f;
}

render::FrameDesc build_frame(const World& world, render::Renderer& renderer, const RenderSettings& settings) {
  render::FrameDesc frame;
  frame.exposure = settings.exposure;
  const FaceLibrary* library = world.try_resource<FaceLibrary>();
  if (library == nullptr || !world.is_registered<Face>()) return frame;
  const bool have_skin = world.is_registered<SkinColor>();
  const bool have_emotion = world.is_registered<Emotion>();
  const double seconds = world.has_resource<FixedClock>() ? clock(world).seconds() : 0.0;
  const float aspect = static_cast<float>(renderer.width()) / static_cast<float>(renderer.height());
  bool framed = false;
  world.view<const Face>().each([&](Entity e, const Face& face) {
    if (face.mesh >= library->meshes.size() || !library->meshes[face.mesh]) return;
    const FaceMesh& mesh = *library->meshes[face.mesh];
    const std::size_t nv = mesh.rest_positions.size();
    render::FaceInstance inst;
    inst.mesh = &mesh;
    inst.face_to_world = face.face_to_world;
    // A span that does not match the mesh (a face not yet deformed) falls back to the rest pose.
    if (face.positions.size() == nv) inst.positions = face.positions;
    if (face.normals.size() == nv) inst.normals = face.normals;
    if (have_skin) {
      if (const SkinColor* skin = world.try_get<SkinColor>(e)) {
        if (skin->linear_rgb.size() == nv) inst.skin_albedo = skin->linear_rgb;
        inst.oiliness = skin->oiliness;
      }
    }
    if (settings.sweat == SweatStyle::texture) {
      float drive = settings.texture_drive.value_or(0.0f);
      if (!settings.texture_drive && have_emotion)
        if (const Emotion* emotion = world.try_get<Emotion>(e)) drive = texture_sweat_drive(*emotion);
      drive = std::isfinite(drive) ? std::clamp(drive, 0.0f, 1.0f) : 0.0f;
      inst.texture_sweat.intensity = settings.texture_intensity * drive;
      inst.texture_sweat.drops_per_second = settings.texture_drops_per_second * drive;
      inst.texture_sweat.pattern = settings.pattern;
      inst.texture_sweat.time_s = seconds;
      inst.texture_sweat.seed = 0x5eed5u + e.index;  // each character's drops differ
    }
    frame.faces.push_back(inst);
    if (!framed) {
      frame.camera = settings.camera_override ? *settings.camera_override
                                              : render::preset_camera(settings.camera, renderer.face_frame(mesh), aspect, face.face_to_world);
      framed = true;
    }
  });
  return frame;
}

void render_system(const World& world) {
  const RenderTarget* target = world.try_resource<RenderTarget>();
  if (target == nullptr || !target->renderer) return;
  const RenderSettings* settings = world.try_resource<RenderSettings>();
  const RenderSettings defaults{};
  const render::FrameDesc frame = build_frame(world, *target->renderer, settings ? *settings : defaults);
  target->renderer->render(frame);
}

void install_render(World& world, Schedule& schedule, std::shared_ptr<render::Renderer> renderer, const RenderSettings& settings) {
  world.set_resource<RenderTarget>("render_target", RenderTarget{std::move(renderer)}, Persistence::transient);
  world.set_resource<RenderSettings>("render_settings", settings, Persistence::transient);
  schedule.add_render_system("render", render_system);
}

}  // namespace xf
