#pragma once
// The world `xf render` and `xf view` simulate: the plugin's stages and one character.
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
#include <xf/plugin/extreme_face.hpp>
#include <xf/render/context.hpp>
#include <xf/render/error.hpp>
#include <xf/render/image.hpp>
#include <xf/render/renderer.hpp>

namespace xf::cli {

// A world with every ExtremeFace stage, and one character wearing `face`.
inline xf::Entity build_scene(xf::World& world, xf::Schedule& schedule, std::shared_ptr<const xf::FaceMesh> face) {
  xf::install_extreme_face(world, schedule);
  return xf::spawn_character(world, xf::add_face_mesh(world, std::move(face)));
}

// The sweat style decides what the sweat emitters make: particles on the skin, particles
// dropping off it, or none (texture sweat and "off" keep the emitters' drive, which runs the
// texture). Tears off: the tear emitters make nothing. `sweat_rate`/`tear_rate` (µL/s at full
// drive) replace the emitters' rates where given.
inline void steer_emitters(xf::World& world, xf::Entity npc, const xf::RenderSettings& settings,
                           float sweat_rate = -1.0f, float tear_rate = -1.0f) {
  if (!world.is_registered<xf::FluidEmitter>()) return;
  world.view<xf::FluidEmitter>().each([&](xf::FluidEmitter& em) {
    if (em.face != npc) return;
    if (em.kind == xf::FluidKind::sweat) {
      if (sweat_rate >= 0.0f) em.rate = sweat_rate;
      if (settings.sweat == xf::SweatStyle::texture || settings.sweat == xf::SweatStyle::off) em.rate = 0.0f;
      em.mode = settings.sweat == xf::SweatStyle::dropping ? xf::EmitMode::dropping : xf::EmitMode::beads;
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
