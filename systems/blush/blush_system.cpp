#include "systems/blush/blush_system.hpp"

#include <components/detail.hpp>
#include <components/face.hpp>
#include <components/sanitize.hpp>
#include <components/skin_color.hpp>
#include <xf/ecs/clock.hpp>

namespace xf {

void blush_system(World& world) {
  const FaceLibrary* library_ptr = world.try_resource<FaceLibrary>();
  if (!library_ptr) return;  // no faces loaded yet: nothing to colour
  const FaceLibrary& library = *library_ptr;
  const float dt = clock(world).dt();
  auto& cache = world.resource<BlushCache>();
  const skin::SkinTable& table = *world.resource<SkinTableResource>().table;
  const Emotion at_rest{};
  const bool has_emotion = world.is_registered<Emotion>();
  const bool have_detail = world.is_registered<Detail>();
  world.view<const Face, SkinTone>().each([&](Entity e, const Face& face, SkinTone& tone) {
    if (face.mesh >= library.meshes.size() || !library.meshes[face.mesh]) return;  // no mesh: nothing to colour
    sanitize(tone);  // gameplay may write anything into SkinTone and Emotion (components/sanitize.hpp)
    const BlushMeshData& data = cache.get(library.meshes[face.mesh], tone.blush.blend_radius_m);
    Emotion* emotion = has_emotion ? world.try_get<Emotion>(e) : nullptr;
    if (emotion) sanitize(*emotion);
    update_region_blood(tone, data.responses, emotion ? *emotion : at_rest, dt);
    const skin::BloodSlice slice = table.slice(tone.melanin, tone.eumelanin_ratio);
    SkinColor* out = world.try_get<SkinColor>(e);
    // A far face is re-coloured only on its update ticks (components/detail.hpp); its blood steps on.
    if (out != nullptr && have_detail && !full_update_due(world.try_get<Detail>(e), e, clock(world).tick)) return;
    if (out != nullptr) {
      shade_vertices(data, tone.regions, tone.rest, slice, out->linear_rgb, out->blood, tone.blush.exaggeration);
      out->oiliness = tone.oiliness;
      ++out->revision;
    } else {
      SkinColor fresh;
      shade_vertices(data, tone.regions, tone.rest, slice, fresh.linear_rgb, fresh.blood, tone.blush.exaggeration);
      fresh.oiliness = tone.oiliness;
      fresh.revision = 1;
      world.commands().add<SkinColor>(e, std::move(fresh));
    }
  });
}

void install_blush(World& world, Schedule& schedule) {
  world.register_component<SkinTone>("SkinTone", Persistence::state);
  world.register_component<SkinColor>("SkinColor", Persistence::transient);
  world.set_resource<SkinTableResource>("skin_table", default_skin_table(), Persistence::transient);
  world.set_resource<BlushCache>("blush_cache", BlushCache{}, Persistence::transient);
  schedule.add_system(stage::blush, "blush", blush_system);
}

}  // namespace xf
