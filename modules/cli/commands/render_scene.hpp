#pragma once
// The world `xf render` and `xf view` simulate: every stage this build has and one character.
// Shared by the two commands (both compiled into the xf executable).
#include <algorithm>
#include <cstdint>
#include <memory>

#include <components/emotion.hpp>
#include <components/face.hpp>
#include <components/fluid_emitter.hpp>
#include <components/skin_tone.hpp>
#include <systems/render/render_system.hpp>
#include <xf/assets/face_mesh.hpp>
#include <xf/ecs/clock.hpp>

// The world is built by the plugin where the tool links it; otherwise from the stages this build
// has (the same order the plugin uses).
#if __has_include(<xf/plugin/extreme_face.hpp>)
#include <xf/plugin/extreme_face.hpp>
#define XF_RENDER_CLI_PLUGIN 1
#else
#if __has_include(<systems/expression/expression_system.hpp>)
#include <systems/expression/expression_system.hpp>
#define XF_RENDER_CLI_EXPRESSION 1
#endif
#if __has_include(<systems/blush/blush_system.hpp>)
#include <systems/blush/blush_system.hpp>
#define XF_RENDER_CLI_BLUSH 1
#endif
#if __has_include(<systems/fluid/fluid.hpp>)
#include <systems/fluid/fluid.hpp>
#define XF_RENDER_CLI_FLUID 1
#endif
#endif
#include <components/fluid_emitter.hpp>
#include <xf/render/context.hpp>
#include <xf/render/error.hpp>
#include <xf/render/image.hpp>
#include <xf/render/renderer.hpp>


namespace xf::cli {

// A world with every stage this build has, and one character wearing `face`.
inline xf::Entity build_scene(xf::World& world, xf::Schedule& schedule, std::shared_ptr<const xf::FaceMesh> face) {
#ifdef XF_RENDER_CLI_PLUGIN
  xf::install_extreme_face(world, schedule);
  return xf::spawn_character(world, xf::add_face_mesh(world, std::move(face)));
#else
  xf::install_core(world, 0x5eed);
  world.set_resource<xf::FaceLibrary>("face_library", {}, xf::Persistence::transient);
  world.register_component<xf::Emotion>("Emotion");
  world.register_component<xf::Face>("Face");
#ifdef XF_RENDER_CLI_EXPRESSION
  xf::install_expression(world, schedule);
#endif
#ifdef XF_RENDER_CLI_FLUID
  xf::install_fluid(world, schedule);
#endif
#ifdef XF_RENDER_CLI_BLUSH
  xf::install_blush(world, schedule);
#endif
  const xf::FaceMesh& mesh = *face;
  const xf::FaceMeshId id = world.resource<xf::FaceLibrary>().add(std::move(face));
  const xf::Entity npc = world.create();
  world.add<xf::Face>(npc, xf::make_face(mesh, id));
  world.add<xf::Emotion>(npc);
#ifdef XF_RENDER_CLI_EXPRESSION
  xf::ensure_au_pose(world, npc);
#endif
#ifdef XF_RENDER_CLI_BLUSH
  world.add<xf::SkinTone>(npc, xf::skin_tone_preset(xf::Fitzpatrick::III));
#endif
#ifdef XF_RENDER_CLI_FLUID
  world.add<xf::FluidEmitter>(world.create(), xf::make_sweat_emitter(npc));
  world.add<xf::FluidEmitter>(world.create(), xf::make_tear_emitter(npc, xf::FaceSide::left));
  world.add<xf::FluidEmitter>(world.create(), xf::make_tear_emitter(npc, xf::FaceSide::right));
#endif
  return npc;
#endif
}

// The sweat style decides what the sweat emitters make: particles on the skin, particles
// dropping off it, or none (texture sweat and "off" keep the emitters' drive, which runs the
// texture). Tears off: the tear emitters make nothing. `sweat_rate`/`tear_rate` (µL/s at full
// drive) replace the emitters' rates where given.
inline void steer_emitters(xf::World& world, xf::Entity npc, const xf::RenderSettings& settings, float sweat_rate = -1.0f,
                           float tear_rate = -1.0f) {
  if (!world.is_registered<xf::FluidEmitter>()) return;
  world.view<xf::FluidEmitter>().each([&](xf::FluidEmitter& em) {
    if (em.face != npc) return;
    if (em.kind == xf::FluidKind::sweat) {
      if (sweat_rate >= 0.0f) em.rate = sweat_rate;
      if (settings.sweat == xf::SweatStyle::texture || settings.sweat == xf::SweatStyle::off) em.rate = 0.0f;
      em.mode = settings.sweat == xf::SweatStyle::dropping ? xf::EmitMode::dropping : xf::EmitMode::surface;
    } else {
      if (tear_rate >= 0.0f) em.rate = tear_rate;
      if (!settings.tears) em.rate = 0.0f;
    }
  });
}

// Runs the fixed ticks due in `ns` of simulated time, feeding the clock in pieces no longer than
// its frame clamp so a slow frame rate still simulates the whole interval.
inline std::uint32_t advance_simulation(xf::World& world, const xf::Schedule& schedule, std::int64_t ns) {
  std::uint32_t ran = 0;
  for (std::int64_t left = ns; left > 0;) {
    const std::int64_t piece = std::min(left, world.resource<xf::FixedClock>().max_frame_ns);
    left -= piece;
    const std::uint32_t ticks = world.resource<xf::FixedClock>().advance(piece);
    for (std::uint32_t t = 0; t < ticks; ++t) xf::run_fixed_tick(world, schedule);
    ran += ticks;
  }
  return ran;
}

}  // namespace xf::cli
