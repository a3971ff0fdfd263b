#include "systems/render/render_system.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include <map>

#include <components/detail.hpp>
#include <components/eyes.hpp>
#include <components/face.hpp>
#include <components/fluid_emitter.hpp>
#include <components/particle.hpp>
#include <components/skin_color.hpp>
#include <components/skin_tone.hpp>
#include <components/wetness.hpp>
#include <xf/assets/face_mesh.hpp>
#include <xf/beads/bead_field.hpp>
#include <xf/blush/shading.hpp>
#include <xf/ecs/clock.hpp>
#include <xf/surface/geometry.hpp>

namespace xf {
namespace {

// What the fluid emitters of one face say: their lagged drives (so the texture sweat and the tear
// film build and fade with the same lags as the particles) and the sweat pattern.
struct EmitterDrive {
  float sweat = 0.0f, tears = 0.0f;
  bool has_sweat = false, has_tears = false;
  SweatPattern pattern = SweatPattern::forehead;
};

std::map<std::uint32_t, EmitterDrive> emitter_drives(const World& world) {
  std::map<std::uint32_t, EmitterDrive> drives;
  if (!world.is_registered<FluidEmitter>()) return drives;
  world.view<const FluidEmitter>().each([&](const FluidEmitter& em) {
    EmitterDrive& d = drives[em.face.index];
    const float drive = std::isfinite(em.drive) ? std::clamp(em.drive, 0.0f, 1.0f) : 0.0f;
    if (em.kind == FluidKind::sweat) {
      if (!d.has_sweat || drive > d.sweat) d.pattern = em.pattern;
      d.sweat = std::max(d.sweat, drive);
      d.has_sweat = true;
    } else {
      d.tears = std::max(d.tears, drive);
      d.has_tears = true;
    }
  });
  return drives;
}

// Droplets from the fluid's particles: on the skin a drop is a spherical cap (xf::beads::cap_of),
// drawn as its sphere sunk into the skin so that only the cap stands above it (the skin hides the
// rest); in free fall a sphere of the particle's volume. Fading particles shrink (the impostors are
// opaque). Sweat particles are left out when sweat is shown as texture or off.
void collect_droplets(const World& world, const RenderSettings& settings, render::FrameDesc& frame) {
  const FaceLibrary* library = world.try_resource<FaceLibrary>();
  if (!settings.draw_particles || !world.is_registered<Particle>() || !world.is_registered<Face>()) return;
  const bool have_emitters = world.is_registered<FluidEmitter>();
  const bool skip_sweat = settings.sweat == SweatStyle::texture || settings.sweat == SweatStyle::off;
  constexpr float water_density = 1000.0f;
  constexpr float pi = 3.14159265358979f;
  const auto mesh_of = [&](const Face& face) -> const FaceMesh* {
    if (library == nullptr || face.mesh >= library->meshes.size() || !library->meshes[face.mesh]) return nullptr;
    const FaceMesh* mesh = library->meshes[face.mesh].get();
    return face.positions.size() == mesh->rest_positions.size() ? mesh : nullptr;
  };
  // A cap of `volume` on `triangle` at `on_skin` (face space), as the world-space sphere to draw.
  const auto push_cap = [&](const Face& face, const FaceMesh& mesh, std::uint32_t triangle, glm::vec3 on_skin,
                            float volume) {
    const beads::Cap cap = beads::cap_of(volume);
    if (!(cap.sphere_radius > 2.0e-5f) || triangle >= mesh.triangles.size()) return;
    const glm::vec3 centre = on_skin - surface::triangle_normal(mesh, face.positions, triangle) * cap.centre_below_skin;
    frame.droplets.push_back({glm::vec3(face.face_to_world * glm::vec4(centre, 1.0f)), cap.sphere_radius});
  };
  world.view<const Particle>().each([&](const Particle& p) {
    const Face* face = world.try_get<Face>(p.face);
    if (face == nullptr) return;
    const FluidEmitter* em = have_emitters ? world.try_get<FluidEmitter>(p.emitter) : nullptr;
    if (skip_sweat && (em == nullptr || em->kind == FluidKind::sweat)) return;
    const float opacity = particle_opacity(p, em ? em->fade_out : 0.0f);
    if (!(opacity > 0.0f) || !(p.mass > 0.0f)) return;
    const float volume = p.mass / water_density * opacity;
    const FaceMesh* mesh = mesh_of(*face);
    if (p.state != ParticleState::free_fall && mesh != nullptr) {
      push_cap(*face, *mesh, p.triangle, p.position, volume);
      return;
    }
    const float radius = std::cbrt(0.75f * volume / pi);
    frame.droplets.push_back({glm::vec3(face->face_to_world * glm::vec4(p.position, 1.0f)), radius});
  });
  // The sweat beads that have not run yet: caps on the skin at their pores.
  if (skip_sweat || !have_emitters || library == nullptr) return;
  const bool have_detail = world.is_registered<Detail>();
  world.view<const FluidEmitter>().each([&](const FluidEmitter& em) {
    if (em.kind != FluidKind::sweat || em.bead_volumes.size() != em.pore_triangles.size()) return;
    if (have_detail && is_far(world.try_get<Detail>(em.face))) return;  // drawn as the texture sweat
    const Face* face = world.try_get<Face>(em.face);
    const FaceMesh* mesh = face != nullptr ? mesh_of(*face) : nullptr;
    if (mesh == nullptr) return;
    for (std::size_t i = 0; i < em.bead_volumes.size(); ++i) {
      if (!(em.bead_volumes[i] > 0.0f) || em.pore_triangles[i] >= mesh->triangles.size()) continue;
      const glm::vec3 on_skin =
          surface::point_on(*mesh, face->positions, em.pore_triangles[i], em.pore_barycentrics[i]);
      push_cap(*face, *mesh, em.pore_triangles[i], on_skin, em.bead_volumes[i]);
    }
  });
}

}  // namespace

std::string_view sweat_style_name(SweatStyle style) {
  switch (style) {
    case SweatStyle::particle:
      return "particle";
    case SweatStyle::texture:
      return "texture";
    case SweatStyle::dropping:
      return "dropping";
    case SweatStyle::off:
      return "off";
  }
  return "particle";
}

std::optional<SweatStyle> parse_sweat_style(std::string_view name) {
  for (SweatStyle s : {SweatStyle::particle, SweatStyle::texture, SweatStyle::dropping, SweatStyle::off})
    if (name == sweat_style_name(s)) return s;
  if (name == "particles") return SweatStyle::particle;
  return std::nullopt;
}

float texture_sweat_drive(const Emotion& emotion) { return emotion_drive(sweat_thresholds(), emotion); }

float tear_film_drive(const Emotion& emotion) { return emotion_drive(tear_thresholds(), emotion); }

namespace {

// Drops the faces whose bounding sphere (of the rest pose, grown by a quarter for expressions)
// lies wholly outside one of the view frustum's planes.
void cull_offscreen(render::FrameDesc& frame, float aspect) {
  const glm::mat4 m = frame.camera.projection(aspect) * frame.camera.view();
  std::array<glm::vec4, 6> planes{};
  for (int i = 0; i < 3; ++i) {
    planes[2 * i] = glm::vec4(m[0][3] + m[0][i], m[1][3] + m[1][i], m[2][3] + m[2][i], m[3][3] + m[3][i]);
    planes[2 * i + 1] = glm::vec4(m[0][3] - m[0][i], m[1][3] - m[1][i], m[2][3] - m[2][i], m[3][3] - m[3][i]);
  }
  std::erase_if(frame.faces, [&](const render::FaceInstance& f) {
    glm::vec3 lo(1e30f), hi(-1e30f);
    for (const glm::vec3& p : f.mesh->rest_positions) {
      lo = glm::min(lo, p);
      hi = glm::max(hi, p);
    }
    const glm::vec3 centre = glm::vec3(f.face_to_world * glm::vec4(0.5f * (lo + hi), 1.0f));
    const float scale = glm::length(glm::vec3(f.face_to_world[0]));
    const float radius = 0.5f * glm::length(hi - lo) * 1.25f * scale;
    for (const glm::vec4& p : planes) {
      const float len = glm::length(glm::vec3(p));
      if (len > 0.0f && (glm::dot(glm::vec3(p), centre) + p.w) / len < -radius) return true;
    }
    return false;
  });
}

}  // namespace

render::FrameDesc build_frame(const World& world, render::Renderer& renderer, const RenderSettings& settings) {
  render::FrameDesc frame;
  frame.exposure = settings.exposure;
  frame.ids = settings.ids;
  const FaceLibrary* library = world.try_resource<FaceLibrary>();
  if (library == nullptr || !world.is_registered<Face>()) return frame;
  const bool have_skin = world.is_registered<SkinColor>();
  const bool have_tone = world.is_registered<SkinTone>();
  const SkinTableResource* skin_table = world.try_resource<SkinTableResource>();
  const bool have_emotion = world.is_registered<Emotion>();
  const double seconds = world.has_resource<FixedClock>() ? clock(world).seconds() : 0.0;
  const float aspect = static_cast<float>(renderer.width()) / static_cast<float>(renderer.height());
  const std::map<std::uint32_t, EmitterDrive> drives = emitter_drives(world);
  const bool have_wetness = world.is_registered<Wetness>();
  const bool have_eyes = world.is_registered<Eyes>();
  const bool have_detail = world.is_registered<Detail>();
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
    // The skin's colour at rest (its melanin, resting blood): a head's base-colour texture is
    // modulated by the blood as the per-vertex colour over this (docs/rendering.md).
    if (have_tone && skin_table != nullptr && skin_table->table)
      if (const SkinTone* tone = world.try_get<SkinTone>(e)) {
        const glm::dvec3 rest = skin_table->table->linear_rgb(
            {tone->melanin, tone->eumelanin_ratio, tone->rest.hemoglobin, tone->rest.oxygenation});
        if (std::isfinite(rest.x) && std::isfinite(rest.y) && std::isfinite(rest.z))
          inst.skin_rest_albedo = glm::vec3(rest);
      }
    if (have_wetness)
      if (const Wetness* wet = world.try_get<Wetness>(e); wet != nullptr && wet->value.size() == nv)
        inst.wetness = wet->value;
    const Emotion* emotion = have_emotion ? world.try_get<Emotion>(e) : nullptr;
    const auto drive_it = drives.find(e.index);
    const EmitterDrive* emitters = drive_it != drives.end() ? &drive_it->second : nullptr;
    // The eyes' own state where the face has it, else the emitters' lagged drives, else the
    // emotion directly.
    const Eyes* eyes = have_eyes ? world.try_get<Eyes>(e) : nullptr;
    if (eyes != nullptr) {
      inst.pupil_dilation = eyes->pupil_dilation;
      inst.sclera_redness = eyes->redness;
    }
    if (settings.tears) {
      if (eyes != nullptr)
        inst.tear_film = std::max(eyes->tear_film, emitters != nullptr && emitters->has_tears ? emitters->tears : 0.0f);
      else if (emitters != nullptr && emitters->has_tears)
        inst.tear_film = emitters->tears;
      else if (emotion != nullptr)
        inst.tear_film = tear_film_drive(*emotion);
    }
    // A far character's particle sweat is drawn as the texture sweat (components/detail.hpp).
    const bool far = have_detail && is_far(world.try_get<Detail>(e));
    const SweatStyle sweat = settings.sweat == SweatStyle::particle && far ? SweatStyle::texture : settings.sweat;
    // Beads and running drops leave a film over the sweating zone.
    if (sweat == SweatStyle::particle && emitters != nullptr && emitters->has_sweat) {
      inst.sweat_sheen = 0.6f * emitters->sweat;
      inst.texture_sweat.pattern = emitters->pattern;
    }
    if (sweat == SweatStyle::texture) {
      float drive = settings.texture_drive.value_or(0.0f);
      SweatPattern pattern = settings.pattern;
      if (!settings.texture_drive) {
        if (emitters != nullptr && emitters->has_sweat) {
          drive = emitters->sweat;
          pattern = emitters->pattern;
        } else if (emotion != nullptr) {
          drive = texture_sweat_drive(*emotion);
        }
      }
      drive = std::isfinite(drive) ? std::clamp(drive, 0.0f, 1.0f) : 0.0f;
      inst.texture_sweat.intensity = settings.texture_intensity * drive;
      inst.texture_sweat.drops_per_second = settings.texture_drops_per_second * drive;
      inst.texture_sweat.pattern = pattern;
      inst.texture_sweat.time_s = seconds;
      inst.texture_sweat.seed = 0x5eed5u + e.index;  // each character's drops differ
    }
    frame.faces.push_back(inst);
    if (!framed) {
      frame.camera = settings.camera_override ? *settings.camera_override
                                              : render::preset_camera(settings.camera, renderer.face_frame(mesh),
                                                                      aspect, face.face_to_world);
      framed = true;
    }
  });
  collect_droplets(world, settings, frame);
  frame.props = settings.props;
  frame.lamp = settings.lamp;
  if (settings.lights) frame.lights = *settings.lights;
  if (settings.cull_offscreen_faces) cull_offscreen(frame, aspect);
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

void install_render(World& world, Schedule& schedule, std::shared_ptr<render::Renderer> renderer,
                    const RenderSettings& settings) {
  world.set_resource<RenderTarget>("render_target", RenderTarget{std::move(renderer)}, Persistence::transient);
  world.set_resource<RenderSettings>("render_settings", settings, Persistence::transient);
  schedule.add_render_system("render", render_system);
}

}  // namespace xf
