#include "systems/blush/blush_system.hpp"

#include <components/detail.hpp>
#include <components/face.hpp>
#include <components/sanitize.hpp>
#include <components/skin_color.hpp>
#include <xf/ecs/clock.hpp>
#include <xf/ecs/workers.hpp>

#include <vector>

namespace xf {

namespace {

// Blood moving by less than this (C_h, and γ) since the last shading leaves the colours as they are:
// a change of at most ~0.005 in a*, far below what a frame shows, while a held emotion's blood
// creeps towards its target every tick.
constexpr float reshade_blood_step = 2.0e-5f;

bool shading_stale(const SkinColor& out, const SkinTone& tone) {
  if (out.shaded_pigment != glm::vec3(tone.melanin, tone.eumelanin_ratio, tone.blush.exaggeration) ||
      out.shaded_regions.size() != tone.regions.size())
    return true;
  for (std::size_t r = 0; r < tone.regions.size(); ++r) {
    const glm::vec2 d =
        glm::abs(out.shaded_regions[r] - glm::vec2(tone.regions[r].hemoglobin, tone.regions[r].oxygenation));
    if (d.x > reshade_blood_step || d.y > reshade_blood_step) return true;
  }
  return false;
}

// One face to colour this tick, shaded on the worker threads (each writes only its own SkinColor).
struct ShadeJob {
  const BlushMeshData* data;
  const SkinTone* tone;
  skin::BloodSlice slice;
  SkinColor* out;
};

void shade(const ShadeJob& job) {
  const SkinTone& tone = *job.tone;
  SkinColor& out = *job.out;
  shade_vertices(*job.data, tone.regions, tone.rest, job.slice, out.linear_rgb, out.blood, tone.blush.exaggeration);
  out.oiliness = tone.oiliness;
  out.shaded_regions.resize(tone.regions.size());
  for (std::size_t r = 0; r < tone.regions.size(); ++r)
    out.shaded_regions[r] = {tone.regions[r].hemoglobin, tone.regions[r].oxygenation};
  out.shaded_pigment = glm::vec3(tone.melanin, tone.eumelanin_ratio, tone.blush.exaggeration);
  ++out.revision;
}

}  // namespace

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
  // Blood steps here, face by face; the colours are shaded after, in parallel.
  std::vector<ShadeJob> jobs;
  world.view<const Face, SkinTone>().each([&](Entity e, const Face& face, SkinTone& tone) {
    if (face.mesh >= library.meshes.size() || !library.meshes[face.mesh]) return;  // no mesh: nothing to colour
    sanitize(tone);  // gameplay may write anything into SkinTone and Emotion (components/sanitize.hpp)
    const BlushMeshData& data = cache.get(library.meshes[face.mesh], tone.blush.blend_radius_m);
    Emotion* emotion = has_emotion ? world.try_get<Emotion>(e) : nullptr;
    if (emotion) sanitize(*emotion);
    update_region_blood(tone, data.responses, emotion ? *emotion : at_rest, dt);
    const skin::BloodSlice slice = table.slice(tone.melanin, tone.eumelanin_ratio);
    SkinColor* out = world.try_get<SkinColor>(e);
    if (out == nullptr) {
      SkinColor fresh;
      shade({&data, &tone, slice, &fresh});
      world.commands().add<SkinColor>(e, std::move(fresh));
      return;
    }
    // A far face is re-coloured only on its update ticks (components/detail.hpp); its blood steps on.
    if (have_detail && !full_update_due(world.try_get<Detail>(e), e, clock(world).tick)) return;
    if (shading_stale(*out, tone)) jobs.push_back({&data, &tone, slice, out});
  });
  jobs::for_items(workers(world), jobs.size(), [&](std::size_t k, unsigned) { shade(jobs[k]); });
}

void install_blush(World& world, Schedule& schedule) {
  world.register_component<SkinTone>("SkinTone", Persistence::state);
  world.register_component<SkinColor>("SkinColor", Persistence::transient);
  world.set_resource<SkinTableResource>("skin_table", default_skin_table(), Persistence::transient);
  world.set_resource<BlushCache>("blush_cache", BlushCache{}, Persistence::transient);
  schedule.add_system(stage::blush, "blush", blush_system);
}

}  // namespace xf
